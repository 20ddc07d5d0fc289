#include "libdata/icp.h"

#include <Eigen/Cholesky>
#include <algorithm>
#include <cmath>

#include "libdata/pnp_refine.h"

namespace gtforge {

DepthCloud BackProjectDepth(const ImageF& depth, const Image8& mask, const Eigen::Matrix3d& K) {
  DepthCloud c;
  c.width = depth.width;
  c.height = depth.height;
  const size_t n = static_cast<size_t>(c.width) * c.height;
  c.points.assign(n, Eigen::Vector3f::Zero());
  c.normals.assign(n, Eigen::Vector3f::Zero());
  c.valid.assign(n, 0);
  std::vector<uint8_t> has(n, 0);
  for (int y = 0; y < c.height; ++y)
    for (int x = 0; x < c.width; ++x) {
      const float z = depth.at(x, y);
      if (!(z > 0) || !std::isfinite(z) || !mask.at(x, y)) continue;
      const size_t i = static_cast<size_t>(y) * c.width + x;
      c.points[i] = Eigen::Vector3f(static_cast<float>((x - K(0, 2)) / K(0, 0) * z),
                                    static_cast<float>((y - K(1, 2)) / K(1, 1) * z), z);
      has[i] = 1;
    }
  for (int y = 1; y + 1 < c.height; ++y)
    for (int x = 1; x + 1 < c.width; ++x) {
      const size_t i = static_cast<size_t>(y) * c.width + x;
      if (!has[i] || !has[i - 1] || !has[i + 1] || !has[i - c.width] || !has[i + c.width]) continue;
      Eigen::Vector3f nrm = (c.points[i + 1] - c.points[i - 1]).cross(c.points[i + c.width] - c.points[i - c.width]);
      if (!(nrm.norm() > 0)) continue;
      nrm.normalize();
      if (nrm.dot(c.points[i]) > 0) nrm = -nrm;
      c.normals[i] = nrm;
      c.valid[i] = 1;
      ++c.valid_count;
    }
  return c;
}

namespace {

struct Pairs {
  Eigen::Matrix<double, 6, 6> jtj = Eigen::Matrix<double, 6, 6>::Zero();
  Eigen::Matrix<double, 6, 1> jtr = Eigen::Matrix<double, 6, 1>::Zero();
  double sum_r2 = 0;
  int count = 0;
  double Rms() const { return count ? std::sqrt(sum_r2 / count) : -1; }
};

// The pixel of t that the camera point p projects to (K, rounded to the nearest pixel), if it
// is inside the image and holds a valid point; -1 otherwise.
long ProjectiveIndex(const Eigen::Vector3d& p, const DepthCloud& t, const Eigen::Matrix3d& K) {
  if (!(p.z() > 0)) return -1;
  const long u = std::lround(K(0, 0) * p.x() / p.z() + K(0, 2)), v = std::lround(K(1, 1) * p.y() / p.z() + K(1, 2));
  if (u < 0 || v < 0 || u >= t.width || v >= t.height) return -1;
  const size_t i = static_cast<size_t>(v) * t.width + u;
  return t.valid[i] ? static_cast<long>(i) : -1;
}

Pairs Associate(const std::vector<Eigen::Vector3d>& model, const Rigid3& pose, const DepthCloud& t,
                const Eigen::Matrix3d& K, double max_distance) {
  Pairs s;
  for (const Eigen::Vector3d& x : model) {
    const Eigen::Vector3d p = pose * x;
    const long i = ProjectiveIndex(p, t, K);
    if (i < 0) continue;
    const Eigen::Vector3d q = t.points[i].cast<double>(), n = t.normals[i].cast<double>();
    if ((p - q).norm() > max_distance) continue;
    const double r = (p - q).dot(n);
    Eigen::Matrix<double, 6, 1> j;
    j << p.cross(n), n;
    s.jtj += j * j.transpose();
    s.jtr += j * r;
    s.sum_r2 += r * r;
    ++s.count;
  }
  return s;
}

// The median of q.z - p.z over the projective pairs (at any distance); false with fewer than
// min_pairs of them.
bool MedianDepthDifference(const std::vector<Eigen::Vector3d>& model, const Rigid3& pose, const DepthCloud& t,
                           const Eigen::Matrix3d& K, int min_pairs, double& median) {
  std::vector<double> dz;
  for (const Eigen::Vector3d& x : model) {
    const Eigen::Vector3d p = pose * x;
    const long i = ProjectiveIndex(p, t, K);
    if (i >= 0) dz.push_back(t.points[i].z() - p.z());
  }
  if (static_cast<int>(dz.size()) < std::max(min_pairs, 1)) return false;
  std::nth_element(dz.begin(), dz.begin() + dz.size() / 2, dz.end());
  median = dz[dz.size() / 2];
  return std::isfinite(median);
}

}  // namespace

IcpResult PointToPlaneIcp(const std::vector<Eigen::Vector3d>& model, const Rigid3& initial, const DepthCloud& target,
                          const Eigen::Matrix3d& K, const IcpOptions& o) {
  IcpResult out;
  out.cam_from_model = initial;
  double dz = 0;
  if (o.align_depth && initial.translation.z() > 0 && MedianDepthDifference(model, initial, target, K, o.min_pairs, dz)) {
    // t + dz t / t_z: every point's depth moves by dz, the origin's projection stays.
    out.cam_from_model.translation += dz / initial.translation.z() * initial.translation;
    out.depth_shift = dz;
  }
  auto threshold = [&](int step) { return std::max(o.min_distance, o.max_distance * std::pow(o.shrink, step)); };
  Pairs s = Associate(model, out.cam_from_model, target, K, threshold(0));
  if (s.count < o.min_pairs) {
    out.cam_from_model = initial;  // nothing to refine against: the pose is left as given
    out.depth_shift = 0;
    return out;
  }
  out.rms_before = s.Rms();
  out.pairs = s.count;
  out.rms_after = out.rms_before;
  for (int it = 0; it < o.iterations; ++it) {
    Eigen::Matrix<double, 6, 6> a = s.jtj;
    a.diagonal().array() += o.damping * s.jtj.diagonal().maxCoeff() + 1e-12;
    const Eigen::Matrix<double, 6, 1> delta = -a.ldlt().solve(s.jtr);
    if (!delta.allFinite()) break;
    const Eigen::Matrix3d dr = RotationFromVector(delta.head<3>());
    const Rigid3 next(dr * out.cam_from_model.rotation, dr * out.cam_from_model.translation + delta.tail<3>());
    const Pairs ns = Associate(model, next, target, K, threshold(it + 1));
    if (ns.count < o.min_pairs) break;
    out.cam_from_model = next;
    out.iterations = it + 1;
    s = ns;
    out.pairs = s.count;
    out.rms_after = s.Rms();
    if (delta.norm() < 1e-7 && threshold(it + 1) == o.min_distance) break;
  }
  return out;
}

}  // namespace gtforge
