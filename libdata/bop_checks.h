// In-memory checks of BOP annotation values (DESIGN.md §3.1) for `gtforge validate`: each returns
// an empty string when the value is sound, else one short sentence saying what is wrong.
#pragma once

#include <Eigen/Core>
#include <string>

#include "libdata/image.h"

namespace gtforge {

// R orthonormal with det +1 within `tolerance` (max |R^T R - I| + |det R - 1|, RotationError).
std::string RotationProblem(const Eigen::Matrix3d& r, double tolerance = 1e-4);

// A pinhole K for a width x height image: finite, fx, fy > 0, zero skew, last row (0, 0, 1),
// aspect fx/fy in [0.5, 2] and the principal point inside the image.
std::string IntrinsicsProblem(const Eigen::Matrix3d& k, int width, int height);

// Counts of a stored 8-bit mask: values other than 0 and 255 are `other`.
struct MaskValueCounts {
  long long zero = 0, full = 0, other = 0;
  int first_other_x = -1, first_other_y = -1, first_other_value = 0;
};
MaskValueCounts CountMaskValues(const Image8& mask);

// The 0/1 mask of a stored mask (value >= 128 is in the mask).
Image8 MaskToBinary(const Image8& mask);

// Pixels set in `a` and not in `b` (both 0/1, same size): mask_visib outside mask.
long long CountOutside(const Image8& a, const Image8& b);
// Pixels set in both (0/1 masks, same size): overlap of two mask_visib of one image.
long long CountBoth(const Image8& a, const Image8& b);
// Pixels set in `a` (0/1).
long long CountSet(const Image8& a);

}  // namespace gtforge
