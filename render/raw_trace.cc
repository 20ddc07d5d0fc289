#include "render/raw_trace.h"

#include <algorithm>
#include <atomic>
#include <cmath>

#include "libdata/parallel.h"
#include "render/pinhole_packets.h"
#include "render/ray_check.h"
#include "render/ray_scene_impl.h"

namespace gtforge {

int64_t TraceRawPrimaryRays(const RayScene& scene, const PinholeCamera& camera,
                            const Rigid3& cam_from_world, int threads) {
  constexpr int kTile = 16;
  CheckCameraRays(camera, cam_from_world);
  const int W = camera.width, H = camera.height;
  const WorldCamera wc(camera, cam_from_world);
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
        TraceBlock(rtc, wc, bx, by, W, H, rh, valid);
        for (int i = 0; i < 16; ++i) hits += valid[i] && rh.hit.geomID[i] != RTC_INVALID_GEOMETRY_ID;
      }
    }
    total += hits;
  });
  return total;
}

int64_t TraceRawIncoherentRays(const RayScene& scene, const std::vector<Eigen::Vector3f>& origins,
                               const std::vector<Eigen::Vector3f>& directions, int threads) {
  constexpr int kBatch = 4096;
  const int n = static_cast<int>(std::min(origins.size(), directions.size()));
  const RTCScene rtc = scene.impl().scene.get();
  std::atomic<int64_t> total{0};
  ParallelFor((n + kBatch - 1) / kBatch, threads, [&](int batch) {
    RTCIntersectContext context;
    rtcInitIntersectContext(&context);
    int64_t hits = 0;
    for (int i = batch * kBatch; i < std::min(n, (batch + 1) * kBatch); ++i) {
      RTCRayHit rh = MakeRayHit(origins[i], directions[i], 0.f, INFINITY);
      rtcIntersect1(rtc, &context, &rh);
      hits += rh.hit.geomID != RTC_INVALID_GEOMETRY_ID;
    }
    total += hits;
  });
  return total;
}

}  // namespace gtforge
