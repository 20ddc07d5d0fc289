#include "render/lights.h"

#include <algorithm>
#include <cmath>
#include <limits>

namespace gtforge {

Environment::Environment(const Eigen::Vector3f& radiance)
    : uniform_(radiance.cwiseMax(0.0f)), black_(!(uniform_.maxCoeff() > 0)) {}

EnvironmentMap::EnvironmentMap(ImageF map, float intensity)
    : map_(std::move(map)), distribution_(Weights(map_, intensity, &black_), map_.width, map_.height) {}

std::vector<float> EnvironmentMap::Weights(ImageF& map, float intensity, bool* black) {
  std::vector<float> weights(static_cast<size_t>(map.width) * map.height);
  *black = true;
  for (int y = 0; y < map.height; ++y) {
    const float sin_theta = std::sin(kPi * (y + 0.5f) / map.height);
    for (int x = 0; x < map.width; ++x) {
      Eigen::Vector3f c;
      for (int k = 0; k < 3; ++k) c[k] = map.at(x, y, k) = std::max(0.0f, map.at(x, y, k) * intensity);
      weights[static_cast<size_t>(y) * map.width + x] = Luminance(c) * sin_theta;
      *black = *black && !(c.maxCoeff() > 0);
    }
  }
  return weights;
}

Environment::Environment(ImageF map, float intensity, float rotation_rad)
    : Environment(std::make_shared<const EnvironmentMap>(std::move(map), intensity), 1.0f, rotation_rad) {}

Environment::Environment(std::shared_ptr<const EnvironmentMap> map, float scale, float rotation_rad)
    : map_(std::move(map)), scale_(scale), rotation_(rotation_rad), black_(map_->black() || !(scale > 0)) {}

Eigen::Vector2f Environment::ToUv(const Eigen::Vector3f& dir) const {
  float u = (std::atan2(dir.y(), dir.x()) - rotation_) / (2 * kPi);
  u -= std::floor(u);
  const float v = std::acos(std::clamp(dir.z(), -1.0f, 1.0f)) / kPi;
  return {std::min(u, kOneMinusEpsilon), std::min(v, kOneMinusEpsilon)};
}

Eigen::Vector3f Environment::Texel(const Eigen::Vector2f& uv) const {
  const ImageF& m = map_->texels();
  const int x = std::clamp(static_cast<int>(uv.x() * m.width), 0, m.width - 1);
  const int y = std::clamp(static_cast<int>(uv.y() * m.height), 0, m.height - 1);
  return Eigen::Vector3f(m.at(x, y, 0), m.at(x, y, 1), m.at(x, y, 2)) * scale_;
}

Eigen::Vector3f Environment::Le(const Eigen::Vector3f& dir) const {
  return map_ ? Texel(ToUv(dir)) : uniform_;
}

Eigen::Vector3f Environment::Sample(float u1, float u2, Eigen::Vector3f* dir, float* pdf) const {
  if (!map_) {  // uniform sphere
    const float z = 1 - 2 * u1, r = std::sqrt(std::max(0.0f, 1 - z * z)), phi = 2 * kPi * u2;
    *dir = Eigen::Vector3f(r * std::cos(phi), r * std::sin(phi), z);
    *pdf = 1 / (4 * kPi);
    return uniform_;
  }
  float pdf_uv = 0;
  const Eigen::Vector2f uv = map_->distribution().Sample(u1, u2, &pdf_uv);
  const float theta = uv.y() * kPi, phi = uv.x() * 2 * kPi + rotation_;
  const float sin_theta = std::sin(theta);
  *dir = Eigen::Vector3f(sin_theta * std::cos(phi), sin_theta * std::sin(phi), std::cos(theta));
  *pdf = sin_theta > 0 ? pdf_uv / (2 * kPi * kPi * sin_theta) : 0;
  return Texel(uv);
}

float Environment::Pdf(const Eigen::Vector3f& dir) const {
  if (!map_) return 1 / (4 * kPi);
  const Eigen::Vector2f uv = ToUv(dir);
  const float sin_theta = std::sin(uv.y() * kPi);
  return sin_theta > 0 ? map_->distribution().Pdf(uv) / (2 * kPi * kPi * sin_theta) : 0;
}

LightSet::LightSet(std::vector<PathLight> lights, const Environment* environment)
    : lights_(std::move(lights)), environment_(environment && !environment->black() ? environment : nullptr) {
  for (const PathLight& l : lights_) {
    Quad q{};
    if (l.type == PathLight::Type::kQuad) {
      const Frame f(l.direction.normalized());
      q = {l.position, f.n, 0.5f * l.size.x() * f.t, 0.5f * l.size.y() * f.b, l.radiance, l.size.x() * l.size.y()};
    }
    quads_.push_back(q);
  }
  count_ = static_cast<int>(lights_.size()) + (environment_ ? 1 : 0);
}

Eigen::Vector3f LightSet::EnvironmentLe(const Eigen::Vector3f& d, float* pdf) const {
  if (!environment_) {
    *pdf = 0;
    return Eigen::Vector3f::Zero();
  }
  *pdf = environment_->Pdf(d);
  return environment_->Le(d);
}

bool LightSet::Sample(int index, const Eigen::Vector3f& p, float u1, float u2, LightSample* s) const {
  if (index < 0 || index >= count_) return false;
  if (index == static_cast<int>(lights_.size())) {
    float pdf = 0;
    s->li = environment_->Sample(u1, u2, &s->wi, &pdf);
    s->distance = std::numeric_limits<float>::infinity();
    s->pdf = pdf;
    s->delta = false;
    return s->pdf > 0 && s->li.maxCoeff() > 0;
  }
  const PathLight& l = lights_[index];
  if (l.type == PathLight::Type::kQuad) {
    const Quad& q = quads_[index];
    const Eigen::Vector3f x = q.centre + (2 * u1 - 1) * q.t + (2 * u2 - 1) * q.b;
    const Eigen::Vector3f to = x - p;
    const float dist2 = to.squaredNorm();
    s->distance = std::sqrt(dist2);
    s->wi = to / s->distance;
    const float cos_l = -s->wi.dot(q.n);
    if (!(cos_l > 0) || !(dist2 > 0)) return false;
    s->li = q.radiance;
    s->pdf = dist2 / (cos_l * q.area);
    s->delta = false;
    return true;
  }
  const Eigen::Vector3f to = l.position - p;
  const float dist2 = to.squaredNorm();
  if (!(dist2 > 0)) return false;
  s->distance = std::sqrt(dist2);
  s->wi = to / s->distance;
  float falloff = 1;
  if (l.type == PathLight::Type::kSpot) {  // pbrt-v4 SpotLight::I: smoothstep over the cone edge
    const float cos_theta = -s->wi.dot(l.direction);
    const float range = l.cos_falloff_start - l.cos_cone;
    const float t = range > 0 ? std::clamp((cos_theta - l.cos_cone) / range, 0.0f, 1.0f)
                              : (cos_theta >= l.cos_cone ? 1.0f : 0.0f);
    falloff = t * t * (3 - 2 * t);
  }
  s->li = l.radiance * (falloff / dist2);
  s->pdf = 1;
  s->delta = true;
  return falloff > 0;
}

}  // namespace gtforge
