// Rays Embree accepts. Embree asserts (and aborts the process) on a ray whose origin or direction
// has a component that is not finite or beyond +-1.844e18 (its FLT_LARGE), or whose tnear / tfar is
// NaN. Every ray gtforge builds is checked here first, so bad numbers become an exception naming
// the camera, never an abort inside Embree.
#pragma once

#include <Eigen/Core>

#include "libdata/camera.h"
#include "libdata/rigid3.h"

namespace gtforge {

// The largest |component| of a ray origin or direction handed to Embree (below its FLT_LARGE).
constexpr float kMaxRayComponent = 1e18f;

// True when Embree accepts the ray: finite origin and direction components within
// kMaxRayComponent, tnear and tfar not NaN (either may be infinite).
bool RayIsValid(const Eigen::Vector3f& origin, const Eigen::Vector3f& direction, float tnear, float tfar);

// Throws std::invalid_argument "<what>: camera ray ... is not valid (...)" unless RayIsValid holds.
void CheckRay(const Eigen::Vector3f& origin, const Eigen::Vector3f& direction, float tnear, float tfar,
              const char* what);

// Throws std::invalid_argument naming the camera values when any ray of `camera` at
// `cam_from_world` (origin = camera centre, direction through (u, v), as float) with u in
// [u_lo, u_hi], v in [v_lo, v_hi] would not be valid: non-finite or extreme fx, fy, cx, cy or pose.
// Ray directions are affine in (u, v), so the four corners bound every component.
void CheckCameraRays(const PinholeCamera& camera, const Rigid3& cam_from_world, double u_lo, double u_hi,
                     double v_lo, double v_hi);
// The same for the image itself: u in [-0.5, width - 0.5], v in [-0.5, height - 0.5] (sub-pixel samples).
void CheckCameraRays(const PinholeCamera& camera, const Rigid3& cam_from_world);

}  // namespace gtforge
