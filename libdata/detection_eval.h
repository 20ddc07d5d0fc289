// 3D detection evaluation exactly as VoteNet `utils/eval_det.py` and mmdet3d `indoor_eval.py`
// compute it (DESIGN.md §4.4): per class, greedy matching of score-sorted predictions to
// axis-aligned GT boxes at an IoU threshold, VOC all-point interpolated AP, mAP and AR.
//
// Where gtforge defines what the references leave to chance or to NaN:
// - Ties in score keep input order (a stable sort); input order is scene order, then each
//   scene's prediction order. The references use numpy's unstable argsort.
// - A class with GT and no predictions: AP 0, recall 0 (as both references).
// - A class with predictions and no GT: the references give NaN (0/0) and a NaN mAP. gtforge
//   reports it with has_gt = false, AP and recall NaN, and leaves it out of mAP and AR.
// - A prediction in a scene without GT of its class is a false positive.
// - The matched GT is the first one of maximal IoU; a TP needs IoU > t strictly and that GT not
//   yet matched at this threshold (each threshold matches independently).
// - Sums follow numpy's pairwise summation, so AP is bit-identical to VoteNet's float64 value
//   (mmdet3d additionally rounds AP to float32).
#pragma once

#include <cstddef>
#include <string>
#include <vector>

#include "libdata/box3d.h"

namespace gtforge {

struct LabeledBox3 {
  AxisBox3 box;
  int label = 0;  // class index (any non-negative integer)
};

struct ScoredBox3 {
  AxisBox3 box;
  int label = 0;
  double score = 0;  // higher is more confident; NaN is rejected
};

// One scene: its GT boxes and its predictions (all classes mixed).
struct DetEvalScene {
  std::string name;
  std::vector<LabeledBox3> gt;
  std::vector<ScoredBox3> pred;
};

// One class at one IoU threshold.
struct ClassDetResult {
  int label = 0;
  int num_gt = 0, num_pred = 0, tp = 0, fp = 0;
  bool has_gt = false;       // false: predictions only, AP and recall are NaN
  double ap = 0;             // VOC all-point interpolated AP
  double recall = 0;         // final recall tp / num_gt
  std::vector<double> recall_curve, precision_curve;  // one point per score-sorted prediction
};

struct ThresholdDetResult {
  double iou = 0;
  std::vector<ClassDetResult> classes;  // every label with GT or predictions, ascending
  int classes_in_mean = 0;              // classes with GT
  double map = 0, ar = 0;               // means over classes with GT; NaN when there are none
};

struct DetEvalOptions {
  std::vector<double> iou_thresholds{0.25, 0.5};
  int threads = 1;           // classes are evaluated in parallel; results do not depend on it
  bool keep_curves = true;   // fill recall_curve / precision_curve
};

// Evaluates all scenes at every threshold (results in the order of options.iou_thresholds).
// Throws std::invalid_argument for a NaN score, a negative label, or a threshold outside [0, 1).
std::vector<ThresholdDetResult> EvaluateDetections(const std::vector<DetEvalScene>& scenes,
                                                   const DetEvalOptions& options);

// VOC all-point interpolated AP of VoteNet's voc_ap(use_07_metric=False) with numpy semantics.
double VocAllPointAp(const std::vector<double>& recall, const std::vector<double>& precision);

// numpy's float64 add.reduce: 0.0 plus the pairwise sum (blocks of 8 accumulators up to 128).
double NumpySum(const double* values, size_t n);

}  // namespace gtforge
