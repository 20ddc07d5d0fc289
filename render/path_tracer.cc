#include "render/path_tracer.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include "libdata/parallel.h"
#include "libdata/random.h"
#include "render/pinhole_packets.h"
#include "render/ray_check.h"
#include "render/surface.h"

namespace gtforge {

namespace {

constexpr int kTile = 16;
constexpr int kRouletteDepth = 3;

struct FirstHit {
  Eigen::Vector3f albedo = Eigen::Vector3f::Zero(), normal = Eigen::Vector3f::Zero();
};

// One frame's fixed inputs of the integrator.
struct Tracer {
  const RayScene& scene;
  const PathTraceOptions& opt;
  const std::vector<InstanceMaterial>& materials;
  LightSet lights;
  float exposure_scale;
  std::vector<LinearAlbedo> albedos;  // per mesh: texture / vertex-colour bytes to linear

  PbrMaterial MaterialAt(const RayHit& hit, const SurfacePoint& p) const {
    const InstanceMaterial& m = materials[hit.instance];
    PbrMaterial out;
    out.base_color = m.base_color ? *m.base_color : Eigen::Vector3f(p.albedo.cwiseProduct(m.color_scale));
    out.roughness = m.roughness_map ? m.roughness * p.roughness_scale : m.roughness;
    out.metallic = m.metallic_map ? m.metallic * p.metallic_scale : m.metallic;
    out.specular = m.specular;
    return out;
  }

  // Radiance along the camera ray o + t d (scaled by the exposure). *missed: nothing hit.
  Eigen::Vector3f Trace(Eigen::Vector3f o, Eigen::Vector3f d, Random& rng, int64_t& rays,
                        bool* missed, FirstHit* first) const {
    Eigen::Vector3f direct = Eigen::Vector3f::Zero(), indirect = Eigen::Vector3f::Zero();
    Eigen::Vector3f beta = Eigen::Vector3f::Ones();
    bool specular = true;  // the previous vertex sampled a delta lobe (or is the camera)
    float prev_pdf = 0;
    *missed = false;
    for (int depth = 0;; ++depth) {
      Eigen::Vector3f& sink = depth <= 1 ? direct : indirect;  // emission met after `depth` bounces
      const RayHit hit = scene.Intersect(o, d);
      ++rays;
      const float t_max = hit.instance >= 0 ? hit.t : std::numeric_limits<float>::infinity();
      lights.QuadsOnRay(o, d, t_max, [&](const Eigen::Vector3f& le, float light_pdf) {
        const float w = specular ? 1.0f : PowerHeuristic(prev_pdf, light_pdf);
        sink += beta.cwiseProduct(le) * w;
      });
      if (hit.instance < 0) {
        if (depth == 0) {
          *missed = true;
          return Eigen::Vector3f::Zero();
        }
        float light_pdf = 0;
        const Eigen::Vector3f le = lights.EnvironmentLe(d.normalized(), &light_pdf);
        const float w = specular ? 1.0f : PowerHeuristic(prev_pdf, light_pdf);
        sink += beta.cwiseProduct(le) * w;
        break;
      }
      SurfacePoint p = Interpolate(scene.impl(), hit, o, d, &albedos);
      ApplyPbrMaps(scene.impl(), hit, &p);
      const PbrMaterial material = MaterialAt(hit, p);
      const PbrBsdf bsdf(material);
      if (first && depth == 0) {
        first->albedo = material.base_color;
        first->normal = p.shading_normal;
      }
      if (depth > opt.max_bounces) break;
      Eigen::Vector3f& out = depth == 0 ? direct : indirect;  // light reflected at this vertex
      const Eigen::Vector3f wo_world = -d.normalized();
      Eigen::Vector3f n = p.shading_normal;
      if (n.dot(wo_world) <= 1e-4f) n = p.geometric_normal;  // silhouettes of smooth normals
      const Frame frame(n);
      const PbrBsdf::View view = bsdf.ForView(frame.ToLocal(wo_world));
      const Eigen::Vector3f origin = p.position + p.geometric_normal * (1e-4f + 1e-5f * hit.t);
      for (int l = 0; l < lights.size() && !bsdf.IsDeltaOnly(); ++l) {
        const float u1 = Uniform01(rng), u2 = Uniform01(rng);
        LightSample ls;
        if (!lights.Sample(l, origin, u1, u2, &ls) || ls.wi.dot(p.geometric_normal) <= 0) continue;
        const Eigen::Vector3f wi = frame.ToLocal(ls.wi);
        float bsdf_pdf = 0;
        const Eigen::Vector3f f = view.EvalPdf(wi, &bsdf_pdf) * std::max(0.0f, wi.z());
        if (!(f.maxCoeff() > 0)) continue;
        ++rays;
        const float t_far = std::isinf(ls.distance) ? ls.distance : ls.distance * (1 - 1e-4f);
        if (scene.Occluded(origin, ls.wi, 0.f, t_far)) continue;
        const float w = ls.delta ? 1.0f : PowerHeuristic(ls.pdf, bsdf_pdf);
        out += beta.cwiseProduct(f).cwiseProduct(ls.li) * (w / ls.pdf);
      }
      BsdfSample bs;
      const float u0 = Uniform01(rng), u1 = Uniform01(rng), u2 = Uniform01(rng);
      if (!view.Sample(u0, u1, u2, &bs)) break;
      const Eigen::Vector3f wi_world = frame.FromLocal(bs.wi);
      if (wi_world.dot(p.geometric_normal) <= 0) break;  // below the true surface
      beta = beta.cwiseProduct(bs.f) * (std::abs(bs.wi.z()) / bs.pdf);
      specular = bs.delta;
      prev_pdf = bs.pdf;
      o = origin;
      d = wi_world;
      if (depth + 1 >= kRouletteDepth) {
        const float q = std::max(0.0f, 1 - beta.maxCoeff());
        if (Uniform01(rng) < q) break;
        beta /= 1 - q;
      }
      if (!(beta.maxCoeff() > 0) || !beta.allFinite()) break;
    }
    if (opt.clamp > 0 && indirect.maxCoeff() > opt.clamp) indirect *= opt.clamp / indirect.maxCoeff();
    return (direct + indirect) * exposure_scale;
  }

