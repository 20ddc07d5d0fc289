#include "render/denoise.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace gtforge {

namespace {
constexpr float kAlbedoFloor = 0.02f;
constexpr float kB3[5] = {1.f / 16, 1.f / 4, 3.f / 8, 1.f / 4, 1.f / 16};  // B3 spline taps
}  // namespace

ImageF DenoiseATrous(const ImageF& radiance, const ImageF& albedo, const ImageF& normal, const ImageF& depth,
                     const DenoiseOptions& o) {
  const int W = radiance.width, H = radiance.height;
  if (radiance.channels != 3 || albedo.width != W || albedo.height != H || albedo.channels != 3 ||
      normal.width != W || normal.height != H || normal.channels != 3 || depth.width != W || depth.height != H)
    throw std::invalid_argument("denoise: radiance, albedo, normal and depth must be the same size");
  ImageF light(W, H, 3);
  for (size_t i = 0; i < light.data.size(); ++i) light.data[i] = radiance.data[i] / std::max(albedo.data[i], kAlbedoFloor);
  ImageF next(W, H, 3);
  for (int it = 0; it < o.iterations; ++it) {
    const int step = 1 << it;
    const float sigma_c = o.sigma_color / static_cast<float>(step);
    for (int y = 0; y < H; ++y) {
      for (int x = 0; x < W; ++x) {
        const float zp = depth.at(x, y);
        if (zp <= 0) {  // background: not filtered
          for (int k = 0; k < 3; ++k) next.at(x, y, k) = light.at(x, y, k);
          continue;
        }
        const float* cp = &light.at(x, y);
        const float* np = &normal.at(x, y);
        const float lum_p = 0.2126f * cp[0] + 0.7152f * cp[1] + 0.0722f * cp[2];
        float sum[3] = {0, 0, 0}, wsum = 0;
        for (int j = 0; j < 5; ++j) {
          const int qy = y + (j - 2) * step;
          if (qy < 0 || qy >= H) continue;
          for (int i = 0; i < 5; ++i) {
            const int qx = x + (i - 2) * step;
            if (qx < 0 || qx >= W) continue;
            const float zq = depth.at(qx, qy);
            if (zq <= 0) continue;
            const float* cq = &light.at(qx, qy);
            const float* nq = &normal.at(qx, qy);
            float dc = 0, dn = 0;
            for (int k = 0; k < 3; ++k) {
              dc += (cp[k] - cq[k]) * (cp[k] - cq[k]);
              dn += (np[k] - nq[k]) * (np[k] - nq[k]);
            }
            const float scale = sigma_c * (lum_p + 0.05f);
            const float dist = static_cast<float>(std::max(std::abs(qx - x), std::abs(qy - y)));
            const float dz = std::abs(zp - zq) / (o.sigma_depth * zp * std::max(dist, 1.0f));
            const float w = kB3[i] * kB3[j] * std::exp(-dc / (scale * scale) - dn / (o.sigma_normal * o.sigma_normal) - dz);
            for (int k = 0; k < 3; ++k) sum[k] += w * cq[k];
            wsum += w;
          }
        }
        for (int k = 0; k < 3; ++k) next.at(x, y, k) = wsum > 0 ? sum[k] / wsum : cp[k];
      }
    }
    std::swap(light, next);
  }
  ImageF out(W, H, 3);
  for (size_t i = 0; i < out.data.size(); ++i)
    out.data[i] = depth.data[i / 3] > 0 ? light.data[i] * std::max(albedo.data[i], kAlbedoFloor) : radiance.data[i];
  return out;
}

}  // namespace gtforge
