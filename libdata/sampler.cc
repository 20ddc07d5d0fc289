#include "libdata/sampler.h"

#include <stdexcept>
#include <string>

namespace gtforge {

void CheckShard(int shard, int shards) {
  if (shards < 1) throw std::invalid_argument("sampler: shards must be >= 1, got " + std::to_string(shards));
  if (shard < 0 || shard >= shards)
    throw std::invalid_argument("sampler: shard must be in [0, " + std::to_string(shards) + "), got " +
                                std::to_string(shard));
}

std::vector<uint32_t> EpochOrder(size_t n, uint64_t seed, uint64_t epoch, bool shuffle) {
  if (!shuffle) {
    std::vector<uint32_t> order(n);
    for (size_t i = 0; i < n; ++i) order[i] = static_cast<uint32_t>(i);
    return order;
  }
  Random rng = Random::For({seed, epoch, 0x5A4D504C45ull /* "SAMPLE" order stream */});
  return RandomSubset(n, n, rng);
}

std::vector<uint32_t> ShardOfEpoch(size_t n, uint64_t epoch, const SamplerOptions& options) {
  CheckShard(options.shard, options.shards);
  const std::vector<uint32_t> order = EpochOrder(n, options.seed, epoch, options.shuffle);
  std::vector<uint32_t> mine;
  for (size_t i = static_cast<size_t>(options.shard); i < n; i += static_cast<size_t>(options.shards))
    mine.push_back(order[i]);
  return mine;
}

std::vector<uint32_t> DrawViews(size_t m, size_t n, Random& rng) {
  if (m == 0) throw std::invalid_argument("sampler: the scene has no views to draw from");
  if (n == 0) throw std::invalid_argument("sampler: the number of views to draw must be >= 1");
  if (m >= n) return RandomSubset(m, n, rng);
  std::vector<uint32_t> ids(n);
  for (auto& id : ids) id = static_cast<uint32_t>(rng.Below(m));
  return ids;
}

}  // namespace gtforge