  Eigen::Vector3f Background(const PinholeCamera& cam, double u, double v, const Eigen::Vector3f& d) const {
    if (opt.background_image && !opt.background_image->empty()) {
      const Image8& bg = *opt.background_image;
      const Eigen::Vector3f c = SampleBilinear(bg, static_cast<float>((u + 0.5) * bg.width / cam.width - 0.5),
                                               static_cast<float>((v + 0.5) * bg.height / cam.height - 0.5));
      return {SrgbToLinear(c[0]), SrgbToLinear(c[1]), SrgbToLinear(c[2])};  // shown as given
    }
    if (opt.environment_visible && opt.environment) return opt.environment->Le(d.normalized()) * exposure_scale;
    return {SrgbToLinear(opt.background[0]), SrgbToLinear(opt.background[1]), SrgbToLinear(opt.background[2])};
  }
};

}  // namespace

float LinearToSrgb(float c) {
  c = std::clamp(c, 0.0f, 1.0f);
  return c <= 0.0031308f ? 12.92f * c : 1.055f * std::pow(c, 1 / 2.4f) - 0.055f;
}

float SrgbToLinear(float c) { return SrgbDecode(c); }  // render/surface.h: one EOTF for all of render/

Image8 EncodeSrgb8(const ImageF& linear) {
  Image8 out(linear.width, linear.height, linear.channels);
  for (size_t i = 0; i < linear.data.size(); ++i)
    out.data[i] = static_cast<uint8_t>(std::lround(LinearToSrgb(linear.data[i]) * 255.f));
  return out;
}

std::vector<InstanceMaterial> MeshMaterials(const RayScene& scene) {
  std::vector<InstanceMaterial> out;
  for (const MeshInstance& inst : scene.instances()) {
    const TriangleMesh& m = scene.impl().library->meshes[inst.mesh];
    InstanceMaterial im;
    im.roughness = m.roughness;
    im.metallic = m.metallic;
    im.specular = m.specular;
    out.push_back(im);
  }
  return out;
}

PathTraceResult PathTraceFrame(const RayScene& scene, const PinholeCamera& camera,
                               const Rigid3& cam_from_world, const PathTraceOptions& opt) {
  camera.Check();
  CheckCameraRays(camera, cam_from_world, -0.5, camera.width - 0.5, -0.5, camera.height - 0.5);
  if (opt.spp < 1) throw std::invalid_argument("path tracer: spp must be >= 1, got " + std::to_string(opt.spp));
  if (!(opt.lens_radius >= 0 && opt.lens_radius < 1e3f && opt.focus_distance > 0 && opt.focus_distance < 1e6f))
    throw std::invalid_argument("path tracer: thin lens: lens_radius in [0, 1000) m and focus_distance in (0, 1e6) m");
  const std::vector<InstanceMaterial> mesh_materials = opt.materials.empty() ? MeshMaterials(scene) : opt.materials;
  if (mesh_materials.size() != scene.instances().size())
    throw std::invalid_argument("path tracer: " + std::to_string(mesh_materials.size()) + " materials for " +
                                std::to_string(scene.instances().size()) + " instances");
  const Tracer tracer{scene, opt, mesh_materials, LightSet(opt.lights, opt.environment),
                      std::exp2(opt.exposure), LinearAlbedos(scene.impl())};
  const int W = camera.width, H = camera.height;
  PathTraceResult out;
  out.radiance = ImageF(W, H, 3, 0.f);
  if (opt.aovs) {
    out.albedo = ImageF(W, H, 3, 0.f);
    out.normal = ImageF(W, H, 3, 0.f);
  }
  ImageF variance(W, H, 1, 0.f);
  const WorldCamera wc(camera, cam_from_world);
  const int tiles_x = (W + kTile - 1) / kTile, tiles_y = (H + kTile - 1) / kTile;
  std::vector<int64_t> tile_rays(static_cast<size_t>(tiles_x) * tiles_y, 0);
  ParallelFor(tiles_x * tiles_y, opt.threads, [&](int tile) {
    const int tx = (tile % tiles_x) * kTile, ty = (tile / tiles_x) * kTile;
    int64_t rays = 0;
    for (int y = ty; y < std::min(ty + kTile, H); ++y) {
      for (int x = tx; x < std::min(tx + kTile, W); ++x) {
        Random rng = Random::For({opt.seed, opt.scene_id, opt.frame_id, static_cast<uint64_t>(y) * W + x});
        Eigen::Vector3f sum = Eigen::Vector3f::Zero();
        double mean = 0, m2 = 0;  // Welford over the samples' luminance
        FirstHit first, first_sum;
        for (int s = 0; s < opt.spp; ++s) {
          const double u = x + Uniform01(rng) - 0.5, v = y + Uniform01(rng) - 0.5;
          Eigen::Vector3f o = wc.origin, d = wc.Direction(u, v);
          if (opt.lens_radius > 0) {  // d has camera-frame z 1, so t stays camera depth
            const float u1 = Uniform01(rng), u2 = Uniform01(rng);
            const Eigen::Vector2f lens = opt.lens_radius * SampleConcentricDisk(u1, u2);
            const Eigen::Vector3f offset = wc.world_from_cam * Eigen::Vector3f(lens.x(), lens.y(), 0);
            o += offset;
            d -= offset / opt.focus_distance;
          }
          bool missed = false;
          Eigen::Vector3f c = tracer.Trace(o, d, rng, rays, &missed, opt.aovs ? &first : nullptr);
          if (missed) c = tracer.Background(camera, u, v, d);
          if (!c.allFinite()) c.setZero();
          sum += c;
          if (opt.aovs && !missed) {
            first_sum.albedo += first.albedo;
            first_sum.normal += first.normal;
          }
          const double lum = Luminance(c), delta = lum - mean;
          mean += delta / (s + 1);
          m2 += delta * (lum - mean);
        }
        const Eigen::Vector3f c = sum / static_cast<float>(opt.spp);
        for (int k = 0; k < 3; ++k) {
          out.radiance.at(x, y, k) = c[k];
          if (opt.aovs) {
            out.albedo.at(x, y, k) = first_sum.albedo[k] / opt.spp;
            const float len = first_sum.normal.norm();
            out.normal.at(x, y, k) = len > 0 ? first_sum.normal[k] / len : 0.f;
          }
        }
        variance.at(x, y) = opt.spp > 1 ? static_cast<float>(m2 / (opt.spp - 1) / opt.spp) : 0.f;
      }
    }
    tile_rays[tile] = rays;
  });
  embree::CheckDevice(scene.impl().library->device.get(), "path tracing a frame");
  out.rgb = EncodeSrgb8(out.radiance);
  double var_sum = 0;
  for (float v : variance.data) var_sum += v;
  out.noise = std::sqrt(var_sum / (static_cast<double>(W) * H));
  for (int64_t r : tile_rays) out.rays += r;
  out.paths = static_cast<int64_t>(W) * H * opt.spp;
  return out;
}

}  // namespace gtforge
