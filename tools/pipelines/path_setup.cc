#include "tools/pipelines/path_setup.h"

#include <cmath>
#include <cstdio>

#include "libdata/random.h"

namespace gtforge {

namespace {
constexpr uint64_t kMaterialStream = 0x3A7E41A1, kLightStream = 0x11647;
constexpr double kDegToRad = M_PI / 180.0;
}  // namespace

std::vector<PathLight> ScenePathLights(const SceneSpec& spec, int scene_id) {
  std::vector<PathLight> out;
  for (size_t i = 0; i < spec.lights.size(); ++i) {
    const LightSpec& l = spec.lights[i];
    PathLight p;
    p.type = l.type == LightType::kSpot ? PathLight::Type::kSpot
             : l.type == LightType::kQuad ? PathLight::Type::kQuad
                                          : PathLight::Type::kPoint;
    p.position = l.position.cast<float>();
    p.radiance = l.color * static_cast<float>(l.intensity);
    p.direction = l.direction.normalized().cast<float>();
    p.cos_cone = static_cast<float>(std::cos(l.cone_deg * kDegToRad));
    p.cos_falloff_start = static_cast<float>(std::cos((l.cone_deg - l.falloff_deg) * kDegToRad));
    p.size = l.size.cast<float>();
    if (l.Randomised()) {  // the same seven draws for every light, so one key never shifts another
      Random rng = Random::For({spec.seed, static_cast<uint64_t>(scene_id), static_cast<uint64_t>(i), kLightStream});
      const double u = rng.Uniform();
      const double intensity = l.intensity_range ? (*l.intensity_range)[0] + u * ((*l.intensity_range)[1] - (*l.intensity_range)[0]) : l.intensity;
      Eigen::Vector3f color = l.color;
      for (int k = 0; k < 3; ++k) color[k] *= static_cast<float>(1 + l.color_jitter * rng.Uniform(-1, 1));
      for (int k = 0; k < 3; ++k) p.position[k] += static_cast<float>(l.position_jitter[k] * rng.Uniform(-1, 1));
      p.radiance = color * static_cast<float>(intensity);
    }
    out.push_back(p);
  }
  return out;
}

std::string DescribeLightDraws(const SceneSpec& spec, int scene_id) {
  const std::vector<PathLight> lights = ScenePathLights(spec, scene_id);
  std::string out;
  for (size_t i = 0; i < lights.size(); ++i) {
    if (!spec.lights[i].Randomised()) continue;
    const PathLight& l = lights[i];
    char line[200];
    std::snprintf(line, sizeof line, "%slight %zu: radiance (%.4g, %.4g, %.4g) at (%.4f, %.4f, %.4f)", out.empty() ? "" : ", ", i,
                  l.radiance[0], l.radiance[1], l.radiance[2], l.position[0], l.position[1], l.position[2]);
    out += line;
  }
  return out;
}

PathRenderSetup MakePathRenderSetup(const SceneSpec& spec) {
  PathRenderSetup s;
  s.environment = LoadEnvironmentMaps(spec.render.environment, spec.ambient, spec.source);
  s.environment_visible = !spec.render.environment.maps.empty();
  return s;
}

std::vector<const MaterialSpec*> MaterialSpecsByMesh(const SceneSpec& spec) {
  std::vector<const MaterialSpec*> out;
  for (const ModelSpec& m : spec.models) out.push_back(&m.material);
  for (const DistractorSpec& d : spec.distractors) out.push_back(&d.material);
  out.push_back(&spec.support.material);
  return out;
}

std::vector<InstanceMaterial> ResolveMaterials(const std::vector<MeshInstance>& instances,
                                               const std::vector<const TriangleMesh*>& meshes,
                                               const std::vector<const MaterialSpec*>& mesh_materials,
                                               uint64_t seed, int scene_id) {
  std::vector<InstanceMaterial> out;
  for (size_t i = 0; i < instances.size(); ++i) {
    const TriangleMesh& mesh = *meshes.at(instances[i].mesh);
    const MaterialSpec& spec = *mesh_materials.at(instances[i].mesh);
    InstanceMaterial m;
    m.base_color = spec.base_color;
    m.roughness = static_cast<float>(spec.roughness.value_or(mesh.roughness));
    m.metallic = static_cast<float>(spec.metallic.value_or(mesh.metallic));
    m.specular = static_cast<float>(spec.specular.value_or(mesh.specular));
    m.roughness_map = !spec.roughness && !spec.roughness_range;
    m.metallic_map = !spec.metallic && !spec.metallic_range;
    // The same five draws for every instance, used or not, so one range never shifts another.
    Random rng = Random::For({seed, static_cast<uint64_t>(scene_id), static_cast<uint64_t>(i), kMaterialStream});
    for (int k = 0; k < 3; ++k) m.color_scale[k] = static_cast<float>(1 + spec.color_jitter * rng.Uniform(-1, 1));
    const double r = rng.Uniform(), mt = rng.Uniform();
    if (spec.roughness_range) m.roughness = static_cast<float>(spec.roughness_range->x() + r * (spec.roughness_range->y() - spec.roughness_range->x()));
    if (spec.metallic_range) m.metallic = static_cast<float>(spec.metallic_range->x() + mt * (spec.metallic_range->y() - spec.metallic_range->x()));
    if (m.base_color) *m.base_color = m.base_color->cwiseProduct(m.color_scale).cwiseMin(1.0f), m.color_scale.setOnes();
    out.push_back(m);
  }
  return out;
}

PathTraceOptions MakePathOptions(const SceneSpec& spec, const PathRenderSetup& setup, const Environment& environment,
                                 int scene_id, int im_id, int threads) {
  PathTraceOptions o;
  o.threads = threads;
  o.spp = spec.render.spp;
  o.max_bounces = spec.render.max_bounces;
  o.seed = spec.seed;
  o.scene_id = static_cast<uint64_t>(scene_id);
  o.frame_id = static_cast<uint64_t>(im_id);
  o.exposure = static_cast<float>(spec.render.exposure);
  o.clamp = static_cast<float>(spec.render.clamp);
  o.lights = ScenePathLights(spec, scene_id);
  o.environment = &environment;
  o.environment_visible = setup.environment_visible;
  o.background = spec.background.color;
  o.aovs = spec.render.denoise;
  o.lens_radius = static_cast<float>(spec.render.lens_radius);
  o.focus_distance = static_cast<float>(spec.render.focus_distance);
  return o;
}

}  // namespace gtforge
