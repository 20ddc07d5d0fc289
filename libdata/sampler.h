// The training sampler (DESIGN.md §4.8b): which samples a worker reads in an epoch, and which
// views of a multi-view scene it draws, deterministic from (seed, epoch) for any worker count.
//   - EpochOrder: a permutation of [0, n) per (seed, epoch) (a Fisher-Yates shuffle drawn from
//     Random::For({seed, epoch})), or the identity without shuffling.
//   - ShardOfEpoch: worker i of N takes the positions i, i + N, i + 2N, ... of that order, so the
//     N shards are disjoint and together hold every sample of the epoch exactly once (shards
//     differ in size by at most one; no sample is repeated or dropped to even them out).
//   - DrawViews: ImVoxelNet's MultiViewPipeline: n of a scene's m views, distinct when m >= n,
//     drawn with replacement only when m < n; the draw comes from (seed, epoch, sample).
#pragma once

#include <cstddef>
#include <cstdint>
#include <vector>

#include "libdata/random.h"

namespace gtforge {

struct SamplerOptions {
  uint64_t seed = 0;
  bool shuffle = true;
  int shard = 0;   // this worker, in [0, shards)
  int shards = 1;  // number of workers (data-parallel ranks x loader workers)
};

// Throws std::invalid_argument unless 0 <= shard < shards.
void CheckShard(int shard, int shards);

std::vector<uint32_t> EpochOrder(size_t n, uint64_t seed, uint64_t epoch, bool shuffle = true);

// The samples of worker options.shard in `epoch`, in the order it visits them.
std::vector<uint32_t> ShardOfEpoch(size_t n, uint64_t epoch, const SamplerOptions& options);

// The generator for the random choices of `sample` in `epoch` (views, rays, augmentations).
// `stream` separates independent choices (kViewStream, kRayStream, kAugmentStream).
enum SampleStream : uint64_t { kViewStream = 1, kRayStream = 2, kAugmentStream = 3 };
inline Random SampleRandom(uint64_t seed, uint64_t epoch, uint64_t sample, SampleStream stream) {
  return Random::For({seed, epoch, sample, static_cast<uint64_t>(stream)});
}

// n view indices of [0, m) (see above). Throws std::invalid_argument when m == 0 or n == 0.
std::vector<uint32_t> DrawViews(size_t m, size_t n, Random& rng);

}  // namespace gtforge
