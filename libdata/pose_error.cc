#include "libdata/pose_error.h"

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <limits>

namespace gtforge {

namespace {

// K (R x + t), divided by its third coordinate: bop_toolkit misc.project_pts.
Eigen::Vector2d Project(const Eigen::Matrix3d& K, const Eigen::Matrix3d& r, const Eigen::Vector3d& t,
                        const Eigen::Vector3d& x) {
  const Eigen::Vector3d p = K * (r * x + t);
  return p.head<2>() / p.z();
}

}  // namespace

std::vector<ModelSymmetry> SymmetryTransformations(const ModelInfo& info, double max_sym_disc_step) {
  std::vector<ModelSymmetry> discrete(1);
  for (const Eigen::Matrix4d& m : info.symmetries_discrete)
    discrete.push_back({m.topLeftCorner<3, 3>(), m.topRightCorner<3, 1>()});
  std::vector<ModelSymmetry> continuous;
  for (const ContinuousSymmetry& s : info.symmetries_continuous) {
    const int steps = static_cast<int>(std::ceil(M_PI / max_sym_disc_step));
    const double step = 2.0 * M_PI / steps;
    for (int i = 0; i < steps; ++i) {
      const Eigen::Matrix3d r = Eigen::AngleAxisd(i * step, s.axis.normalized()).toRotationMatrix();
      continuous.push_back({r, -(r * s.offset) + s.offset});
    }
  }
  if (continuous.empty()) return discrete;
  std::vector<ModelSymmetry> out;
  out.reserve(discrete.size() * continuous.size());
  for (const ModelSymmetry& d : discrete)
    for (const ModelSymmetry& c : continuous)
      out.push_back({c.rotation * d.rotation, c.rotation * d.translation + c.translation});
  return out;
}

PosePoints::PosePoints(std::vector<Eigen::Vector3d> model_points)
    : points(std::move(model_points)), tree(points) {}

double AddError(const Rigid3& est, const Rigid3& gt, const PosePoints& model) {
  double sum = 0;
  for (const Eigen::Vector3d& x : model.points) sum += ((est * x) - (gt * x)).norm();
  return sum / model.points.size();
}

double AdiError(const Rigid3& est, const Rigid3& gt, const PosePoints& model) {
  // The nearest estimate-posed point to gt x is est y for the model point y nearest to
  // est^-1 gt x (rigid maps keep distances), so one tree over the model serves every pose.
  // Queried in the tree's order, batched per leaf; summed in the model's order.
  const Rigid3 est_model_from_gt_model = Inverse(est) * gt;
  const std::vector<Eigen::Vector3d>& pts = model.tree.points();
  std::vector<Eigen::Vector3d> queries(pts.size());
  for (size_t k = 0; k < pts.size(); ++k) queries[k] = est_model_from_gt_model * pts[k];
  const std::vector<double> tree_order = model.tree.NearestDistancesNearOwnPoints(queries);
  const std::vector<int>& index = model.tree.input_index();
  std::vector<double> dist(pts.size());
  for (size_t k = 0; k < pts.size(); ++k) dist[index[k]] = tree_order[k];
  double sum = 0;
  for (double d : dist) sum += d;
  return sum / model.points.size();
}

double ProjError(const Rigid3& est, const Rigid3& gt, const Eigen::Matrix3d& K, const PosePoints& model) {
  double sum = 0;
  for (const Eigen::Vector3d& x : model.points)
    sum += (Project(K, est.rotation, est.translation, x) - Project(K, gt.rotation, gt.translation, x)).norm();
  return sum / model.points.size();
}

double RotationErrorDeg(const Eigen::Matrix3d& r_est, const Eigen::Matrix3d& r_gt) {
  const double c = std::clamp(0.5 * ((r_est * r_gt.inverse()).trace() - 1.0), -1.0, 1.0);
  return 180.0 * std::acos(c) / M_PI;
}

double TranslationError(const Eigen::Vector3d& t_est, const Eigen::Vector3d& t_gt) {
  return (t_gt - t_est).norm();
}

// min over S of max over x of dist(x, S), exactly, with most of the work skipped: a spread
// sample of the points gives each S a lower bound on its max; the symmetries are then taken in
// increasing bound order, one whose bound is not below the best so far is skipped, and the
// inner max starts at the point that set the best (the likeliest to be large again) and stops
// once it reaches the best (it can only grow). Every max taken to the end is over all points,
// so the minimum is the same number as the plain double loop's.
template <typename Dist>
static double MinMaxOverSymmetries(const std::vector<ModelSymmetry>& symmetries, size_t n, Dist dist) {
  const size_t stride = std::max<size_t>(1, n / 64);
  std::vector<std::pair<double, size_t>> bound(symmetries.size());  // (sample max, symmetry)
  for (size_t s = 0; s < symmetries.size(); ++s) {
    double m = 0;
    for (size_t i = 0; i < n; i += stride) m = std::max(m, dist(s, i));
    bound[s] = {m, s};
  }
  std::sort(bound.begin(), bound.end());
  double best = std::numeric_limits<double>::infinity();
  size_t best_point = 0;
  for (const auto& [lower, s] : bound) {
    if (lower >= best) break;  // sorted: no later symmetry can be below the best either
    double worst = std::max(lower, dist(s, best_point));
    size_t worst_point = best_point;
    for (size_t i = 0; i < n && worst < best; ++i) {
      const double d = dist(s, i);
      if (d > worst) worst = d, worst_point = i;
    }
    if (worst < best) best = worst, best_point = worst_point;
  }
  return best;
}

double MssdError(const Rigid3& est, const Rigid3& gt, const PosePoints& model,
                 const std::vector<ModelSymmetry>& symmetries) {
  std::vector<Eigen::Vector3d> posed(model.points.size());
  for (size_t i = 0; i < posed.size(); ++i) posed[i] = est * model.points[i];
  std::vector<Rigid3> gt_sym;
  for (const ModelSymmetry& s : symmetries)
    gt_sym.emplace_back(gt.rotation * s.rotation, gt.rotation * s.translation + gt.translation);
  return MinMaxOverSymmetries(symmetries, posed.size(), [&](size_t s, size_t i) {
    return (posed[i] - gt_sym[s] * model.points[i]).norm();
  });
}

double MspdError(const Rigid3& est, const Rigid3& gt, const Eigen::Matrix3d& K, const PosePoints& model,
                 const std::vector<ModelSymmetry>& symmetries) {
  std::vector<Eigen::Vector2d> projected(model.points.size());
  for (size_t i = 0; i < projected.size(); ++i)
    projected[i] = Project(K, est.rotation, est.translation, model.points[i]);
  std::vector<Rigid3> gt_sym;
  for (const ModelSymmetry& s : symmetries)
    gt_sym.emplace_back(gt.rotation * s.rotation, gt.rotation * s.translation + gt.translation);
  return MinMaxOverSymmetries(symmetries, projected.size(), [&](size_t s, size_t i) {
    return (projected[i] - Project(K, gt_sym[s].rotation, gt_sym[s].translation, model.points[i])).norm();
  });
}

bool SphereProjectionsOverlap(double radius, const Eigen::Vector3d& p1, const Eigen::Vector3d& p2) {
  if (p1.z() == 0 || p2.z() == 0) return false;
  const double dist = ((p1 / p1.z()).head<2>() - (p2 / p2.z()).head<2>()).norm();
  return dist < radius * (1.0 / p1.z() + 1.0 / p2.z());
}

}  // namespace gtforge
