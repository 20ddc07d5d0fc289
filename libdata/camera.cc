#include "libdata/camera.h"

#include <cmath>

namespace gtforge {

PinholeCamera PinholeCamera::FromHorizontalFov(double fov_rad, int width, int height) {
  if (!(fov_rad > 0) || !(fov_rad < M_PI)) throw std::invalid_argument("camera: fov must be in (0, 180) degrees");
  PinholeCamera c;
  c.width = width;
  c.height = height;
  c.fx = c.fy = 0.5 * width / std::tan(0.5 * fov_rad);
  c.cx = 0.5 * (width - 1);
  c.cy = 0.5 * (height - 1);
  return c;
}

}  // namespace gtforge
