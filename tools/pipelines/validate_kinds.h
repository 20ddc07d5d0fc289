// The non-BOP kinds of `gtforge validate` (tools/pipelines/validate.h), each one pass that fills a
// ValidationReport with the checks of ValidationChecks(kind) (validate_report.h):
//   scannet-votenet, scannet-mmdet3d  validate_scannet.cc: `scannet export` npy folders (and the
//       --layout both folder: votenet/ + mmdet3d/, checked together and against each other)
//   posed-images                      validate_posed_images.cc: `scannet images` scenes (index.json)
//       and mmdet3d posed_images scenes (intrinsic.txt + {i:05d}.txt/.jpg)
//   fruxel                            validate_fruxel.cc: scene_fruxel.json + fruxel/ in a BOP
//       dataset (against its masks and depth), and the Z-GAN layout (FruxelModels/ + ColorImages/)
// SIXD 2017 goes through the BOP pass (validate_bop.h) with DatasetLayout::kSixd.
// Each throws std::runtime_error when the folder is not of the kind at all (exit 1).
#pragma once

#include <filesystem>
#include <optional>
#include <string>

#include "tools/pipelines/progress.h"
#include "tools/pipelines/validate.h"
#include "tools/pipelines/validate_report.h"

namespace gtforge {

// `kind` is "scannet-votenet" or "scannet-mmdet3d": the layout expected in the folder itself; a
// folder with votenet/ and mmdet3d/ subfolders has both checked whatever `kind` says.
ValidationReport RunValidateScannet(const ValidateOptions& options, const std::string& kind, ProgressReporter& progress);
ValidationReport RunValidatePosedImages(const ValidateOptions& options, ProgressReporter& progress);
ValidationReport RunValidateFruxel(const ValidateOptions& options, ProgressReporter& progress);

// The file's bytes when it is a complete PNG / JPEG (formats/image_check.h); else a finding of
// `check` naming `file` is added and nullopt returned. decode_jpeg: a full libjpeg decode too.
std::optional<std::string> CompleteImageFile(const std::filesystem::path& path, const std::string& file,
                                             const std::string& check, FindingSink& sink, bool decode_jpeg = false);

}  // namespace gtforge
