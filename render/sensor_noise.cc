#include "render/sensor_noise.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "libdata/parallel.h"
#include "libdata/random.h"

namespace gtforge {

namespace {
constexpr uint64_t kSensorNoiseStream = 0x5e4503;  // apart from the path tracer's pixel streams
}  // namespace

void AddSensorNoise(ImageF& linear, const SensorNoise& noise, uint64_t seed, uint64_t scene_id, uint64_t frame_id,
                    int threads) {
  if (!(noise.read >= 0 && noise.read < 1e3 && noise.shot >= 0 && noise.shot < 1e3))
    throw std::invalid_argument("sensor noise: read and shot must be finite and in [0, 1000)");
  if (!noise.enabled()) return;
  const int w = linear.width, c = linear.channels;
  const double read2 = noise.read * noise.read;
  ParallelFor(linear.height, threads, [&](int y) {
    for (int x = 0; x < w; ++x) {
      Random rng = Random::For({seed, scene_id, frame_id, static_cast<uint64_t>(y) * w + x, kSensorNoiseStream});
      for (int k = 0; k < c; ++k) {
        float& v = linear.at(x, y, k);
        v += static_cast<float>(std::sqrt(noise.shot * std::max(0.0f, v) + read2) * rng.Normal());
      }
    }
  });
}

}  // namespace gtforge
