// Point-to-plane ICP against a depth image (issue 17, seed 002's last step): model points visible
// at the pose estimate are moved onto the back-projected depth inside the instance's mask.
// Correspondences are projective (KinectFusion style): a posed model point is paired with the
// depth point of the pixel it projects to (rounded), if that pixel is in the mask, has depth and
// a normal, and the two are closer than the step's threshold. Each step solves the linearised
// sum ((R p + t - q) . n_q)^2 for a small camera-frame motion and applies it on the left.
// First (align_depth), the pose slides along the ray through its origin by the median depth
// difference of the projective pairs taken at any distance: keypoint PnP's error is mostly depth
// (the object's apparent size), often more than the first pair threshold, which would otherwise
// reject every pair and leave the PnP pose unrefined.
#pragma once

#include <Eigen/Core>
#include <vector>

#include "libdata/image.h"
#include "libdata/rigid3.h"

namespace gtforge {

// The back-projected depth of one mask, per pixel (row-major, width x height); a pixel without
// depth, outside the mask, or without mask neighbours on both sides has valid = 0.
struct DepthCloud {
  int width = 0, height = 0;
  std::vector<Eigen::Vector3f> points;   // camera frame, metres
  std::vector<Eigen::Vector3f> normals;  // unit, towards the camera
  std::vector<uint8_t> valid;
  int valid_count = 0;
};

// `depth_m`: camera z in metres (0 = none); `mask`: non-zero = the instance. Normals from the
// cross product of the central differences along x and y.
DepthCloud BackProjectDepth(const ImageF& depth_m, const Image8& mask, const Eigen::Matrix3d& K);

struct IcpOptions {
  int iterations = 20;
  // Pairs farther apart than the step's threshold are rejected; the threshold shrinks from
  // max_distance by `shrink` per step down to min_distance (coarse to fine).
  double max_distance = 0.05;  // m
  double min_distance = 0.005; // m
  double shrink = 0.7;
  // Levenberg damping, relative to the largest diagonal entry of the normal equations: keeps
  // motions the depth cannot observe (a sphere's rotation) near zero.
  double damping = 1e-4;
  int min_pairs = 10;          // fewer pairs: stop (the result keeps the last good pose)
  bool align_depth = true;     // slide along the ray by the median depth difference first
};

struct IcpResult {
  Rigid3 cam_from_model;
  int pairs = 0;             // at the result
  int iterations = 0;
  double depth_shift = 0;    // the depth alignment's shift along the ray (m, in z)
  double rms_before = -1;    // point-to-plane RMS (m) at the (aligned) start; -1 when too few pairs
  double rms_after = -1;     // and at the result
};

IcpResult PointToPlaneIcp(const std::vector<Eigen::Vector3d>& model_points, const Rigid3& initial,
                          const DepthCloud& target, const Eigen::Matrix3d& K, const IcpOptions& options);

}  // namespace gtforge
