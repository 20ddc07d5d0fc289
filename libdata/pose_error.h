// 6D pose errors as bop_toolkit's pose_error.py defines them (DESIGN.md §4.5), on model points
// (the model's vertices, metres) and poses cam_from_model. Distances come back in metres, pixel
// errors in pixels, angles in degrees. No I/O; VSD is in libdata/vsd.h (it needs renders).
#pragma once

#include <Eigen/Core>
#include <vector>

#include "libdata/bop.h"
#include "libdata/point_kd_tree.h"
#include "libdata/rigid3.h"

namespace gtforge {

// A symmetry of a model: model_from_model, the identity first.
struct ModelSymmetry {
  Eigen::Matrix3d rotation = Eigen::Matrix3d::Identity();
  Eigen::Vector3d translation = Eigen::Vector3d::Zero();  // metres
};

// bop_toolkit misc.get_symmetry_transformations: the identity and every symmetries_discrete
// entry, each combined with the n = ceil(pi / max_sym_disc_step) rotations by i * 2pi / n
// about every continuous axis (through its offset) when there are continuous symmetries.
std::vector<ModelSymmetry> SymmetryTransformations(const ModelInfo& info, double max_sym_disc_step = 0.01);

// A model's points with what the errors reuse: a k-d tree of them for ADD-S.
struct PosePoints {
  explicit PosePoints(std::vector<Eigen::Vector3d> model_points);
  std::vector<Eigen::Vector3d> points;  // model frame, metres
  PointKdTree tree;
};

// ADD: mean distance between the points in both poses.
double AddError(const Rigid3& est, const Rigid3& gt, const PosePoints& model);
// ADD-S / ADI: mean over GT-posed points of the distance to the nearest estimate-posed point.
double AdiError(const Rigid3& est, const Rigid3& gt, const PosePoints& model);
// Mean distance of the points' projections with K (pinhole, no distortion), pixels.
double ProjError(const Rigid3& est, const Rigid3& gt, const Eigen::Matrix3d& K, const PosePoints& model);
// re = arccos((tr(R_est R_gt^-1) - 1) / 2) in degrees, the cosine clamped to [-1, 1].
double RotationErrorDeg(const Eigen::Matrix3d& r_est, const Eigen::Matrix3d& r_gt);
// te = |t_gt - t_est|, metres.
double TranslationError(const Eigen::Vector3d& t_est, const Eigen::Vector3d& t_gt);
// MSSD = min over symmetries S of max over points |est x - gt S x|, metres.
double MssdError(const Rigid3& est, const Rigid3& gt, const PosePoints& model,
                 const std::vector<ModelSymmetry>& symmetries);
// MSPD = min over S of max over points |pi(est x) - pi(gt S x)|, pixels.
double MspdError(const Rigid3& est, const Rigid3& gt, const Eigen::Matrix3d& K, const PosePoints& model,
                 const std::vector<ModelSymmetry>& symmetries);

// bop_toolkit misc.overlapping_sphere_projections: whether the image projections of two spheres of
// `radius` centred at p1, p2 (camera frame) overlap, approximately; false when either z is 0.
bool SphereProjectionsOverlap(double radius, const Eigen::Vector3d& p1, const Eigen::Vector3d& p2);

}  // namespace gtforge
