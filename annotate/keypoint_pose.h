// Pose from 2D keypoints (issue 17; seed 002 §4.1, PVNet): OpenCV's EPnP or SQPnP for the start,
// then Levenberg-Marquardt on the reprojection error (libdata/pnp_refine.h), weighted by each
// keypoint's inverse covariance when the voting gives one.
#pragma once

#include <Eigen/Core>
#include <string>
#include <vector>

#include "libdata/pnp_refine.h"
#include "libdata/rigid3.h"

namespace gtforge {

enum class PnpMethod { kEpnp, kSqpnp };

// "epnp" / "sqpnp"; throws std::invalid_argument for anything else.
PnpMethod ParsePnpMethod(const std::string& name);

struct KeypointPose {
  Rigid3 initial;       // the EPnP / SQPnP solution
  PnpRefinement refined;
};

// `covariances`: empty, or one per keypoint (px^2): the weights are (C + floor^2 I)^-1, with
// `covariance_floor_px` keeping confident keypoints from dominating. Throws std::runtime_error when
// OpenCV finds no solution or a keypoint ends behind the camera, std::invalid_argument for fewer
// than 4 points (EPnP and SQPnP need 4 and 3; 4 for both here).
KeypointPose SolveKeypointPose(const std::vector<Eigen::Vector3d>& model_points,
                               const std::vector<Eigen::Vector2d>& image_points, const Eigen::Matrix3d& K,
                               PnpMethod method, const std::vector<Eigen::Matrix2d>& covariances = {},
                               double covariance_floor_px = 0.5);

}  // namespace gtforge
