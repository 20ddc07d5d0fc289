// `gtforge eval voxel`: predicted volumes (image-to-voxel networks, Z-GAN / 3D-R2N2) against
// ground-truth fruxel volumes (`gtforge fruxel`, or any same-shaped (H, W, D) npy): IoU per label
// and its mean (DESIGN.md §4.6), and the symmetric mean surface distance in metres between the
// surface cells of prediction and GT at the GT grid's true cell centres (libdata/volume_eval.h).
#pragma once

#include <filesystem>
#include <map>
#include <string>
#include <vector>

#include "libdata/volume_eval.h"
#include "tools/pipelines/fruxel_files.h"
#include "tools/pipelines/progress.h"

namespace gtforge {

struct EvalVoxelOptions {
  // Two .npy/.npz files, or two folders: every .npy/.npz below `gt` is paired with the file of the
  // same relative path below `pred` (a missing one is an error).
  std::filesystem::path gt, pred;
  // A float prediction ('<f4'/'<f8', probabilities) is occupied where p >= threshold (Pix2Vox's
  // torch.ge; 3D-R2N2 reported 0.4, Z-GAN's code 0.5). Integer predictions are used as they are.
  double threshold = 0.5;
  FruxelGridSource grid;  // the GT grid (default: the GT file's gtforge scene folder)
  bool surface = true;    // the surface distance (needs the grid's camera: scene folder, --K or --fov)
  std::filesystem::path output;  // folder for scores.json and volumes.csv; empty: nothing written
  bool overwrite = false;
};

struct EvalVoxelVolume {
  std::string name;             // relative path (folders) or the GT file name
  std::vector<LabelIou> iou;    // per label > 0 present in GT or prediction
  SurfaceDistance surface;      // occupancy surfaces; NaN when not computed or a surface is empty
};

struct EvalVoxelReport {
  // "labels": GT and prediction are both '<u2' label volumes, compared label by label;
  // "occupancy": anything else, compared as occupied (label != 0 / p >= threshold) vs empty.
  std::string mode;
  std::vector<EvalVoxelVolume> volumes;
  std::map<int, double> label_mean_iou;  // mean over the volumes where the label occurs
  std::map<int, int> label_volumes;
  double mean_iou = 0;                   // mean of label_mean_iou (the "mean" column of Z-GAN's tables)
  double mean_surface = 0;               // mean symmetric distance over volumes where it is defined
  int surface_volumes = 0;
};

// Throws std::runtime_error naming the file for unreadable or mismatched volumes (shape, dtype),
// UsageError for option problems; writes nothing unless every pair was scored.
EvalVoxelReport RunEvalVoxel(const EvalVoxelOptions& options, ProgressReporter& progress = SilentProgress());

}  // namespace gtforge
