// gtforge keypoints MODEL_OR_DATASET -o OUT: PVNet FPS keypoints, centre and bbox corners.
#include <cstdio>

#include "libdata/parallel.h"
#include "tools/cli/cli.h"
#include "tools/pipelines/keypoints_export.h"

namespace gtforge {

namespace fs = std::filesystem;

namespace {

struct KeypointsArgs : KeypointsExportOptions {
  KeypointsArgs() { threads = DefaultThreadCount(); }
};

int RunKeypoints(const KeypointsArgs& a) {
  if (a.output.empty() && fs::exists(a.input) && !fs::is_directory(a.input))
    throw UsageError("-o,--output: required when the input is a mesh file");
  const KeypointsExportSummary r = RunKeypointsExport(a);
  for (const auto& [obj_id, m] : r.keypoints)
    std::printf("obj %d: %zu keypoints + centre on %d %s from %s\n", obj_id, m.fps.size(), m.point_count,
                m.source == KeypointSource::kSurface ? "surface samples" : "vertices", r.models.at(obj_id).c_str());
  std::printf("wrote %s (keypoints.json in mm; fps.txt / corners.txt in metres)\n", r.output.c_str());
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
}

}  // namespace gtforge
