// Per-instance mask scores, in memory (docs/eval_mask.md): the IoU of each GT instance with its
// predicted mask, their statistics, and the seed 002 / clean-pvnet "AP70" (the share of instances
// whose IoU is > 0.7, strictly, as clean-pvnet's `mask_ap.append(iou > 0.7)`).
#pragma once

#include <cstddef>
#include <vector>

namespace gtforge {

struct IouSummary {
  long long count = 0;
  double mean = 0, min = 0, max = 0;
  double q10 = 0, q25 = 0, median = 0, q75 = 0, q90 = 0;  // np.quantile's default (linear)
  double ap70 = 0;                                          // share with IoU > 0.7
  double share_50 = 0;                                      // share with IoU >= 0.5
};

// Statistics of `ious` (every field 0 for an empty list).
IouSummary SummarizeIous(const std::vector<double>& ious);

// np.quantile(values, q) with the default 'linear' method: sorted v, h = (n - 1) q,
// v[floor h] + (h - floor h) (v[floor h + 1] - v[floor h]). `values` must be sorted, non-empty.
double LinearQuantile(const std::vector<double>& sorted_values, double q);

// One image and object: detections (scored masks) assigned one-to-one to GT instances for the
// per-instance IoU. Detections in decreasing score (stable), each takes the still unassigned GT
// with the highest IoU > 0 (ties: the first GT). `ious[d][g]` for `num_gts` GTs. Returns per GT the
// detection or -1.
std::vector<int> AssignDetectionsToGts(const std::vector<std::vector<double>>& ious, const std::vector<double>& scores,
                                       size_t num_gts);

}  // namespace gtforge
