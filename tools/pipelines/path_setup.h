// Render mode "path" for `gtforge render`: the scene spec's lights, environment and materials
// turned into the path tracer's options (render/path_tracer.h). Materials are the mesh file's
// factors, then the spec's overrides, then per-object draws from the spec's ranges, seeded by
// (seed, scene, instance) so a scene looks the same in every frame and every run.
#pragma once

#include <memory>
#include <string>
#include <vector>

#include "libdata/scene_spec.h"
#include "render/path_tracer.h"
#include "tools/pipelines/path_environment.h"

namespace gtforge {

// What stays fixed over a whole run: the (loaded, importance-sampled) environment maps; each
// scene draws its environment from them (tools/pipelines/path_environment.h).
struct PathRenderSetup {
  EnvironmentMaps environment;
  bool environment_visible = false;  // a map is seen where camera rays miss (unless background images)
};
PathRenderSetup MakePathRenderSetup(const SceneSpec& spec);

// The spec's lights in the path tracer's units for scene `scene_id`: intensity_range,
// color_jitter and position_jitter drawn from Random::For({seed, scene, light index, stream});
// lights without them are the same in every scene.
std::vector<PathLight> ScenePathLights(const SceneSpec& spec, int scene_id);
// "light 0: radiance (r, g, b) at (x, y, z), ..." of the randomised lights (empty if none).
std::string DescribeLightDraws(const SceneSpec& spec, int scene_id);

// The material spec of each MeshLibrary entry of `gtforge render`: models, distractors, then
// the support plane.
std::vector<const MaterialSpec*> MaterialSpecsByMesh(const SceneSpec& spec);

// Materials of a scene's instances (`mesh_materials[i]` belongs to library mesh i).
std::vector<InstanceMaterial> ResolveMaterials(const std::vector<MeshInstance>& instances,
                                               const std::vector<const TriangleMesh*>& meshes,
                                               const std::vector<const MaterialSpec*>& mesh_materials,
                                               uint64_t seed, int scene_id);

// The frame's path-tracing options (threads, spp, bounces, exposure, lights, the scene's
// `environment`, which must outlive them).
PathTraceOptions MakePathOptions(const SceneSpec& spec, const PathRenderSetup& setup, const Environment& environment,
                                 int scene_id, int im_id, int threads);

}  // namespace gtforge
