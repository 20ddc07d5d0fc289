#include "tools/pipelines/keypoints_export.h"

#include <regex>
#include <stdexcept>
#include <vector>

#include "formats/dataset_paths.h"
#include "formats/keypoints_io.h"
#include "formats/mesh_io.h"
#include "formats/output_folder.h"
#include "tools/pipelines/usage_error.h"

namespace gtforge {

namespace fs = std::filesystem;

namespace {

// obj_id -> model path of every models/obj_*.ply of a BOP dataset, in obj_id order.
std::map<int, fs::path> DatasetModels(const fs::path& dataset) {
  const fs::path dir = DatasetPaths(dataset, DatasetLayout::kBop).ModelsDir();
  if (!fs::is_directory(dir)) throw std::runtime_error(dataset.string() + ": not a BOP dataset (no models/ folder)");
  static const std::regex name(R"(obj_(\d+)\.ply)");
  std::map<int, fs::path> models;
  for (const auto& e : fs::directory_iterator(dir)) {
    std::smatch m;
    const std::string file = e.path().filename().string();
    if (e.is_regular_file() && std::regex_match(file, m, name)) models[std::stoi(m[1])] = e.path();
  }
  if (models.empty()) throw std::runtime_error(dir.string() + ": no obj_*.ply models");
  return models;
}

}  // namespace

KeypointsExportSummary RunKeypointsExport(const KeypointsExportOptions& a) {
  KeypointOptions o;
  o.k = a.k;
  o.source = a.source == "vertices" ? KeypointSource::kVertices
             : a.source == "surface" ? KeypointSource::kSurface : KeypointSource::kAuto;
  o.surface_samples = a.surface_samples;
  o.seed = a.seed;
  o.threads = a.threads;
  const bool dataset = fs::is_directory(a.input);
  if (!dataset && !fs::exists(a.input)) throw std::runtime_error(a.input + ": no such file or folder");
  const std::string units = !a.units.empty() ? a.units : dataset ? "mm" : "m";
  const double scale = units == "mm" ? 0.001 : 1.0;
  const std::map<int, fs::path> paths = dataset ? DatasetModels(a.input) : std::map<int, fs::path>{{a.obj_id, a.input}};
  const fs::path out = !a.output.empty() ? fs::path(a.output) : dataset ? fs::path(a.input) / "models" : fs::path();
  if (out.empty()) throw UsageError("-o,--output: required when the input is a mesh file");
  // Checked now, published by Commit() once every model is done. The default OUT is the input
  // dataset's models/ folder: its files are parts of the dataset (one manifest, at its root),
  // which may be the working folder.
  const bool in_dataset = a.output.empty();
  const fs::path sub = in_dataset ? "models" : "";
  std::vector<fs::path> parts = {sub / "keypoints.json"};
  for (const auto& entry : paths) {
    const std::string prefix = dataset ? "obj_" + PadId(entry.first, 6) + "_" : "";
    for (const char* name : {"fps.txt", "corners.txt"}) parts.push_back(sub / (prefix + name));
  }
  StagedParts staged(in_dataset ? fs::path(a.input) : out, parts, a.overwrite,
                     in_dataset ? StagedParts::RootCheck::kAnyFolder : StagedParts::RootCheck::kOutputFolder);

  // Everything is computed before the first file is written: a model that does not load leaves
  // no output at all.
  std::map<int, ModelKeypoints> models;
  for (const auto& [obj_id, path] : paths) {
    const TriangleMesh mesh = LoadMesh(path, scale);
    try {
      models[obj_id] = ComputeKeypoints(mesh, o);
    } catch (const std::invalid_argument& e) {  // e.g. fewer points than K
      throw std::runtime_error(path.string() + ": " + e.what());
    }
  }
  for (const auto& [obj_id, m] : models) {
    const std::string prefix = dataset ? "obj_" + PadId(obj_id, 6) + "_" : "";
    WritePointsText(staged.path(sub / (prefix + "fps.txt")), m.fps);
    WritePointsText(staged.path(sub / (prefix + "corners.txt")), std::vector<Eigen::Vector3f>(m.corners.begin(), m.corners.end()));
  }
  WriteKeypointsJson(staged.path(sub / "keypoints.json"), models);
  staged.Commit();
  return {out, paths, models};
}

}  // namespace gtforge
