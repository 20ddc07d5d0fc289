#include "tools/pipelines/scannet_render.h"

#include <unistd.h>

#include <Eigen/Geometry>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <stdexcept>

#include "formats/atomic_file.h"
#include "formats/image_io.h"
#include "formats/output_folder.h"
#include "formats/scannet_io.h"
#include "formats/scannet_scan_writer.h"
#include "formats/sens_io.h"
#include "libdata/random.h"
#include "tools/pipelines/usage_error.h"

namespace gtforge {

namespace fs = std::filesystem;

namespace {

constexpr uint64_t kAlignmentStream = 0x5CA22E7;
constexpr int kJpegQuality = 95;

std::array<uint8_t, 4> Rgba(const Eigen::Vector3f& c) {
  std::array<uint8_t, 4> out{0, 0, 0, 255};
  for (int k = 0; k < 3; ++k) out[k] = static_cast<uint8_t>(std::lround(std::clamp(c[k], 0.f, 1.f) * 255));
  return out;
}

// A vertex's colour: its vertex colour, else the texel under its uv (nearest), else the mesh colour.
Eigen::Vector3f VertexColor(const TriangleMesh& m, size_t i) {
  if (!m.uvs.empty() && !m.texture.empty()) {
    Eigen::Vector2f uv = m.uvs[i];
    uv = uv.array() - uv.array().floor();
    const int x = std::min(m.texture.width - 1, static_cast<int>(uv.x() * m.texture.width));
    const int y = std::min(m.texture.height - 1, static_cast<int>(uv.y() * m.texture.height));
    Eigen::Vector3f c;
    for (int k = 0; k < 3; ++k) c[k] = m.texture.at(x, y, k) / 255.f;
    return c;
  }
  if (!m.vertex_colors.empty()) return m.vertex_colors[i];
  return m.base_color;
}

SensMatrix ToSens(const Eigen::Matrix4d& m) {
  SensMatrix s;
  for (int r = 0; r < 4; ++r)
    for (int c = 0; c < 4; ++c) s[r * 4 + c] = static_cast<float>(m(r, c));
  return s;
}

// Writes one scene's scan folder `dir` (named `scene`); returns the scene's triangle count.
size_t WriteScan(const DatasetGenerator& g, const ScenePlan& plan, const std::string& scene, const fs::path& dir,
               int threads, ProgressTask& progress) {
  const SceneSpec& spec = g.spec();
  const std::array<double, 16> a = SyntheticAxisAlignment(spec.seed, plan.scene_id);
  const Rigid3 world_from_raw = Rigid3::FromMatrix(Eigen::Map<const Eigen::Matrix<double, 4, 4, Eigen::RowMajor>>(a.data()));
  const Rigid3 raw_from_world = Inverse(world_from_raw);

  ScannetMesh mesh;
  std::vector<int64_t> seg_indices;
  for (size_t i = 0; i < plan.instances.size(); ++i) {
    const MeshInstance& inst = plan.instances[i];
    const TriangleMesh& m = g.library().mesh(inst.mesh);
    const int base = static_cast<int>(mesh.vertices.size());
    const Rigid3 raw_from_model = raw_from_world * inst.world_from_model;
    for (size_t v = 0; v < m.vertices.size(); ++v) {
      mesh.vertices.push_back((raw_from_model * m.vertices[v].cast<double>()).cast<float>());
      mesh.colors.push_back(Rgba(VertexColor(m, v)));
      seg_indices.push_back(static_cast<int64_t>(i));
    }
    for (const Eigen::Vector3i& f : m.faces) mesh.faces.push_back(f + Eigen::Vector3i::Constant(base));
  }
  std::vector<ScannetObjectRecord> objects;
  for (size_t k = 0; k < plan.annotated.size(); ++k) {
    const int obj_id = plan.obj_ids[k];
    std::string label;
    for (const ModelSpec& m : spec.models)
      if (m.obj_id == obj_id) label = m.scannet_label;
    objects.push_back({static_cast<int>(k), label, {plan.annotated[k]}});
  }
  WriteScannetMeshPly(ScannetPlyPath(dir, scene), mesh);
  WriteScannetSegs(ScannetSegsPath(dir, scene), scene, seg_indices);
  WriteScannetAggregation(ScannetAggregationPath(dir, scene), scene, objects);
  WriteScannetMeta(ScannetMetaPath(dir, scene), a, spec.camera, plan.cam_from_world.size(), "Synthetic (gtforge render)");

  SensHeader h;
  h.sensor_name = "gtforge render";
  Eigen::Matrix4d k = Eigen::Matrix4d::Identity();
  k.topLeftCorner<3, 3>() = spec.camera.K();
  h.intrinsic_color = h.intrinsic_depth = ToSens(k);
  h.color_width = h.depth_width = static_cast<uint32_t>(spec.camera.width);
  h.color_height = h.depth_height = static_cast<uint32_t>(spec.camera.height);
  h.depth_shift = 1000.f;
  SensWriter sens(dir / (scene + ".sens"), h);
  const RayScene ray_scene(g.library(), plan.instances);
  for (size_t im = 0; im < plan.cam_from_world.size(); ++im) {
    const FrameBuffers f = g.RenderImages(plan, ray_scene, static_cast<int>(im), threads);
    const Rigid3 raw_from_cam = raw_from_world * Inverse(plan.cam_from_world[im]);
    const uint64_t stamp = im * 33333;  // microseconds at 30 Hz
    sens.AddFrame(ToSens(raw_from_cam.Matrix()), stamp, stamp,
                  EncodeJpeg(f.rgb, kJpegQuality, scene + " frame " + std::to_string(im)), QuantizeDepth(f.depth, 1.0));
    progress.Advance();
  }
  sens.Close();
  return ray_scene.triangle_count();
}

}  // namespace

std::string ScannetSceneName(int index) {
  char b[32];
  std::snprintf(b, sizeof(b), "scene%04d_00", index);
  return b;
}

std::array<double, 16> SyntheticAxisAlignment(uint64_t seed, int scene_id) {
  Random rng = Random::For({seed, static_cast<uint64_t>(scene_id), kAlignmentStream});
  const double yaw = rng.Uniform(0, 2 * M_PI);
  const double tx = rng.Uniform(-2, 2), ty = rng.Uniform(-2, 2), tz = rng.Uniform(-0.5, 0.5);
  const double c = std::cos(yaw), s = std::sin(yaw);
  return {c, -s, 0, tx, s, c, 0, ty, 0, 0, 1, tz, 0, 0, 0, 1};
}

GenerationSummary RenderScannetScans(const DatasetGenerator& g, const ScannetRenderOptions& o,
                                     ProgressReporter& reporter) {
  const auto start = std::chrono::steady_clock::now();
  const SceneSpec& spec = g.spec();
  const ScannetLabelMap labels = ReadScannetLabelMap(o.labels_tsv);
  for (size_t i = 0; i < spec.models.size(); ++i) {
    const ModelSpec& m = spec.models[i];
    const std::string where = spec.source + ": models[" + std::to_string(i) + "] (obj_id " + std::to_string(m.obj_id) + ")";
    if (m.scannet_label.empty())
      throw std::runtime_error(where + ": no scannet_label; --layout scannet needs a ScanNet raw category per model");
    if (!labels.count(m.scannet_label))
      throw std::runtime_error(where + ".scannet_label: \"" + m.scannet_label + "\" is not a raw_category of " +
                               o.labels_tsv.string());
  }
  if (o.first_scene < 0 || o.first_scene + spec.num_scenes > 10000)
    throw UsageError("--first-scene: scene numbers must stay in 0..9999, got " +
                                std::to_string(o.first_scene) + ".." + std::to_string(o.first_scene + spec.num_scenes - 1));
  std::vector<ScenePlan> plans;
  std::vector<std::string> names;
  for (int s = 0; s < spec.num_scenes; ++s) {
    plans.push_back(g.PlanScene(s));
    names.push_back(ScannetSceneName(o.first_scene + s));
  }
  const fs::path split = "scannetv2_train.txt", tsv_copy = "scannetv2-labels.combined.tsv";
  std::vector<fs::path> parts = {split, tsv_copy};
  for (const std::string& n : names) parts.push_back(fs::path("scans") / n);
  StagedParts out(o.output, parts, o.overwrite);
  GenerationSummary summary;
  ProgressTask progress(reporter, "render scannet", static_cast<long long>(spec.num_scenes) * spec.frames_per_scene);
  for (size_t s = 0; s < plans.size(); ++s) {
    const size_t triangles = WriteScan(g, plans[s], names[s], out.path(fs::path("scans") / names[s]), o.threads, progress);
    summary.frames += static_cast<int>(plans[s].cam_from_world.size());
    summary.annotations += static_cast<int>(plans[s].annotated.size());
    summary.triangles = std::max(summary.triangles, triangles);
    ++summary.scenes;
  }
  progress.Finish();
  std::string list;
  for (const std::string& n : names) list += n + "\n";
  WriteFileAtomic(out.path(split), list);
  WriteFileAtomic(out.path(tsv_copy), ReadFileBytes(o.labels_tsv));
  out.Commit();
  summary.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return summary;
}

}  // namespace gtforge
