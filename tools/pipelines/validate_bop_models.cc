// validate, BOP part 2: models/obj_*.ply loaded (for the re-render) and models_info.json compared
// with diameter / min / size recomputed as `render` writes them (annotate/model_info.h: exact
// diameter over the convex hull).
#include <cmath>
#include <cstdio>

#include "annotate/model_info.h"
#include "formats/dataset_paths.h"
#include "formats/mesh_io.h"
#include "libdata/parallel.h"
#include "tools/pipelines/validate_bop.h"

namespace gtforge {

namespace {

constexpr double kMm = 1000.0;
// Allowed difference between a stored and a recomputed length: 0.01 mm + 1e-5 relative (float
// vertices written in mm and read back in metres round at ~1e-7).
double LengthTolerance(double value_mm) { return 0.01 + 1e-5 * std::abs(value_mm); }

void CompareModelInfo(int obj_id, const ModelInfo& stored, const ModelInfo& computed, const std::string& file,
                      FindingSink& sink) {
  const std::vector<std::pair<std::string, std::pair<double, double>>> fields = {
      {"diameter", {stored.diameter, computed.diameter}}, {"min_x", {stored.min.x(), computed.min.x()}},
      {"min_y", {stored.min.y(), computed.min.y()}},       {"min_z", {stored.min.z(), computed.min.z()}},
      {"size_x", {stored.size.x(), computed.size.x()}},    {"size_y", {stored.size.y(), computed.size.y()}},
      {"size_z", {stored.size.z(), computed.size.z()}}};
  for (const auto& [name, v] : fields) {
    sink.Items("models_info");
    const double s = v.first * kMm, c = v.second * kMm, diff = std::abs(s - c);
    char text[200];
    std::snprintf(text, sizeof text, "obj %d %s off by %.4g mm", obj_id, name.c_str(), diff);
    sink.Observe("models_info", diff, text);
    if (diff <= LengthTolerance(c)) continue;
    std::snprintf(text, sizeof text, "\"%d\".%s = %.6g mm, recomputed from the model %.6g mm (%+.3g %%)", obj_id,
                  name.c_str(), s, c, c != 0 ? 100.0 * (s - c) / std::abs(c) : 0.0);
    Finding f = MakeFinding("models_info", file, text);
    f.obj_id = obj_id;
    f.numbers = {{"field", name}, {"stored_mm", s}, {"recomputed_mm", c}, {"difference_mm", s - c}};
    sink.Add(std::move(f));
  }
}

}  // namespace

BopModels CheckBopModels(const BopOnDisk& d, FindingSink& sink, int threads) {
  BopModels out;
  const std::string info_file = RelPath(d, DatasetPaths(d.root, d.layout).ModelsInfoPath());
  std::vector<int> ids;
  for (const auto& [obj_id, path] : d.model_files) ids.push_back(obj_id);
  std::vector<std::optional<TriangleMesh>> meshes(ids.size());
  std::vector<std::string> errors(ids.size());
  ParallelFor(static_cast<int>(ids.size()), threads, [&](int i) {
    try {
      meshes[i] = LoadMesh(d.model_files.at(ids[i]), 1.0 / kMm);
    } catch (const std::exception& e) {
      errors[i] = e.what();
    }
  });
  std::vector<TriangleMesh> loaded;
  for (size_t i = 0; i < ids.size(); ++i) {
    if (!meshes[i]) {
      sink.Items("models_info");
      sink.Add(MakeFinding("models_info", RelPath(d, d.model_files.at(ids[i])), "unreadable model: " + errors[i]));
      continue;
    }
    out.recomputed[ids[i]] = ComputeModelInfo(*meshes[i]);
    out.mesh_of_obj[ids[i]] = static_cast<int>(loaded.size());
    loaded.push_back(std::move(*meshes[i]));
  }
  out.library = std::make_unique<MeshLibrary>(std::move(loaded));
  if (!d.models_info) return out;
  for (const auto& [obj_id, stored] : *d.models_info) {
    auto it = out.recomputed.find(obj_id);
    if (it == out.recomputed.end()) {
      if (!d.model_files.count(obj_id)) {
        sink.Items("models_info");
        Finding f = MakeFinding("models_info", info_file, "obj_id " + std::to_string(obj_id) + " has no models/obj_*.ply");
        f.obj_id = obj_id;
        sink.Add(std::move(f));
      }
      continue;
    }
    CompareModelInfo(obj_id, stored, it->second, info_file, sink);
  }
  for (const auto& [obj_id, info] : out.recomputed) {
    if (d.models_info->count(obj_id)) continue;
    sink.Items("models_info");
    Finding f = MakeFinding("models_info", info_file, "no entry for obj_id " + std::to_string(obj_id) + " (models/ has it)");
    f.obj_id = obj_id;
    sink.Add(std::move(f));
  }
  return out;
}

}  // namespace gtforge
