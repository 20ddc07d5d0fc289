// `gtforge eval mask`: predicted instance masks of a BOP split against its mask_visib
// (docs/eval_mask.md): per-instance IoU of the target instances with their statistics and the
// seed 002 / clean-pvnet AP70, and COCO mask AP@[.5:.95], AP50, AP75, APs/m/l, AR1/10/100, ARs/m/l exactly as
// pycocotools' COCOeval (libdata/coco_mask_eval.h) on what bop_toolkit's eval_bop22_coco.py
// matches: every GT with a non-empty mask_visib in the target images, every object of
// models_info.json a category. Written as scores.json, instances.csv and PR-curve PNGs through
// StagedParts: checked first, published when everything is computed.
#pragma once

#include <filesystem>
#include <map>
#include <string>
#include <vector>

#include "libdata/coco_mask_eval.h"
#include "libdata/mask_eval.h"
#include "tools/pipelines/eval_mask_inputs.h"
#include "tools/pipelines/progress.h"

namespace gtforge {

struct EvalMaskOptions {
  std::filesystem::path dataset;  // BOP dataset folder
  std::string split = "test";
  std::filesystem::path pred;     // PNG folder or COCO results JSON
  std::filesystem::path targets;  // optional: targets JSON (default DATASET/test_targets_bop19.json)
  std::filesystem::path output;   // folder for scores.json, instances.csv, pr_curve_iou*.png
  int threads = 1;
  bool overwrite = false;
};

// One target GT instance and its predicted mask.
struct MaskInstanceScore {
  int scene_id = 0, im_id = 0, gt_id = 0, obj_id = 0;
  double visib_fract = 0;
  long long gt_pixels = 0, pred_pixels = 0, intersection = 0;
  double iou = 0;   // 0 without a prediction
  int det = -1;     // the JSON index or PNG gt_id of its prediction; -1 none
  double score = 0; // of that prediction
};

struct MaskEvalScores {
  std::vector<MaskInstanceScore> instances;  // target instances, by scene, image, gt_id
  std::map<int, IouSummary> object_iou;      // per obj_id with targets
  IouSummary all_iou;
  CocoMaskScores coco;
  long long coco_gts = 0, coco_dets = 0;     // what COCOeval matched
};

// The scores of read inputs (no I/O): the bench and the pipeline call this. Images and COCOeval
// cells are scored on `threads` threads; the result does not depend on their number.
MaskEvalScores ScoreMaskEval(const MaskEvalInputs& inputs, int threads = 1,
                             const CocoEvalParams& params = DefaultCocoEvalParams());

struct EvalMaskReport {
  MaskEvalInputs inputs;  // counts, formats, images (masks kept)
  MaskEvalScores scores;
  size_t plots = 0;
  double score_seconds = 0;  // wall time of ScoreMaskEval
};

EvalMaskReport RunEvalMask(const EvalMaskOptions& options, ProgressReporter& progress);

// The files' text: scores.json and instances.csv.
std::string MaskScoresJson(const EvalMaskReport& report, const EvalMaskOptions& options);
std::string MaskInstancesCsv(const MaskEvalScores& scores);

}  // namespace gtforge
