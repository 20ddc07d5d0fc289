// What `gtforge render` generates, as parsed from a scene spec JSON (formats/scene_spec_json.h).
// All lengths are metres, all paths absolute (resolved against the spec file's folder).
#pragma once

#include <Eigen/Core>
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "libdata/bop.h"
#include "libdata/camera.h"
#include "libdata/rigid3.h"

namespace gtforge {

// Metallic-roughness material overrides of one mesh for render mode "path" (unset: the mesh
// file's factors), and seeded randomisation per placed object (ranges drawn per scene).
struct MaterialSpec {
  std::optional<Eigen::Vector3f> base_color;  // replaces the file's texture / colours
  std::optional<double> roughness, metallic, specular;  // each in [0, 1]
  double color_jitter = 0;                            // each channel x (1 + U(-j, j)), j in [0, 1]
  std::optional<Eigen::Vector2d> roughness_range, metallic_range;  // U(lo, hi) per object
};

struct ModelSpec {
  int obj_id = 0;         // BOP obj_id, unique, > 0
  std::string path;       // mesh file (anything formats/mesh_io.h loads)
  double scale = 1.0;     // file units -> metres (0.001 for a mesh in millimetres)
  std::string scannet_label;  // ScanNet raw category (render --layout scannet); empty if not given
  MaterialSpec material;
};

struct DistractorSpec {   // rendered, occludes, never annotated
  std::string path;
  double scale = 1.0;
  MaterialSpec material;
};

struct ObjectPose {       // an object at an explicit pose
  int obj_id = 0;
  Rigid3 world_from_model;
};

// Random placement: `count` objects drawn (with replacement) from `obj_ids` (all models if empty)
// plus `num_distractors` distractors, each resting in a stable pose on the support plane z = 0,
// random yaw, random position in the `area` rectangle centred at the origin, non-overlapping.
struct PlacementSpec {
  int count = 0;
  std::vector<int> obj_ids;
  int num_distractors = 0;
  Eigen::Vector2d area{0.6, 0.6};  // metres, x by y
  double min_gap = 0.005;          // metres between footprints
  int max_tries = 1000;            // per object, before the scene is reported as too crowded
};

struct SupportSpec {       // the plane z = 0 the objects rest on
  bool visible = true;
  Eigen::Vector2d size{1.0, 1.0};
  Eigen::Vector3f color{0.55f, 0.55f, 0.5f};
  std::string texture;     // optional image path mapped over the plane
  MaterialSpec material;
};

enum class CameraMode { kExplicit, kOrbit, kHemisphere };

struct CameraSpec {
  CameraMode mode = CameraMode::kHemisphere;
  std::vector<Rigid3> cam_from_world;        // kExplicit: one per frame
  Eigen::Vector3d target = Eigen::Vector3d::Zero();  // kOrbit, kHemisphere: look-at point
  double radius = 0.8;                       // kOrbit: distance to the target
  double elevation_deg = 35;                 // kOrbit: above the support plane
  Eigen::Vector2d distance{0.5, 1.0};        // kHemisphere: [min, max] distance
  Eigen::Vector2d elevation_range_deg{20, 70};  // kHemisphere: [min, max] elevation
  double jitter_deg = 0;                     // kOrbit/kHemisphere: random rotation of the view
};

// Render mode "fast" takes only point lights (Lambert factor `intensity`, no distance falloff);
// mode "path" takes all types with physical units: point/spot radiant intensity
// color * intensity (W/sr, falling off as 1/r^2), quad emitted radiance color * intensity.
enum class LightType { kPoint, kSpot, kQuad };

struct LightSpec {
  LightType type = LightType::kPoint;
  Eigen::Vector3d position{0, 0, 2};  // world, metres; the quad's centre
  double intensity = 0.8;
  Eigen::Vector3f color{1, 1, 1};
  Eigen::Vector3d direction{0, 0, -1};  // spot axis / quad normal (the side that emits), unit
  double cone_deg = 30;                 // spot: half angle of the cone
  double falloff_deg = 5;               // spot: smooth edge inside the cone
  Eigen::Vector2d size{0.3, 0.3};       // quad: metres
  // Mode "path": per-scene draws (seeded by seed, scene and light index).
  std::optional<Eigen::Vector2d> intensity_range;  // instead of intensity
  double color_jitter = 0;                          // each channel x (1 + U(-j, j))
  Eigen::Vector3d position_jitter{0, 0, 0};         // metres, position + U(-j, j) per axis
  bool Randomised() const { return intensity_range || color_jitter > 0 || position_jitter.any(); }
};

struct BackgroundSpec {
  Eigen::Vector3f color{0, 0, 0};   // RGB in [0, 1] where no geometry is hit
  std::vector<std::string> images;  // if set, one drawn per frame, resized to the image
};

// Distant light of render mode "path": a uniform colour or equirect maps (z up, u = 0 at +x).
// Per scene, one map is drawn from `maps` and rotation / intensity from their ranges (seeded
// by seed and scene); one map and fixed values are the same for every scene.
struct EnvironmentSpec {
  std::optional<Eigen::Vector3f> color;  // radiance; default: the spec's ambient as grey
  std::vector<std::string> maps;         // .exr / .hdr, linear RGB radiance ("map": one)
  double intensity = 1;
  std::optional<Eigen::Vector2d> intensity_range;     // instead of intensity
  double rotation_deg = 0;               // about world z
  std::optional<Eigen::Vector2d> rotation_deg_range;  // instead of rotation_deg
};

enum class RenderMode { kFast, kPath };

struct RenderSpec {
  RenderMode mode = RenderMode::kFast;  // fast: Lambert + hard shadows; path: path tracer
  int spp = 64;            // path: samples per pixel
  int max_bounces = 4;     // path: surface interactions after the first
  double exposure = 0;     // path: stops (x 2^exposure) before sRGB encoding
  double clamp = 10;       // path: max radiance of one indirect sample (0 = off), as Cycles
  bool denoise = false;    // path: edge-aware a-trous filter (rgb_noisy/ keeps the raw image)
  EnvironmentSpec environment;
  double lens_radius = 0;      // path: thin lens (depth of field) when > 0, metres
  double focus_distance = 1;   // path: camera depth that stays sharp, metres
  double noise_read = 0;       // path: sensor noise, render/sensor_noise.h (0 = off)
  double noise_shot = 0;
  int supersample = 1;     // S x S RGB samples per pixel (depth/masks: always the centre ray)
  bool normals = false;    // also write camera-frame normals
  bool depth_exr = false;  // also write float32 EXR depth in metres
};

struct SceneSpec {
  std::string source;                 // the spec file, for messages
  uint64_t seed = 0;
  int num_scenes = 1;
  int frames_per_scene = 1;           // kExplicit: the number of poses
  std::string split = "train_pbr";
  PinholeCamera camera;
  double depth_scale = 0.1;           // depth PNG unit in mm
  std::vector<ModelSpec> models;
  std::vector<DistractorSpec> distractors;
  SupportSpec support;
  bool has_support = true;
  std::vector<ObjectPose> objects;    // explicit objects (in every scene)
  PlacementSpec placement;            // random objects (redrawn per scene)
  CameraSpec cameras;
  std::vector<LightSpec> lights;
  double ambient = 0.3;
  BackgroundSpec background;
  RenderSpec render;
};

}  // namespace gtforge
