// Optional sensor noise on a rendered linear image: the Poissonian-Gaussian model of raw camera
// data (Foi et al. 2008, "Practical Poissonian-Gaussian noise modeling and fitting for single-image
// raw-data"), in its heteroscedastic Gaussian form: each channel value x (linear, after exposure,
// 1 = white) becomes x + sqrt(shot * max(x, 0) + read^2) * n with n ~ N(0, 1). Seeded per pixel
// from (seed, scene, frame, pixel), so images stay byte-identical for any thread count.
#pragma once

#include <cstdint>

#include "libdata/image.h"

namespace gtforge {

struct SensorNoise {
  double read = 0;  // standard deviation of the signal-independent part (linear units)
  double shot = 0;  // variance per unit of signal (a gain: larger = fewer photons per white)
  bool enabled() const { return read > 0 || shot > 0; }
};

// Adds the noise to every channel of `linear` in place; values may leave [0, 1] (the sRGB
// encoder clamps). Throws std::invalid_argument for negative or non-finite parameters.
void AddSensorNoise(ImageF& linear, const SensorNoise& noise, uint64_t seed, uint64_t scene_id, uint64_t frame_id,
                    int threads = 1);

}  // namespace gtforge
