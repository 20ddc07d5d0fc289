// gtforge eval voxel: options and the Z-GAN-style table (IoU per label, mean IoU, surface distance)
// of tools/pipelines/eval_voxel.h.
#include <cmath>
#include <cstdio>
#include <memory>
#include <string>

#include "tools/cli/cli.h"
#include "tools/cli/eval_commands.h"
#include "tools/cli/fruxel_options.h"
#include "tools/cli/progress_bar.h"
#include "tools/pipelines/eval_voxel.h"

namespace gtforge {

namespace {

struct EvalVoxelArgs : EvalVoxelOptions {
  GridArgs grid_args;
  bool no_surface = false, quiet = false;
};

void PrintTable(const EvalVoxelReport& r, double threshold) {
  std::printf("%zu volume(s), compared as %s (float predictions occupied where p >= %g)\n", r.volumes.size(),
              r.mode.c_str(), threshold);
  std::printf("%-10s %8s %8s\n", r.mode == "labels" ? "label" : "", "volumes", "IoU");
  for (const auto& [label, iou] : r.label_mean_iou)
    std::printf("%-10s %8d %8.4f\n", r.mode == "labels" ? std::to_string(label).c_str() : "occupied",
                r.label_volumes.at(label), iou);
  if (r.label_mean_iou.size() > 1) std::printf("%-10s %8s %8.4f\n", "mean", "", r.mean_iou);
  if (r.surface_volumes)
    std::printf("surface distance (symmetric mean, %d volume(s)): %.3f mm\n", r.surface_volumes, 1e3 * r.mean_surface);
}

}  // namespace

void AddEvalVoxelCommand(CLI::App& eval, int& exit_code) {
  auto* cmd = eval.add_subcommand(
      "voxel", "Predicted volumes against ground-truth fruxel volumes: IoU per label and mean, and the symmetric "
               "mean surface distance in metres (Z-GAN, 3D-R2N2).");
  cmd->footer(
      "GT: (H, W, D) '|u1' occupancy or '<u2' label volumes (gtforge fruxel's {scene}/fruxel/{im_id}.npy, Z-GAN's\n"
      "FruxelModels/*.npy). Predictions: the same shape, '<f4'/'<f8' probabilities (thresholded) or integer volumes.\n"
      "Two files, or two folders holding the same relative paths. Two '<u2' volumes are compared label by label,\n"
      "anything else as occupied vs empty. Surface cells: occupied cells with an empty (or outside) face neighbour;\n"
      "the distance is measured between their centres on the GT's fruxel grid (from its scene folder, or --K/--fov,\n"
      "--near, --far, --downsample), (mean pred->GT + mean GT->pred) / 2; --no-surface skips it.\n"
      "Examples:\n"
      "  gtforge eval voxel --gt out/demo/train_pbr/000000/fruxel --pred preds/000000 -o out/eval_voxel\n"
      "  gtforge eval voxel --gt zgan/FruxelModels --pred zgan_out --fov 60 --threshold 0.4\n"
      "Exit codes: 0 ok, 1 bad input (nothing is written), 2 usage error.");
  auto a = std::make_shared<EvalVoxelArgs>();
  cmd->add_option("--gt", a->gt, "ground-truth volume file or folder")->required();
  cmd->add_option("--pred", a->pred, "predicted volume file or folder")->required();
  cmd->add_option("--threshold", a->threshold, "occupancy threshold of float predictions (default 0.5; 3D-R2N2 used 0.4)");
  AddGridOptions(cmd, a->grid_args);
  cmd->add_flag("--no-surface", a->no_surface, "IoU only (no grid needed)");
  cmd->add_option("-o,--output", a->output, "folder for scores.json and volumes.csv (default: print only)");
  cmd->add_flag("--overwrite", a->overwrite, "replace output files gtforge wrote");
  cmd->add_flag("-q,--quiet", a->quiet, "no progress output");
  cmd->callback([a, &exit_code] {
    a->grid = a->grid_args.Source();
    a->surface = !a->no_surface;
    ProgressBar progress("eval voxel", a->quiet);
    const EvalVoxelReport r = RunEvalVoxel(*a, progress);
    PrintTable(r, a->threshold);
    if (!a->output.empty()) std::printf("wrote %s: scores.json, volumes.csv\n", a->output.c_str());
    exit_code = 0;
  });
}

}  // namespace gtforge
