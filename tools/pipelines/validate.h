// `gtforge validate PATH`: checks a dataset on disk and says exactly what is wrong (issue 10).
//
// Kinds: detected from the folder (DetectDatasetKind) or given: bop (BOP19+ scene-wise) and sixd
// (SIXD 2017, the same checks on its YAML files) below; scannet-votenet, scannet-mmdet3d,
// posed-images and fruxel in validate_kinds.h. Each kind has its own table of checks
// (ValidationChecks(kind)); one report format for all.
//
// BOP checks (the table of ValidationChecks() in validate_report.h): layout and schema (unknown
// keys are warnings), ids across scene_gt / scene_gt_info / scene_camera / images / masks,
// rotations, intrinsics, depth_scale, images (complete, size, bit depth), masks (0/255,
// mask_visib inside mask, mask_visib of one image disjoint), models_info recomputed from
// models/, scene_gt_info recomputed by bop_toolkit's rules from the masks and depth on disk
// (px_count_all and bbox_obj from gtforge's re-render on the 3W x 3H canvas),
// test_targets_bop19.json against scene_gt_info, and every GT re-rendered at its pose against
// the stored depth (share within depth_tolerance, median offset, median ratio) and masks (IoU),
// with diagnoses: swapped masks, a mask offset by whole pixels, OpenGL half-pixel centres.
//
// Findings go to a ValidationReport; with report_dir, report.json and report.html are written
// there (formats/output_folder.h). With fix, scene_gt_info.json, models_info.json and
// test_targets_bop19.json are rewritten from the recomputed values (atomically, the old file
// kept as *.bak); images and poses are never touched.
#pragma once

#include <filesystem>
#include <string>

#include "tools/pipelines/progress.h"
#include "tools/pipelines/validate_report.h"

namespace gtforge {

struct ValidateOptions {
  std::filesystem::path dataset;
  std::string kind = "auto";         // auto | bop | sixd | scannet-votenet | ... (ValidateKinds())
  double depth_tolerance_mm = 10;    // stored vs rendered depth per pixel
  double depth_bias_mm = 2;          // |median(stored - rendered)| allowed per GT
  double min_depth_share = 0.95;     // share of mask_visib pixels whose depth agrees
  double min_mask_iou = 0.98;        // stored mask / mask_visib vs the re-render
  int max_frames = -1;               // check at most N frames (-1: all)
  int every = 1;                     // check every K-th frame
  int threads = 1;
  bool fix = false;                  // rewrite derivable files (needs the full pass)
  std::filesystem::path report_dir;  // empty: no files written
  bool overwrite = false;            // replace a report folder gtforge wrote
  int html_frames = 6;               // worst frames shown in report.html
  // Exact mode, for synthetic datasets whose depth and masks come from a renderer at the stored
  // poses: the mask IoU must reach exact_min_iou and the 95th percentile of |stored - rendered
  // depth| (agreeing pixels) stay within max(exact_depth_residual_mm, depth_scale). "auto": on
  // when the folder holds a gtforge manifest (written by `gtforge render`), said in the report.
  std::string exact_mode = "auto";   // auto | on | off
  double exact_min_iou = 0.995;
  double exact_depth_residual_mm = 0.5;
  bool exact = false;                // resolved from exact_mode by RunValidate
};

// The kinds --kind accepts, "auto" first.
const std::vector<std::string>& ValidateKinds();

struct DetectedKind {
  std::string kind;     // one of ValidateKinds() except "auto"
  std::string because;  // "camera.json, models/ and train_pbr/000000/scene_gt.json"
};
// Throws std::runtime_error naming the folder when no kind matches.
DetectedKind DetectDatasetKind(const std::filesystem::path& dataset);

// Throws std::invalid_argument naming the option for values out of range (fix with a partial pass).
void CheckValidateOptions(const ValidateOptions& options);

// Runs every check; throws std::runtime_error when the path is not a dataset of the kind at all
// (exit 1), otherwise returns the report (problems are findings, exit 3). Options that only BOP
// uses (tolerances, exact mode, --fix, pictures) are ignored by the other kinds; --fix on any
// other kind is a usage error.
ValidationReport RunValidate(const ValidateOptions& options, ProgressReporter& progress = SilentProgress());

}  // namespace gtforge
