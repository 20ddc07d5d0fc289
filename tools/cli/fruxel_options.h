// The fruxel dataset-pass options shared by `gtforge fruxel DATASET` and `gtforge render --fruxel`:
// one definition of the flags, their help and their validation.
#pragma once

#include <CLI/CLI.hpp>
#include <memory>
#include <string>
#include <vector>

#include "tools/pipelines/fruxel_dataset.h"
#include "tools/pipelines/fruxel_files.h"

namespace gtforge {

struct FruxelCliArgs {
  FruxelDatasetOptions o;  // near, far, slices, downsample, samples, overwrite
  std::string labels = "occupancy", rule = "center", z_test = "overlap", zgan, open_mesh = "error";
  bool fraction = false, zgan_only = false, npz = false;
};

// Adds the options to `cmd`, each named `prefix` + its name ("--" for `gtforge fruxel`,
// "--fruxel-" for `gtforge render`). Returns the option that turns the pass on when `prefix`
// is not "--" (nullptr otherwise).
void AddFruxelCliOptions(CLI::App* cmd, const std::shared_ptr<FruxelCliArgs>& args, const std::string& prefix);

// The dataset-pass options (dataset, threads and overwrite filled by the caller), checked
// with CheckFruxelDatasetOptions; throws UsageError naming the option.
FruxelDatasetOptions ToFruxelDatasetOptions(const FruxelCliArgs& args, const std::string& prefix);

// The options that describe a fruxel file's grid (tools/pipelines/fruxel_files.h), shared by
// `fruxel convert`, `fruxel show` and `eval voxel`: --near, --far, --K, --fov, --downsample.
struct GridArgs {
  double z_near = 0.3, z_far = 1.5, fov_deg = 0;
  int downsample = 1;
  std::vector<double> K;  // fx, fy, cx, cy of the image
  CLI::Option *near_opt = nullptr, *far_opt = nullptr, *ds_opt = nullptr;

  // The values given on the command line (the rest comes from the scene folder or defaults).
  FruxelGridSource Source() const;
};
void AddGridOptions(CLI::App* cmd, GridArgs& g);

// `gtforge fruxel convert` and `gtforge fruxel show` (fruxel_convert_command.cc), added under
// the `fruxel` command.
void AddFruxelConvertCommand(CLI::App& fruxel, int& exit_code);
void AddFruxelShowCommand(CLI::App& fruxel, int& exit_code);

}  // namespace gtforge
