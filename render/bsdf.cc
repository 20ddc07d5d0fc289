#include "render/bsdf.h"

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>

#include "render/sampling.h"

namespace gtforge {

namespace {

Eigen::Vector3f Reflect(const Eigen::Vector3f& wo, const Eigen::Vector3f& h) { return 2 * wo.dot(h) * h - wo; }

// Visible-normal sampling of GGX (Heitz 2018, "Sampling the GGX distribution of visible normals").
Eigen::Vector3f SampleVisibleNormal(const Eigen::Vector3f& wo, float alpha, float u1, float u2) {
  const Eigen::Vector3f vh = Eigen::Vector3f(alpha * wo.x(), alpha * wo.y(), wo.z()).normalized();
  const float lensq = vh.x() * vh.x() + vh.y() * vh.y();
  const Eigen::Vector3f t1 = lensq > 0 ? Eigen::Vector3f(-vh.y(), vh.x(), 0) / std::sqrt(lensq)
                                       : Eigen::Vector3f(1, 0, 0);
  const Eigen::Vector3f t2 = vh.cross(t1);
  const float r = std::sqrt(u1), phi = 2 * kPi * u2;
  const float p1 = r * std::cos(phi), s = 0.5f * (1 + vh.z());
  const float p2 = (1 - s) * std::sqrt(std::max(0.0f, 1 - p1 * p1)) + s * r * std::sin(phi);
  const Eigen::Vector3f nh = p1 * t1 + p2 * t2 + std::sqrt(std::max(0.0f, 1 - p1 * p1 - p2 * p2)) * vh;
  return Eigen::Vector3f(alpha * nh.x(), alpha * nh.y(), std::max(1e-6f, nh.z())).normalized();
}

}  // namespace

PbrBsdf::PbrBsdf(const PbrMaterial& m) {
  base_ = m.base_color.cwiseMax(0.0f).cwiseMin(1.0f);
  const float metallic = std::clamp(m.metallic, 0.0f, 1.0f);
  const float roughness = std::clamp(m.roughness, 0.0f, 1.0f);
  f0_dielectric_ = Eigen::Vector3f::Constant(0.08f * std::clamp(m.specular, 0.0f, 1.0f));
  f0_ = (1 - metallic) * f0_dielectric_ + metallic * base_;
  // Filament's f90 = clamp(50 * mean(F0)): F0 = 0 (specular 0) reflects nothing even at grazing
  // angles, so specular 0 + metallic 0 is exactly Lambert.
  f90_ = std::min(1.0f, 50.0f * f0_.mean());
  f90_dielectric_ = std::min(1.0f, 50.0f * f0_dielectric_.mean());
  diffuse_weight_ = 1 - metallic;
  delta_ = roughness < kMirrorRoughness;
  alpha_ = std::max(roughness * roughness, 1e-4f);
}

Eigen::Vector3f PbrBsdf::Fresnel(const Eigen::Vector3f& f0, float f90, float cos_theta) {
  const float m = 1 - std::clamp(cos_theta, 0.0f, 1.0f), m5 = (m * m) * (m * m) * m;
  return f0 + (Eigen::Vector3f::Constant(f90) - f0) * m5;
}

float PbrBsdf::D(const Eigen::Vector3f& h) const {
  const float a2 = alpha_ * alpha_, c2 = h.z() * h.z();
  const float d = c2 * (a2 - 1) + 1;
  return a2 / (kPi * d * d);
}

float PbrBsdf::Lambda(const Eigen::Vector3f& w) const {
  const float c2 = w.z() * w.z();
  if (c2 >= 1) return 0;
  const float tan2 = std::max(0.0f, 1 - c2) / std::max(c2, 1e-12f);
  return 0.5f * (-1 + std::sqrt(1 + alpha_ * alpha_ * tan2));
}

PbrBsdf::View::View(const PbrBsdf& bsdf, const Eigen::Vector3f& wo) : b_(bsdf), wo_(wo), above_(wo.z() > 0) {
  if (!above_) return;
  // The diffuse layer gets what the dielectric coat does not reflect towards the viewer,
  // 1 - F(n.wo): unlike glTF's 1 - F(wo.h) (up to 11% too bright at grazing views, checked by
  // quadrature) this never reflects more than arrives, as the white-furnace test checks.
  const Eigen::Vector3f coat = Fresnel(b_.f0_dielectric_, b_.f90_dielectric_, wo.z());
  diffuse_ = b_.diffuse_weight_ / kPi * (Eigen::Vector3f::Ones() - coat).cwiseProduct(b_.base_);
  lambda_wo_ = b_.Lambda(wo);
  const float spec = Luminance(Fresnel(b_.f0_, b_.f90_, wo.z()));
  const float diff = b_.diffuse_weight_ * Luminance(b_.base_) * (1 - Luminance(coat));
  specular_probability_ = spec <= 0 ? 0 : diff <= 0 ? 1 : std::clamp(spec / (spec + diff), 0.05f, 0.95f);
}

Eigen::Vector3f PbrBsdf::View::Specular(const Eigen::Vector3f& wi, const Eigen::Vector3f& h, float d) const {
  const float g2 = 1 / (1 + lambda_wo_ + b_.Lambda(wi));
  return Fresnel(b_.f0_, b_.f90_, wo_.dot(h)) * (d * g2 / (4 * wo_.z() * wi.z()));
}

Eigen::Vector3f PbrBsdf::View::EvalPdf(const Eigen::Vector3f& wi, float* pdf) const {
  *pdf = 0;
  if (!above_ || wi.z() <= 0) return Eigen::Vector3f::Zero();
  Eigen::Vector3f h = wo_ + wi;
  if (h.squaredNorm() == 0) return Eigen::Vector3f::Zero();
  h.normalize();
  Eigen::Vector3f f = diffuse_;
  *pdf = (1 - specular_probability_) * wi.z() / kPi;
  if (!b_.delta_) {
    const float d = b_.D(h);
    f += Specular(wi, h, d);
    // D_wo(h) / (4 wo.h) with G1 = 1 / (1 + Lambda): visible-normal sampling's density.
    if (specular_probability_ > 0) *pdf += specular_probability_ * d / (4 * wo_.z() * (1 + lambda_wo_));
  }
  return f;
}

Eigen::Vector3f PbrBsdf::View::Eval(const Eigen::Vector3f& wi) const {
  float pdf;
  return EvalPdf(wi, &pdf);
}

float PbrBsdf::View::Pdf(const Eigen::Vector3f& wi) const {
  float pdf;
  EvalPdf(wi, &pdf);
  return pdf;
}

bool PbrBsdf::View::Sample(float u0, float u1, float u2, BsdfSample* s) const {
  if (!above_) return false;
  if (u0 < specular_probability_) {
    if (b_.delta_) {
      s->wi = Eigen::Vector3f(-wo_.x(), -wo_.y(), wo_.z());
      s->f = Fresnel(b_.f0_, b_.f90_, wo_.z()) / wo_.z();
      s->pdf = specular_probability_;
      s->delta = true;
      return true;
    }
    s->wi = Reflect(wo_, SampleVisibleNormal(wo_, b_.alpha_, u1, u2));
  } else {
    s->wi = SampleCosineHemisphere(u1, u2);
  }
  s->delta = false;
  if (s->wi.z() <= 0) return false;
  s->f = EvalPdf(s->wi, &s->pdf);
  return s->pdf > 0;
}

}  // namespace gtforge
