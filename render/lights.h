// Lights of the path tracer: point and spot lights (radiant intensity, 1/r^2 falloff, pbrt-v4's
// smoothstep cone edge), one-sided emissive quads (area lights, sampled uniformly by area) and
// a distant environment (a constant or an equirect map importance-sampled by luminance x sin
// theta, pbrt-v4's ImageInfiniteLight). World z is up; the map's row 0 is +z, column u = 0
// looks along +x and u grows towards +y (before `rotation` about z). A map and its sampling
// table (EnvironmentMap) are built once and shared by the Environments of every scene that
// shows it, each with its own rotation and intensity scale (per-scene randomisation).
#pragma once

#include <Eigen/Core>
#include <memory>
#include <optional>
#include <vector>

#include "libdata/image.h"
#include "render/sampling.h"

namespace gtforge {

struct PathLight {
  enum class Type { kPoint, kSpot, kQuad } type = Type::kPoint;
  Eigen::Vector3f position{0, 0, 2};  // quad: centre
  Eigen::Vector3f radiance{1, 1, 1};  // point/spot: intensity (W/sr); quad: emitted radiance
  Eigen::Vector3f direction{0, 0, -1};  // spot axis / quad emitting normal (unit)
  float cos_cone = 0.866f, cos_falloff_start = 0.9f;  // spot: cos of the half angles
  Eigen::Vector2f size{0.3f, 0.3f};   // quad: metres along its frame's t and b axes
};

// An equirect RGB float map (3 channels, linear) times `intensity` (negatives clamp to 0) and
// its importance-sampling table (luminance x sin theta): about 20 bytes per texel.
class EnvironmentMap {
 public:
  EnvironmentMap(ImageF map, float intensity);
  const ImageF& texels() const { return map_; }
  const Distribution2D& distribution() const { return distribution_; }
  bool black() const { return black_; }

 private:
  static std::vector<float> Weights(ImageF& map, float intensity, bool* black);
  ImageF map_;
  bool black_ = true;
  Distribution2D distribution_;
};

class Environment {
 public:
  explicit Environment(const Eigen::Vector3f& radiance);  // uniform
  // `map` scaled by `intensity`, turned by `rotation_rad` about +z.
  Environment(ImageF map, float intensity, float rotation_rad);
  // A shared map, its radiance x `scale` (scale 1 returns the map's texels bit for bit).
  Environment(std::shared_ptr<const EnvironmentMap> map, float scale, float rotation_rad);
  Eigen::Vector3f Le(const Eigen::Vector3f& dir) const;  // dir unit, world
  // A direction towards the environment; returns its radiance, *pdf its solid-angle density.
  Eigen::Vector3f Sample(float u1, float u2, Eigen::Vector3f* dir, float* pdf) const;
  float Pdf(const Eigen::Vector3f& dir) const;
  bool black() const { return black_; }

 private:
  Eigen::Vector2f ToUv(const Eigen::Vector3f& dir) const;
  Eigen::Vector3f Texel(const Eigen::Vector2f& uv) const;
  Eigen::Vector3f uniform_ = Eigen::Vector3f::Zero();
  std::shared_ptr<const EnvironmentMap> map_;  // null: uniform
  float scale_ = 1, rotation_ = 0;
  bool black_ = true;
};

struct LightSample {
  Eigen::Vector3f wi;       // unit, towards the light
  float distance = 0;       // to the light point; infinity for the environment
  Eigen::Vector3f li;       // incident radiance (point/spot: intensity / r^2)
  float pdf = 0;            // solid angle (point/spot: 1)
  bool delta = false;       // point and spot lights: no MIS
};

// All lights of a frame. Next event estimation samples every light at every vertex (a few
// lights per scene: one shadow ray each, no selection noise), so each light's NEE density is its
// own sampling density.
class LightSet {
 public:
  LightSet(std::vector<PathLight> lights, const Environment* environment);
  int size() const { return count_; }  // the lights, then the environment if it is not black
  // A sample of light `index` seen from `p`; false if it cannot contribute.
  bool Sample(int index, const Eigen::Vector3f& p, float u1, float u2, LightSample* s) const;
  // Radiance of the quads crossed by the ray o + t d, t in (0, t_max), each with the
  // solid-angle pdf NEE would have sampled it with (for MIS): calls emit(radiance, pdf).
  template <typename Emit>
  void QuadsOnRay(const Eigen::Vector3f& o, const Eigen::Vector3f& d, float t_max, Emit&& emit) const;
  // Environment radiance along d with its NEE pdf.
  Eigen::Vector3f EnvironmentLe(const Eigen::Vector3f& d, float* pdf) const;

 private:
  struct Quad {
    Eigen::Vector3f centre, n, t, b, radiance;  // t, b: half-size edge vectors
    float area;
  };
  std::vector<PathLight> lights_;
  std::vector<Quad> quads_;  // parallel to lights_ (unused entries for non-quads)
  const Environment* environment_ = nullptr;
  int count_ = 0;
};

template <typename Emit>
void LightSet::QuadsOnRay(const Eigen::Vector3f& o, const Eigen::Vector3f& d, float t_max, Emit&& emit) const {
  for (size_t i = 0; i < lights_.size(); ++i) {
    if (lights_[i].type != PathLight::Type::kQuad) continue;
    const Quad& q = quads_[i];
    const float dn = d.dot(q.n);
    if (dn >= 0) continue;  // parallel or seen from behind: no emission
    const float t = (q.centre - o).dot(q.n) / dn;
    if (!(t > 1e-6f && t < t_max)) continue;
    const Eigen::Vector3f rel = o + t * d - q.centre;
    if (std::abs(rel.dot(q.t)) > q.t.squaredNorm() || std::abs(rel.dot(q.b)) > q.b.squaredNorm()) continue;
    const float dist2 = (t * d).squaredNorm(), cos_l = -dn / d.norm();
    emit(q.radiance, dist2 / (cos_l * q.area));
  }
}

}  // namespace gtforge
