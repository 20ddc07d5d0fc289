// Levenberg-Marquardt refinement of a pose from 2D-3D correspondences (the last step of keypoint
// PnP, issue 17): minimises sum_i r_i^T W_i r_i, r_i = pi(K (R x_i + t)) - u_i, with W_i a 2x2
// information matrix per point (PVNet's uncertainty-driven PnP uses the inverse keypoint
// covariance) or the identity. Updates are left-multiplied: R <- exp([w]x) R, t <- exp([w]x) t + dt.
#pragma once

#include <Eigen/Core>
#include <vector>

#include "libdata/rigid3.h"

namespace gtforge {

struct PnpRefinement {
  Rigid3 cam_from_model;
  double rms_px = 0;  // unweighted reprojection RMS at the result
  int iterations = 0;
};

// `information`: empty or one symmetric positive-definite matrix per point. Throws
// std::invalid_argument for fewer than 3 points, sizes that differ, or a point behind the camera
// at `initial`.
PnpRefinement RefinePosePnp(const std::vector<Eigen::Vector3d>& model_points,
                            const std::vector<Eigen::Vector2d>& image_points, const Eigen::Matrix3d& K,
                            const Rigid3& initial, const std::vector<Eigen::Matrix2d>& information = {},
                            int max_iterations = 30);

// Unweighted reprojection RMS (px) of `pose`.
double ReprojectionRms(const std::vector<Eigen::Vector3d>& model_points,
                       const std::vector<Eigen::Vector2d>& image_points, const Eigen::Matrix3d& K, const Rigid3& pose);

// exp of a rotation vector (Rodrigues).
Eigen::Matrix3d RotationFromVector(const Eigen::Vector3d& w);

}  // namespace gtforge
