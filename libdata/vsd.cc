#include "libdata/vsd.h"

#include <cmath>
#include <stdexcept>

namespace gtforge {

std::vector<double> Bop19VsdTaus() {
  std::vector<double> taus;
  for (int i = 0; i < 10; ++i) taus.push_back(0.05 + i * 0.05);
  return taus;
}

DistanceImage DepthToDistance(const ImageF& depth, const Eigen::Matrix3d& K, double unit) {
  DistanceImage dist(depth.width, depth.height);
  for (int v = 0; v < depth.height; ++v)
    for (int u = 0; u < depth.width; ++u) {
      const double z = depth.at(u, v) * unit;
      const double x = (u - K(0, 2)) * z / K(0, 0), y = (v - K(1, 2)) * z / K(1, 1);
      dist.at(u, v) = std::sqrt(x * x + y * y + z * z);
    }
  return dist;
}

DistanceImage TestDistance(const Image16& raw, double depth_scale, const Eigen::Matrix3d& K) {
  ImageF depth_mm(raw.width, raw.height);
  const float scale = static_cast<float>(depth_scale);
  for (size_t k = 0; k < raw.data.size(); ++k) depth_mm.data[k] = static_cast<float>(raw.data[k]) * scale;
  return DepthToDistance(depth_mm, K, 1e-3);
}

std::vector<double> VsdErrors(const DistanceImage& dist_test, const DistanceImage& dist_est, const DistanceImage& dist_gt,
                              const VsdParams& p) {
  if (dist_est.width != dist_test.width || dist_est.height != dist_test.height ||
      dist_gt.width != dist_test.width || dist_gt.height != dist_test.height)
    throw std::invalid_argument("VSD: the test, estimate and GT distance images differ in size");
  if (!(p.diameter > 0)) throw std::invalid_argument("VSD: the diameter must be > 0");
  const size_t n_tau = p.tau_fractions.size();
  std::vector<long long> costly(n_tau, 0);
  long long n_union = 0, n_inter = 0;
  for (size_t i = 0; i < dist_test.data.size(); ++i) {
    const double t = dist_test.data[i], e = dist_est.data[i], g = dist_gt.data[i];
    const bool vis_gt = g > 0 && (g - t <= p.delta || t == 0);
    const bool vis_est = e > 0 && (e - t <= p.delta || t == 0 || vis_gt);
    if (!vis_gt && !vis_est) continue;
    ++n_union;
    if (!(vis_gt && vis_est)) continue;
    ++n_inter;
    const double d = std::abs(g - e) / p.diameter;
    for (size_t k = 0; k < n_tau; ++k) costly[k] += d >= p.tau_fractions[k];
  }
  std::vector<double> errors(n_tau, 1.0);
  if (n_union == 0) return errors;
  for (size_t k = 0; k < n_tau; ++k)
    errors[k] = static_cast<double>(costly[k] + n_union - n_inter) / static_cast<double>(n_union);
  return errors;
}

}  // namespace gtforge
