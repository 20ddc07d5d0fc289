// Deterministic, portable random numbers: the same seed gives the same draws on every platform
// (std:: distributions are implementation-defined, so they are not used for outputs).
#pragma once

#include <cmath>
#include <cstdint>
#include <initializer_list>
#include <string_view>
#include <utility>
#include <vector>

namespace gtforge {

class Random {
 public:
  explicit Random(uint64_t seed) : state_(seed) {}
  // A generator for a sub-stream, e.g. Random::For({seed, scene_id, frame_id}).
  static Random For(std::initializer_list<uint64_t> keys) {
    uint64_t h = 0x9E3779B97F4A7C15ull;
    for (uint64_t k : keys) h = Mix(h ^ Mix(k + 0x632BE59BD9B4E019ull));
    return Random(h);
  }
  uint64_t NextU64() {  // splitmix64
    uint64_t z = (state_ += 0x9E3779B97F4A7C15ull);
    return Mix(z);
  }
  double Uniform() { return (NextU64() >> 11) * (1.0 / 9007199254740992.0); }  // [0, 1)
  double Uniform(double lo, double hi) { return lo + (hi - lo) * Uniform(); }
  // Integer in [0, n).
  uint64_t Below(uint64_t n) { return n == 0 ? 0 : NextU64() % n; }
  double Normal() {  // Box-Muller
    const double u1 = 1.0 - Uniform(), u2 = Uniform();
    return std::sqrt(-2.0 * std::log(u1)) * std::cos(2.0 * M_PI * u2);
  }

 private:
  static uint64_t Mix(uint64_t z) {
    z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
    z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
    return z ^ (z >> 31);
  }
  uint64_t state_;
};

// A stable 64-bit key for a name (FNV-1a), e.g. Random::For({seed, NameKey(scene)}).
inline uint64_t NameKey(std::string_view name) {
  uint64_t h = 1469598103934665603ull;
  for (unsigned char c : name) h = (h ^ c) * 1099511628211ull;
  return h;
}

// min(m, n) distinct indices of [0, n) in draw order: the first steps of a Fisher-Yates shuffle
// (step i swaps position i with a uniform position in [i, n)).
inline std::vector<uint32_t> RandomSubset(size_t n, size_t m, Random& rng) {
  std::vector<uint32_t> idx(n);
  for (size_t i = 0; i < n; ++i) idx[i] = static_cast<uint32_t>(i);
  m = m < n ? m : n;
  for (size_t i = 0; i < m; ++i) std::swap(idx[i], idx[i + rng.Below(n - i)]);
  idx.resize(m);
  return idx;
}

}  // namespace gtforge
