// Axis-aligned 3D boxes as the ScanNet detection protocol stores them (VoteNet `_bbox.npy` rows
// [cx, cy, cz, dx, dy, dz]): a centre and full side lengths, in metres.
#pragma once

#include <algorithm>
#include <array>

namespace gtforge {

struct AxisBox3 {
  std::array<double, 3> centre{0, 0, 0};
  std::array<double, 3> size{0, 0, 0};  // full extents dx, dy, dz (>= 0)

  double Volume() const { return size[0] * size[1] * size[2]; }
};

// Intersection volume / union volume, with each box spanning centre ± size/2 on every axis.
// Touching or disjoint boxes give 0; two boxes of zero volume (union 0) give 0, not NaN.
inline double IoU3D(const AxisBox3& a, const AxisBox3& b) {
  double inter = 1.0;
  for (int k = 0; k < 3; ++k) {
    const double lo = std::max(a.centre[k] - a.size[k] / 2, b.centre[k] - b.size[k] / 2);
    const double hi = std::min(a.centre[k] + a.size[k] / 2, b.centre[k] + b.size[k] / 2);
    if (!(hi > lo)) return 0.0;
    inter *= hi - lo;
  }
  const double uni = a.Volume() + b.Volume() - inter;
  return uni > 0 ? inter / uni : 0.0;
}

}  // namespace gtforge
