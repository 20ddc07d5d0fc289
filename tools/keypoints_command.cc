// gtforge keypoints MODEL_OR_DATASET -o OUT: PVNet FPS keypoints, centre and bbox corners.
#include <cstdio>
#include <filesystem>
#include <map>
#include <regex>
#include <stdexcept>

#include "annotate/keypoints.h"
#include "formats/dataset_paths.h"
#include "formats/keypoints_io.h"
#include "formats/output_folder.h"
#include "formats/mesh_io.h"
#include "libdata/parallel.h"
#include "tools/cli.h"
#include "tools/keypoints_bench.h"

namespace gtforge {

namespace fs = std::filesystem;

namespace {

struct KeypointsArgs {
  std::string input, output, source = "auto", units;
  int k = 8, surface_samples = 10000, obj_id = 1, threads = DefaultThreadCount();
  unsigned long long seed = 0;
  bool overwrite = false;
};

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

int RunKeypoints(const KeypointsArgs& a) {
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
  if (out.empty()) throw CLI::ValidationError("-o,--output", "required when the input is a mesh file");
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
    std::printf("obj %d: %zu keypoints + centre on %d %s from %s\n", obj_id, m.fps.size(), m.point_count,
                m.source == KeypointSource::kSurface ? "surface samples" : "vertices", paths.at(obj_id).string().c_str());
  }
  WriteKeypointsJson(staged.path(sub / "keypoints.json"), models);
  staged.Commit();
  std::printf("wrote %s (keypoints.json in mm; fps.txt / corners.txt in metres)\n", out.string().c_str());
  return 0;
}

}  // namespace

void AddKeypointsCommand(CLI::App& app, int& exit_code) {
  auto* cmd = app.add_subcommand(
      "keypoints",
      "FPS keypoints as PVNet (init-centre variant: farthest from the bbox centre first), the centre, "
      "and the 8 bbox corners of a mesh or of every model of a BOP dataset.");
  cmd->footer(
      "Outputs (in OUT; for a dataset, default OUT = DATASET/models):\n"
      "  keypoints.json   per obj_id: fps_mm, centre_mm, corners_mm (mm, as BOP models), fps_indices\n"
      "  fps.txt, corners.txt (mesh input) or obj_XXXXXX_fps.txt, obj_XXXXXX_corners.txt (dataset):\n"
      "                   clean-pvnet np.savetxt text, metres; fps.txt holds the K points without centre\n"
      "Examples:\n"
      "  gtforge keypoints out/demo                      # all models/obj_*.ply (mm)\n"
      "  gtforge keypoints model.ply -o kp -k 12 --units mm\n"
      "  gtforge keypoints box.obj -o kp --source surface --surface-samples 20000\n"
      "Exit codes: 0 ok, 1 bad input (nothing is written), 2 usage error.");
  auto args = std::make_shared<KeypointsArgs>();
  cmd->add_option("input", args->input, "a mesh file, or a BOP dataset folder (models/obj_*.ply)")->required();
  cmd->add_option("-o,--output", args->output, "output folder");
  cmd->add_option("-k,--keypoints", args->k, "FPS keypoints K (the centre comes on top)")->check(CLI::PositiveNumber);
  cmd->add_option("--source", args->source,
                  "vertices, surface (area-weighted samples) or auto (surface below 1000 vertices)")
      ->check(CLI::IsMember({"auto", "vertices", "surface"}));
  cmd->add_option("--surface-samples", args->surface_samples, "surface samples N")->check(CLI::PositiveNumber);
  cmd->add_option("--seed", args->seed, "surface sampling seed");
  cmd->add_option("--units", args->units, "mesh file units: m or mm (default: mm for a dataset, m for a file)")
      ->check(CLI::IsMember({"m", "mm"}));
  cmd->add_option("--obj-id", args->obj_id, "obj_id recorded for a mesh file")->check(CLI::NonNegativeNumber);
  cmd->add_option("-j,--threads", args->threads, "worker threads (default: all cores)")->check(CLI::PositiveNumber);
  cmd->add_flag("--overwrite", args->overwrite, "replace keypoints files gtforge wrote");
  cmd->callback([args, &exit_code] { exit_code = RunKeypoints(*args); });
  AddKeypointsBench(app, exit_code);
}

}  // namespace gtforge
