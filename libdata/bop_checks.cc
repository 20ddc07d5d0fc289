#include "libdata/bop_checks.h"

#include <cmath>

#include "libdata/check_message.h"
#include "libdata/rigid3.h"

namespace gtforge {

std::string RotationProblem(const Eigen::Matrix3d& r, double tolerance) {
  if (!r.allFinite()) return "R has a non-finite entry";
  const double det = r.determinant();
  if (det < 0) return CheckMessage("R has det %.6g (a reflection, expected +1)", det);
  const double e = RotationError(r);
  if (e > tolerance) return CheckMessage("R is not orthonormal: max|R^T R - I| + |det R - 1| = %.3g (tolerance %.3g)", e, tolerance);
  return "";
}

std::string IntrinsicsProblem(const Eigen::Matrix3d& k, int width, int height) {
  if (!k.allFinite()) return "K has a non-finite entry";
  if (!(k(0, 0) > 0) || !(k(1, 1) > 0)) return CheckMessage("K has fx = %g, fy = %g (expected > 0)", k(0, 0), k(1, 1));
  if (k(1, 0) != 0 || k(2, 0) != 0 || k(2, 1) != 0 || k(2, 2) != 1)
    return "K's last row is not (0, 0, 1) or K(1,0) is not 0 (expected [fx s cx; 0 fy cy; 0 0 1])";
  if (k(0, 1) != 0) return CheckMessage("K has skew %g (BOP cameras have 0)", k(0, 1));
  const double aspect = k(0, 0) / k(1, 1);
  if (aspect < 0.5 || aspect > 2) return CheckMessage("K has fx/fy = %.3g (expected 0.5..2)", aspect);
  if (k(0, 2) < 0 || k(0, 2) > width || k(1, 2) < 0 || k(1, 2) > height)
    return CheckMessage("K's principal point (%g, %g) lies outside the image", k(0, 2), k(1, 2));
  return "";
}

MaskValueCounts CountMaskValues(const Image8& mask) {
  MaskValueCounts c;
  for (int y = 0; y < mask.height; ++y) {
    for (int x = 0; x < mask.width; ++x) {
      const int v = mask.at(x, y);
      if (v == 0) ++c.zero;
      else if (v == 255) ++c.full;
      else if (c.other++ == 0) c.first_other_x = x, c.first_other_y = y, c.first_other_value = v;
    }
  }
  return c;
}

Image8 MaskToBinary(const Image8& mask) {
  Image8 out(mask.width, mask.height, 1, 0);
  for (int y = 0; y < mask.height; ++y)
    for (int x = 0; x < mask.width; ++x) out.at(x, y) = mask.at(x, y) >= 128;
  return out;
}

long long CountOutside(const Image8& a, const Image8& b) {
  long long n = 0;
  for (size_t i = 0; i < a.data.size(); ++i) n += a.data[i] && !b.data[i];
  return n;
}

long long CountBoth(const Image8& a, const Image8& b) {
  long long n = 0;
  for (size_t i = 0; i < a.data.size(); ++i) n += a.data[i] && b.data[i];
  return n;
}

long long CountSet(const Image8& a) {
  long long n = 0;
  for (uint8_t v : a.data) n += v != 0;
  return n;
}

}  // namespace gtforge
