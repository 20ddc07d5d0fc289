// Internal to render/: 16-ray packets of a pinhole camera over 4x4 pixel blocks, the primary-ray
// pattern of Embree's tutorials, shared by the frame renderer and the raw-Embree baseline.
#pragma once

#include <limits>

#include "libdata/camera.h"
#include "libdata/rigid3.h"
#include "render/ray_scene_impl.h"

namespace gtforge {

// Camera centre and rotation in world coordinates, as floats for Embree.
struct WorldCamera {
  Eigen::Vector3f origin;
  Eigen::Matrix3f world_from_cam;
  const PinholeCamera* camera;

  WorldCamera(const PinholeCamera& cam, const Rigid3& cam_from_world) : camera(&cam) {
    const Rigid3 world_from_cam_pose = Inverse(cam_from_world);
    origin = world_from_cam_pose.translation.cast<float>();
    world_from_cam = world_from_cam_pose.rotation.cast<float>();
  }
  // World direction of the ray through (u, v); its parameter t is camera depth.
  Eigen::Vector3f Direction(double u, double v) const {
    return world_from_cam * camera->RayDirection(u, v).cast<float>();
  }
};

// Traces the 4x4 block with top-left pixel (x0, y0) as one coherent rtcIntersect16; lanes outside
// [x_end, y_end) and lanes whose bit is set in `skip` (bit i = lane i) are masked (valid[i] = 0).
inline void TraceBlock(RTCScene scene, const WorldCamera& wc, int x0, int y0, int x_end, int y_end,
                       RTCRayHit16& rh, int valid[16], unsigned skip = 0) {
  for (int i = 0; i < 16; ++i) {
    const int x = x0 + (i & 3), y = y0 + (i >> 2);
    valid[i] = (x < x_end && y < y_end && !(skip >> i & 1u)) ? -1 : 0;
    const Eigen::Vector3f d = wc.Direction(x, y);
    rh.ray.org_x[i] = wc.origin.x();
    rh.ray.org_y[i] = wc.origin.y();
    rh.ray.org_z[i] = wc.origin.z();
    rh.ray.dir_x[i] = d.x();
    rh.ray.dir_y[i] = d.y();
    rh.ray.dir_z[i] = d.z();
    rh.ray.tnear[i] = 0.f;
    rh.ray.tfar[i] = std::numeric_limits<float>::infinity();
    rh.ray.mask[i] = 0xFFFFFFFFu;
    rh.ray.time[i] = 0.f;
    rh.ray.flags[i] = 0;
    rh.hit.geomID[i] = RTC_INVALID_GEOMETRY_ID;
    rh.hit.instID[0][i] = RTC_INVALID_GEOMETRY_ID;
  }
  RTCIntersectContext context;
  rtcInitIntersectContext(&context);
  context.flags = RTC_INTERSECT_CONTEXT_FLAG_COHERENT;
  rtcIntersect16(valid, scene, &context, &rh);
}

}  // namespace gtforge
