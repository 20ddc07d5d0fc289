// Optional edge-aware denoiser for path-traced frames: the edge-avoiding a-trous wavelet filter
// of Dammertz et al. 2010 ("Edge-avoiding A-Trous wavelet transform for fast global
// illumination filtering"), guided by the first-hit albedo, normal and depth buffers. It filters
// the illumination (radiance / albedo) and multiplies the albedo back, so textures stay sharp.
// Not a learned denoiser (none is packaged in Debian); it blurs what the guides cannot tell
// apart (soft shadows on flat surfaces, glossy reflections). The noisy image stays available.
#pragma once

#include "libdata/image.h"

namespace gtforge {

struct DenoiseOptions {
  int iterations = 5;       // kernel radius 2^iterations pixels
  float sigma_color = 0.6f; // illumination difference (relative to the pixel's own), halved per step
  float sigma_normal = 0.3f;// normal difference |n_p - n_q|
  float sigma_depth = 0.02f;// relative depth difference |z_p - z_q| / z_p per pixel of distance
};

// radiance, albedo, normal: 3 channels; depth: 1 channel (0 = background, left as it is).
ImageF DenoiseATrous(const ImageF& radiance, const ImageF& albedo, const ImageF& normal, const ImageF& depth,
                     const DenoiseOptions& options = {});

}  // namespace gtforge
