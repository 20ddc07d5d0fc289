// The physically based RGB of render mode "path": a unidirectional path tracer on the RayScene
// (pbrt-v4's PathIntegrator): next event estimation with multiple importance sampling (power
// heuristic, every light sampled at every vertex) against BSDF sampling, Russian roulette after 3 bounces, metallic-roughness
// materials (render/bsdf.h; glTF metallic-roughness and normal textures: render/surface.h), point/spot/quad lights and an environment (render/lights.h).
// Every pixel has its own random stream Random::For({seed, scene, frame, pixel}) and the
// samples of a pixel are drawn in order, so the image does not depend on the thread count.
// Only RGB comes from here; depth, masks and gt_info stay with the exact primary pass.
#pragma once

#include <Eigen/Core>
#include <cstdint>
#include <optional>
#include <vector>

#include "libdata/camera.h"
#include "libdata/image.h"
#include "libdata/rigid3.h"
#include "render/bsdf.h"
#include "render/lights.h"
#include "render/ray_scene.h"

namespace gtforge {

// The material of one RayScene instance: albedo from the mesh (texture, vertex colours or
// base_color) times color_scale unless base_color replaces it. The mesh's normal texture
// always applies (render/surface.h, ApplyPbrMaps).
struct InstanceMaterial {
  std::optional<Eigen::Vector3f> base_color;
  Eigen::Vector3f color_scale{1, 1, 1};
  float roughness = 0.5f, metallic = 0.0f, specular = 0.5f;
  // Whether the mesh's metallic-roughness texture (G, B) multiplies roughness / metallic (glTF:
  // texel x factor); off where the spec overrides the value.
  bool roughness_map = true, metallic_map = true;
};
// The mesh file's factors (TriangleMesh::roughness, metallic, specular) of every instance.
std::vector<InstanceMaterial> MeshMaterials(const RayScene& scene);

struct PathTraceOptions {
  int threads = 1;
  int spp = 16;
  int max_bounces = 4;            // 0: direct light only
  uint64_t seed = 0, scene_id = 0, frame_id = 0;  // keys of the per-pixel streams
  float exposure = 0;             // stops
  float clamp = 10;               // max radiance of one sample's indirect light; 0 = off
  std::vector<InstanceMaterial> materials;  // one per instance; empty: MeshMaterials(scene)
  std::vector<PathLight> lights;
  const Environment* environment = nullptr;  // null: black
  // What camera rays that miss see: background_image (sRGB, stretched) if set, else the
  // environment if environment_visible, else background (sRGB colour).
  const Image8* background_image = nullptr;
  Eigen::Vector3f background{0, 0, 0};
  bool environment_visible = false;
  bool aovs = false;              // also fill albedo/normal (first hit) for the denoiser
  // Thin lens (depth of field) when lens_radius > 0: camera rays start on a disk of this radius
  // (metres) around the centre of projection, in the image plane, and pass through the point
  // the pinhole ray meets at camera depth focus_distance (metres), which stays sharp. The
  // blur radius of a point at depth z is fx * lens_radius * |1/z - 1/focus_distance| pixels.
  // A lens of focal length F at f-number N has lens_radius = F / (2 N).
  float lens_radius = 0;
  float focus_distance = 1;
};

struct PathTraceResult {
  Image8 rgb;        // sRGB, 8-bit
  ImageF radiance;   // linear RGB after exposure, mean over samples
  ImageF albedo;     // aovs: first-hit albedo (3 channels), background 0
  ImageF normal;     // aovs: first-hit world shading normal (3 channels), background 0
  double noise = 0;  // RMS over pixels of the standard error of the pixel mean (luminance)
  int64_t paths = 0, rays = 0;  // camera paths and Embree queries (intersections + shadow rays)
};

PathTraceResult PathTraceFrame(const RayScene& scene, const PinholeCamera& camera,
                               const Rigid3& cam_from_world, const PathTraceOptions& options);

// Linear RGB (3 channels) -> 8-bit sRGB, clamped.
Image8 EncodeSrgb8(const ImageF& linear);

// sRGB transfer function of linear [0, 1] (IEC 61966-2-1) and its inverse.
float LinearToSrgb(float linear);
float SrgbToLinear(float encoded);

}  // namespace gtforge
