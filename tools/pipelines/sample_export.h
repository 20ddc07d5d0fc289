// `gtforge sample`: training samples written as files, for inspection and for people who want
// files (DESIGN.md §4.8b). For the k-th sample (dataset index i, epoch e):
//   OUT/{k:06d}/{name}.npy  every array of the sample (tools/pipelines/imvoxel_dataset.h,
//                           tools/pipelines/bop_training_dataset.h)
//   OUT/index.json          {"format": "gtforge sample 1", "encoder", "seed", "epoch", options,
//                            "samples": [{"index", "scene", "info", "arrays": {name: {"file",
//                            "dtype", "shape"}}}]}
//   OUT/show/ with `show`:  imvoxelnet {k:06d}_rays.png, {k:06d}_valid.png
//                           (tools/pipelines/sample_sheets.h); pose {k:06d}_crops.png; fruxel
//                           {k:06d}_fruxel.png (tools/pipelines/bop_sample_sheets.h)
// The folder is staged and published whole (output policy, formats/output_folder.h).
#pragma once

#include <cstdint>
#include <filesystem>
#include <vector>

#include "tools/pipelines/bop_training_dataset.h"
#include "tools/pipelines/imvoxel_dataset.h"
#include "tools/pipelines/progress.h"

namespace gtforge {

enum class SampleEncoder { kImVoxel, kPose, kFruxel };

struct SampleExportOptions {
  SampleEncoder encoder = SampleEncoder::kImVoxel;
  ImVoxelDatasetOptions dataset;  // imvoxelnet
  BopTrainingOptions bop;         // pose, fruxel (bop.encoder is set from `encoder`)
  std::filesystem::path output;
  std::vector<size_t> indices;  // dataset indices to write; empty: all, in the epoch's order
  uint64_t epoch = 0;
  bool show = false;
  bool overwrite = false;
};

struct SampleExportResult {
  size_t samples = 0, arrays = 0, sheets = 0;
};

SampleExportResult RunSampleExport(const SampleExportOptions& options, ProgressReporter& progress = SilentProgress());

}  // namespace gtforge
