// Visible Surface Discrepancy, bop19 variant (bop_toolkit pose_error.vsd with cost "step",
// visibility.py visib_mode "bop19"; DESIGN.md §4.5), on depth images already rendered: the
// caller renders the model alone at the estimated and the GT pose at the frame's K
// (render/renderer.h: OpenCV pixel centres, see docs/eval_pose.md) and reads the test depth.
// All depths in metres, 0 = no depth. Distances are kept in double, as bop_toolkit's are (float
// would move pixels across the tau and delta thresholds: ~1e-7 m at 1 m).
#pragma once

#include <Eigen/Core>
#include <vector>

#include "libdata/image.h"

namespace gtforge {

struct VsdParams {
  double delta = 0.015;              // visibility tolerance, metres (bop19: 15 mm)
  std::vector<double> tau_fractions;  // misalignment tolerances as fractions of the diameter
  double diameter = 0;               // metres
};

// bop19's tau list, np.arange(0.05, 0.51, 0.05): 0.05 + i * 0.05 for i = 0..9.
std::vector<double> Bop19VsdTaus();

using DistanceImage = Image<double>;

// Distance from the camera centre of each pixel's point: sqrt(X^2 + Y^2 + Z^2) with
// Z = depth * unit, X = (u - cx) Z / fx, Y = (v - cy) Z / fy (bop_toolkit
// misc.depth_im_to_dist_im_fast), in the units of depth * unit.
DistanceImage DepthToDistance(const ImageF& depth, const Eigen::Matrix3d& K, double unit = 1.0);

// The distance image (metres) of a BOP depth PNG, from the depth in mm exactly as bop_toolkit
// holds it: float32(raw) * float32(depth_scale), rounded to float32 (inout.load_depth, then
// `depth_im *= depth_scale` on the float32 array).
DistanceImage TestDistance(const Image16& raw, double depth_scale, const Eigen::Matrix3d& K);

// One VSD error per tau: with visib_gt = (d_gt > 0) and (d_gt - d_test <= delta or d_test = 0),
// visib_est = (d_est > 0) and (d_est - d_test <= delta or d_test = 0), or'ed with
// (visib_gt and d_est > 0); e = (#{inter: |d_gt - d_est| / diameter >= tau} + #union - #inter)
// / #union, 1 for every tau when the union is empty. d_* are distance images of equal size.
std::vector<double> VsdErrors(const DistanceImage& dist_test, const DistanceImage& dist_est, const DistanceImage& dist_gt,
                              const VsdParams& params);

}  // namespace gtforge
