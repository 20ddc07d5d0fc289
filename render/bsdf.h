// The metallic-roughness BSDF of the path tracer (glTF 2.0's BRDF, appendix B, as Blender's
// Principled and Filament implement it): GGX / Trowbridge-Reitz microfacet specular with
// height-correlated Smith masking-shadowing and Fresnel-Schlick, plus a Lambert diffuse layer
// weighted by 1 - F(n.wo) so that the mix never reflects more than it receives (single
// scattering: rough surfaces lose some energy, as in the glTF reference). Reflection only.
// Directions are unit vectors in the local shading frame (z = normal), pointing away from the
// surface; wo is the direction towards the viewer.
#pragma once

#include <Eigen/Core>

namespace gtforge {

struct PbrMaterial {
  Eigen::Vector3f base_color{0.7f, 0.7f, 0.7f};  // linear RGB albedo (metal: F0)
  float roughness = 0.5f;  // perceptual; GGX alpha = roughness^2
  float metallic = 0.0f;
  float specular = 0.5f;   // dielectric F0 = 0.08 * specular (0.5 -> 0.04, glass-like IOR 1.5)
};

struct BsdfSample {
  Eigen::Vector3f wi, f;  // f: BSDF value (for a delta lobe: its weight / cos)
  float pdf = 0;          // solid-angle density (a delta lobe: the lobe's selection probability)
  bool delta = false;     // a perfect mirror reflection: no MIS, no light sampling
};

class PbrBsdf {
 public:
  explicit PbrBsdf(const PbrMaterial& m);

  // The BSDF seen from one direction wo: what depends on wo alone (the diffuse layer's value,
  // Lambda(wo), the lobe selection probability) computed once per path vertex, for its light
  // samples and its BSDF sample.
  class View {
   public:
    View(const PbrBsdf& bsdf, const Eigen::Vector3f& wo);
    Eigen::Vector3f Eval(const Eigen::Vector3f& wi) const;
    // Eval and Pdf sharing the half vector and D.
    Eigen::Vector3f EvalPdf(const Eigen::Vector3f& wi, float* pdf) const;
    float Pdf(const Eigen::Vector3f& wi) const;
    // Picks the specular or diffuse lobe with u0, samples it with (u1, u2); false if no sample.
    bool Sample(float u0, float u1, float u2, BsdfSample* s) const;

   private:
    Eigen::Vector3f Specular(const Eigen::Vector3f& wi, const Eigen::Vector3f& h, float d) const;
    const PbrBsdf& b_;
    Eigen::Vector3f wo_, diffuse_;  // diffuse_: the Lambert layer's value (independent of wi)
    float lambda_wo_ = 0, specular_probability_ = 0;
    bool above_ = false;  // wo.z > 0
  };
  View ForView(const Eigen::Vector3f& wo) const { return View(*this, wo); }

  Eigen::Vector3f Eval(const Eigen::Vector3f& wo, const Eigen::Vector3f& wi) const { return ForView(wo).Eval(wi); }
  float Pdf(const Eigen::Vector3f& wo, const Eigen::Vector3f& wi) const { return ForView(wo).Pdf(wi); }
  bool Sample(const Eigen::Vector3f& wo, float u0, float u1, float u2, BsdfSample* s) const {
    return ForView(wo).Sample(u0, u1, u2, s);
  }
  // Only a delta lobe: light sampling cannot contribute.
  bool IsDeltaOnly() const { return delta_ && diffuse_weight_ == 0; }

  // Roughness below this (alpha < 1e-4) is a perfect mirror.
  static constexpr float kMirrorRoughness = 1e-2f;

 private:
  // Schlick with f90 (precomputed per reflectance, see bsdf.cc).
  static Eigen::Vector3f Fresnel(const Eigen::Vector3f& f0, float f90, float cos_theta);
  float D(const Eigen::Vector3f& h) const;
  float Lambda(const Eigen::Vector3f& w) const;

  Eigen::Vector3f base_, f0_;  // f0_: metal/dielectric mix of the normal-incidence reflectance
  Eigen::Vector3f f0_dielectric_;
  float f90_ = 1, f90_dielectric_ = 1;
  float alpha_ = 0.25f, diffuse_weight_ = 1;  // (1 - metallic)
  bool delta_ = false;
};

}  // namespace gtforge
