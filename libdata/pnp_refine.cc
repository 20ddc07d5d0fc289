#include "libdata/pnp_refine.h"

#include <Eigen/Cholesky>
#include <Eigen/Geometry>
#include <cmath>
#include <stdexcept>
#include <string>

namespace gtforge {

Eigen::Matrix3d RotationFromVector(const Eigen::Vector3d& w) {
  const double angle = w.norm();
  if (angle < 1e-12) return Eigen::Matrix3d::Identity();
  return Eigen::AngleAxisd(angle, w / angle).toRotationMatrix();
}

double ReprojectionRms(const std::vector<Eigen::Vector3d>& model_points,
                       const std::vector<Eigen::Vector2d>& image_points, const Eigen::Matrix3d& K, const Rigid3& pose) {
  double sum = 0;
  for (size_t i = 0; i < model_points.size(); ++i) {
    const Eigen::Vector3d p = K * (pose * model_points[i]);
    sum += (p.head<2>() / p.z() - image_points[i]).squaredNorm();
  }
  return model_points.empty() ? 0 : std::sqrt(sum / model_points.size());
}

namespace {

// Weighted cost; +inf when a point is not in front of the camera.
double Cost(const std::vector<Eigen::Vector3d>& x, const std::vector<Eigen::Vector2d>& u, const Eigen::Matrix3d& K,
            const Rigid3& pose, const std::vector<Eigen::Matrix2d>& info) {
  double cost = 0;
  for (size_t i = 0; i < x.size(); ++i) {
    const Eigen::Vector3d p = K * (pose * x[i]);
    if (!(p.z() > 0)) return INFINITY;
    const Eigen::Vector2d r = p.head<2>() / p.z() - u[i];
    cost += info.empty() ? r.squaredNorm() : r.dot(info[i] * r);
  }
  return cost;
}

}  // namespace

PnpRefinement RefinePosePnp(const std::vector<Eigen::Vector3d>& x, const std::vector<Eigen::Vector2d>& u,
                            const Eigen::Matrix3d& K, const Rigid3& initial,
                            const std::vector<Eigen::Matrix2d>& info, int max_iterations) {
  if (x.size() < 3 || x.size() != u.size() || (!info.empty() && info.size() != x.size()))
    throw std::invalid_argument("PnP refinement: needs >= 3 points and as many image points (and weights), got " +
                                std::to_string(x.size()) + " and " + std::to_string(u.size()));
  PnpRefinement out{initial, 0, 0};
  double cost = Cost(x, u, K, initial, info);
  if (!std::isfinite(cost)) throw std::invalid_argument("PnP refinement: a point is behind the camera at the start");
  double lambda = 1e-3;
  for (int it = 0; it < max_iterations; ++it) {
    Eigen::Matrix<double, 6, 6> jtj = Eigen::Matrix<double, 6, 6>::Zero();
    Eigen::Matrix<double, 6, 1> jtr = Eigen::Matrix<double, 6, 1>::Zero();
    for (size_t i = 0; i < x.size(); ++i) {
      const Eigen::Vector3d p = out.cam_from_model * x[i];
      const double iz = 1 / p.z();
      Eigen::Matrix<double, 2, 3> dproj;
      dproj << K(0, 0) * iz, 0, -K(0, 0) * p.x() * iz * iz, 0, K(1, 1) * iz, -K(1, 1) * p.y() * iz * iz;
      Eigen::Matrix3d skew;  // d(p)/d(w) = -[p]x
      skew << 0, p.z(), -p.y(), -p.z(), 0, p.x(), p.y(), -p.x(), 0;
      Eigen::Matrix<double, 2, 6> j;
      j << dproj * skew, dproj;
      const Eigen::Vector3d q = K * p;
      const Eigen::Vector2d r = q.head<2>() / q.z() - u[i];
      const Eigen::Matrix2d w = info.empty() ? Eigen::Matrix2d::Identity() : info[i];
      jtj += j.transpose() * w * j;
      jtr += j.transpose() * w * r;
    }
    bool improved = false;
    for (int tries = 0; tries < 10 && !improved; ++tries) {
      Eigen::Matrix<double, 6, 6> a = jtj;
      a.diagonal() += lambda * jtj.diagonal().cwiseMax(1e-12);
      const Eigen::Matrix<double, 6, 1> delta = -a.ldlt().solve(jtr);
      const Eigen::Matrix3d dr = RotationFromVector(delta.head<3>());
      const Rigid3 next(dr * out.cam_from_model.rotation, dr * out.cam_from_model.translation + delta.tail<3>());
      const double next_cost = Cost(x, u, K, next, info);
      if (next_cost < cost) {
        improved = true;
        const double gain = cost - next_cost;
        out.cam_from_model = next;
        cost = next_cost;
        lambda = std::max(lambda / 10, 1e-9);
        if (gain < 1e-12 * (1 + cost) || delta.norm() < 1e-12) it = max_iterations;
      } else {
        lambda *= 10;
      }
    }
    out.iterations = std::min(it, max_iterations - 1) + 1;
    if (!improved) break;
  }
  out.rms_px = ReprojectionRms(x, u, K, out.cam_from_model);
  return out;
}

}  // namespace gtforge
