// `gtforge eval det`: 3D detection mAP / AR exactly as VoteNet and mmdet3d compute it
// (DESIGN.md §4.4, docs/eval_det.md), written as metrics.json, metrics.csv and one PR-curve PNG
// per IoU threshold (StagedParts: checked first, published when all is computed).
#pragma once

#include <string>
#include <vector>

#include "formats/detection_io.h"
#include "libdata/detection_eval.h"

namespace gtforge {

struct EvalDetOptions {
  std::string gt, pred;     // VoteNet/mmdet3d folder or JSON; predictions JSON or folder
  std::string output;       // folder for the metrics files
  DetIntLabels labels = DetIntLabels::kClassIndex;  // meaning of integer JSON labels
  std::vector<double> iou{0.25, 0.5};               // thresholds in [0, 1), distinct to 2 decimals
  int threads = 1;
  bool overwrite = false;
};

struct EvalDetReport {
  std::vector<ThresholdDetResult> results;  // per threshold
  std::vector<std::string> warnings;        // about the inputs (unknown keys, ...), one line each
  size_t scenes = 0, gt_boxes = 0, pred_boxes = 0, scenes_without_pred = 0;
  int gt_ignored_boxes = 0;  // GT boxes of nyu40 classes outside the 18
  size_t pr_curve_pngs = 0;
};

// "0.25": the threshold as it appears in file names (pr_curve_iou0.25.png) and tables.
std::string IouTag(double iou);

// Throws UsageError naming --iou for a threshold outside [0, 1) or two that share a tag.
void CheckEvalDetOptions(const EvalDetOptions& options);

// Reads both inputs (throwing naming the file), evaluates and writes the metrics files.
EvalDetReport RunEvalDet(const EvalDetOptions& options);

}  // namespace gtforge
