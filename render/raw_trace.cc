#include "render/raw_trace.h"

#include <algorithm>
#include <atomic>
#include <limits>

#include "libdata/parallel.h"
#include "render/ray_check.h"
#include "render/ray_scene_impl.h"

namespace gtforge {

int64_t TraceRawPrimaryRays(const RayScene& scene, const PinholeCamera& camera,
                            const Rigid3& cam_from_world, int threads) {
  constexpr int kTile = 16;
  CheckCameraRays(camera, cam_from_world);
  const int W = camera.width, H = camera.height;
  const Rigid3 world_from_cam = Inverse(cam_from_world);
  const Eigen::Vector3f org = world_from_cam.translation.cast<float>();
  const Eigen::Matrix3f rot = world_from_cam.rotation.cast<float>();
  const RTCScene rtc = scene.impl().scene.get();
  const int tiles_x = (W + kTile - 1) / kTile, tiles_y = (H + kTile - 1) / kTile;
  std::atomic<int64_t> total{0};
  ParallelFor(tiles_x * tiles_y, threads, [&](int tile) {
    const int tx = (tile % tiles_x) * kTile, ty = (tile / tiles_x) * kTile;
    alignas(64) RTCRayHit16 rh;
    alignas(64) int valid[16];
    int64_t hits = 0;
    for (int by = ty; by < std::min(ty + kTile, H); by += 4) {
      for (int bx = tx; bx < std::min(tx + kTile, W); bx += 4) {
        for (int i = 0; i < 16; ++i) {
          const int x = bx + (i & 3), y = by + (i >> 2);
          valid[i] = (x < W && y < H) ? -1 : 0;
          const Eigen::Vector3f d = rot * Eigen::Vector3f(float((x - camera.cx) / camera.fx),
                                                          float((y - camera.cy) / camera.fy), 1.f);
          rh.ray.org_x[i] = org.x();
          rh.ray.org_y[i] = org.y();
          rh.ray.org_z[i] = org.z();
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
        rtcIntersect16(valid, rtc, &context, &rh);
        for (int i = 0; i < 16; ++i) hits += valid[i] && rh.hit.geomID[i] != RTC_INVALID_GEOMETRY_ID;
      }
    }
    total += hits;
  });
  return total;
}

}  // namespace gtforge
