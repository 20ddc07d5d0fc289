#include "render/renderer.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>

#include "libdata/parallel.h"
#include "render/pinhole_packets.h"
#include "render/ray_check.h"
#include "render/surface.h"

namespace gtforge {

namespace {

constexpr int kTile = 16;  // tile side; packets are 4x4

RayHit LaneHit(const RTCRayHit16& rh, int i) {
  RayHit h;
  if (rh.hit.geomID[i] == RTC_INVALID_GEOMETRY_ID) return h;
  h.t = rh.ray.tfar[i];
  h.instance = static_cast<int>(rh.hit.instID[0][i]);
  h.primitive = static_cast<int>(rh.hit.primID[i]);
  h.u = rh.hit.u[i];
  h.v = rh.hit.v[i];
  return h;
}

Eigen::Vector3f Shade(const RayScene& scene, const RayHit& hit, const Eigen::Vector3f& origin,
                      const Eigen::Vector3f& dir, const RenderOptions& opt) {
  const SurfacePoint p = Interpolate(scene.impl(), hit, origin, dir);
  float light = static_cast<float>(opt.ambient);
  const Eigen::Vector3f lift = p.geometric_normal * (1e-4f + 1e-5f * hit.t);
  for (const PointLight& l : opt.lights) {
    const Eigen::Vector3f to_light = l.position.cast<float>() - p.position;
    const float ndotl = p.shading_normal.dot(to_light.normalized());
    if (ndotl <= 0 || p.geometric_normal.dot(to_light) <= 0) continue;
    if (opt.shadows && scene.Occluded(p.position + lift, to_light, 0.f, 0.9999f)) continue;
    light += static_cast<float>(l.intensity) * ndotl;
  }
  return p.albedo * light;
}

Eigen::Vector3f Background(const RenderOptions& opt, const PinholeCamera& cam, double u, double v) {
  if (!opt.background_image || opt.background_image->empty()) return opt.background;
  const Image8& bg = *opt.background_image;
  return SampleBilinear(bg, static_cast<float>((u + 0.5) * bg.width / cam.width - 0.5),
                        static_cast<float>((v + 0.5) * bg.height / cam.height - 0.5));
}

void StoreRgb(Image8& rgb, int x, int y, const Eigen::Vector3f& c) {
  for (int k = 0; k < 3; ++k) {
    rgb.at(x, y, k) = static_cast<uint8_t>(std::lround(std::clamp(c[k], 0.f, 1.f) * 255.f));
  }
}

}  // namespace

FrameBuffers RenderFrame(const RayScene& scene, const PinholeCamera& camera,
                         const Rigid3& cam_from_world, const RenderOptions& opt) {
  camera.Check();
  CheckCameraRays(camera, cam_from_world);
  const int W = camera.width, H = camera.height, S = std::max(1, opt.supersample);
  FrameBuffers out;
  out.depth = ImageF(W, H, 1, 0.f);
  out.instance = ImageI(W, H, 1, -1);
  if (opt.rgb) out.rgb = Image8(W, H, 3, 0);
  if (opt.normals) out.normals = ImageF(W, H, 3, 0.f);
  const WorldCamera wc(camera, cam_from_world);
  const RTCScene rtc_scene = scene.impl().scene.get();
  const Eigen::Matrix3f cam_from_world_r = cam_from_world.rotation.cast<float>();
  const int tiles_x = (W + kTile - 1) / kTile, tiles_y = (H + kTile - 1) / kTile;

  ParallelFor(tiles_x * tiles_y, opt.threads, [&](int tile) {
    const int tx = (tile % tiles_x) * kTile, ty = (tile / tiles_x) * kTile;
    const int x_end = std::min(tx + kTile, W), y_end = std::min(ty + kTile, H);
    alignas(64) RTCRayHit16 rh;
    alignas(64) int valid[16];
    for (int by = ty; by < y_end; by += 4) {
      for (int bx = tx; bx < x_end; bx += 4) {
        TraceBlock(rtc_scene, wc, bx, by, x_end, y_end, rh, valid);
        for (int i = 0; i < 16; ++i) {
          if (!valid[i]) continue;
          const int x = bx + (i & 3), y = by + (i >> 2);
          const RayHit hit = LaneHit(rh, i);
          if (hit.instance >= 0) {
            out.depth.at(x, y) = hit.t;
            out.instance.at(x, y) = hit.instance;
          }
          if (!opt.rgb && !opt.normals) continue;
          const Eigen::Vector3f dir(rh.ray.dir_x[i], rh.ray.dir_y[i], rh.ray.dir_z[i]);
          if (opt.normals && hit.instance >= 0) {
            const Eigen::Vector3f n =
                cam_from_world_r * Interpolate(scene.impl(), hit, wc.origin, dir).shading_normal;
            for (int k = 0; k < 3; ++k) out.normals.at(x, y, k) = n[k];
          }
          if (!opt.rgb) continue;
          if (S == 1) {
            StoreRgb(out.rgb, x, y,
                     hit.instance >= 0 ? Shade(scene, hit, wc.origin, dir, opt)
                                       : Background(opt, camera, x, y));
            continue;
          }
          Eigen::Vector3f sum = Eigen::Vector3f::Zero();
          for (int sy = 0; sy < S; ++sy) {
            for (int sx = 0; sx < S; ++sx) {
              const double u = x + (sx + 0.5) / S - 0.5, v = y + (sy + 0.5) / S - 0.5;
              const Eigen::Vector3f d = wc.Direction(u, v);
              const RayHit h = scene.Intersect(wc.origin, d);
              sum += h.instance >= 0 ? Shade(scene, h, wc.origin, d, opt)
                                     : Background(opt, camera, u, v);
            }
          }
          StoreRgb(out.rgb, x, y, sum / float(S * S));
        }
      }
    }
  });
  embree::CheckDevice(scene.impl().library->device.get(), "rendering a frame");
  return out;
}

Silhouette RenderSilhouette(const RayScene& scene, const PinholeCamera& camera,
                            const Rigid3& cam_from_world, int threads, const ImageI* first_hit) {
  camera.Check();
  const int W = camera.width, H = camera.height;
  if (first_hit && (first_hit->width != W || first_hit->height != H))
    throw std::invalid_argument("RenderSilhouette: first-hit map is " + std::to_string(first_hit->width) + "x" +
                                std::to_string(first_hit->height) + ", camera " + std::to_string(W) + "x" +
                                std::to_string(H));
  const std::vector<bool>& enabled = scene.impl().enabled;
  auto known_hit = [&](int x, int y) {  // the full scene's first hit is one of this scene's instances
    if (!first_hit || x < 0 || x >= W || y < 0 || y >= H) return false;
    const int inst = first_hit->at(x, y);
    return inst >= 0 && (enabled.empty() || (static_cast<size_t>(inst) < enabled.size() && enabled[inst]));
  };
  CheckCameraRays(camera, cam_from_world, -W - 0.5, 2 * W - 0.5, -H - 0.5, 2 * H - 0.5);  // the 3W x 3H canvas
  // Canvas bounds [x_lo, x_hi) x [y_lo, y_hi), shrunk to the projected bbox of the vertices
  // when the whole object is in front of the camera.
  int x_lo = -W, x_hi = 2 * W, y_lo = -H, y_hi = 2 * H;
  {
    const auto& s = scene.impl();
    double u_min = INFINITY, u_max = -INFINITY, v_min = INFINITY, v_max = -INFINITY;
    bool in_front = true;
    for (size_t i = 0; i < s.instances.size() && in_front; ++i) {
      if (!s.enabled.empty() && !s.enabled[i]) continue;
      const Rigid3 cam_from_model = cam_from_world * s.instances[i].world_from_model;
      for (const auto& vtx : s.library->meshes[s.instances[i].mesh].vertices) {
        const Eigen::Vector3d p = cam_from_model * vtx.cast<double>();
        if (p.z() <= 1e-6) {
          in_front = false;
          break;
        }
        const Eigen::Vector2d uv = camera.Project(p);
        u_min = std::min(u_min, uv.x());
        u_max = std::max(u_max, uv.x());
        v_min = std::min(v_min, uv.y());
        v_max = std::max(v_max, uv.y());
      }
    }
    if (in_front) {
      x_lo = std::max(x_lo, static_cast<int>(std::floor(u_min)) - 1);
      x_hi = std::min(x_hi, static_cast<int>(std::ceil(u_max)) + 2);
      y_lo = std::max(y_lo, static_cast<int>(std::floor(v_min)) - 1);
      y_hi = std::min(y_hi, static_cast<int>(std::ceil(v_max)) + 2);
    }
  }
  Silhouette out;
  out.mask = Image8(W, H, 1, 0);
  if (x_lo >= x_hi || y_lo >= y_hi) return out;
  const WorldCamera wc(camera, cam_from_world);
  const RTCScene rtc_scene = scene.impl().scene.get();
  const int tiles_x = (x_hi - x_lo + kTile - 1) / kTile, tiles_y = (y_hi - y_lo + kTile - 1) / kTile;
  struct TileStats {
    long long count = 0;
    int min_x = std::numeric_limits<int>::max(), min_y = std::numeric_limits<int>::max();
    int max_x = std::numeric_limits<int>::min(), max_y = std::numeric_limits<int>::min();
  };
  std::vector<TileStats> stats(tiles_x * tiles_y);
  ParallelFor(tiles_x * tiles_y, threads, [&](int tile) {
    const int tx = x_lo + (tile % tiles_x) * kTile, ty = y_lo + (tile / tiles_x) * kTile;
    const int x_end = std::min(tx + kTile, x_hi), y_end = std::min(ty + kTile, y_hi);
    alignas(64) RTCRayHit16 rh;
    alignas(64) int valid[16];
    TileStats& st = stats[tile];
    auto add = [&](int x, int y) {
      ++st.count;
      st.min_x = std::min(st.min_x, x);
      st.max_x = std::max(st.max_x, x);
      st.min_y = std::min(st.min_y, y);
      st.max_y = std::max(st.max_y, y);
      if (x >= 0 && x < W && y >= 0 && y < H) out.mask.at(x, y) = 1;
    };
    for (int by = ty; by < y_end; by += 4) {
      for (int bx = tx; bx < x_end; bx += 4) {
        unsigned known = 0, in_range = 0;
        for (int i = 0; i < 16; ++i) {
          const int x = bx + (i & 3), y = by + (i >> 2);
          if (x >= x_end || y >= y_end) continue;
          in_range |= 1u << i;
          if (known_hit(x, y)) {
            known |= 1u << i;
            add(x, y);
          }
        }
        if (known == in_range) continue;  // every ray of the block is known to hit
        TraceBlock(rtc_scene, wc, bx, by, x_end, y_end, rh, valid, known);
        for (int i = 0; i < 16; ++i) {
          if (valid[i] && rh.hit.geomID[i] != RTC_INVALID_GEOMETRY_ID) add(bx + (i & 3), by + (i >> 2));
        }
      }
    }
  });
  out.min_x = out.min_y = std::numeric_limits<int>::max();
  out.max_x = out.max_y = std::numeric_limits<int>::min();
  for (const auto& st : stats) {
    out.count_all += st.count;
    out.min_x = std::min(out.min_x, st.min_x);
    out.min_y = std::min(out.min_y, st.min_y);
    out.max_x = std::max(out.max_x, st.max_x);
    out.max_y = std::max(out.max_y, st.max_y);
  }
  if (out.count_all == 0) out.min_x = out.min_y = 0, out.max_x = out.max_y = -1;
  return out;
}

}  // namespace gtforge
