// COCO-style instance-mask AP and AR exactly as pycocotools' COCOeval computes them for
// iouType 'segm' (evaluate + accumulate + summarize) with iscrowd = 0 everywhere, its four area
// ranges and the default parameters: IoU thresholds np.linspace(.5, .95, 10), recall thresholds
// np.linspace(0, 1, 101), maxDets [1, 10, 100]. In memory, no I/O (docs/eval_mask.md).
//
// evaluateImg, per image and category: detections sorted by score (stable: ties keep input
// order, numpy's mergesort), the first maxDets[-1] kept; at each IoU threshold t each detection
// in turn takes the still unmatched GT with the highest IoU >= min(t, 1 - 1e-10) (ties: the
// later GT, as COCOeval's `<` test lets an equal IoU replace the best).
// accumulate, per category: the kept detections of every image (in image order, each image's
// first maxDet) sorted by score again (stable), cumulative TP / FP, recall tp / n_gt, precision
// tp / (tp + fp + eps) made monotone from the right, sampled at the first detection whose recall
// reaches each recall threshold (0 past the last recall). A category without GT has precision
// and recall -1 and is left out of every mean; one with GT and no detection scores 0.
// Area ranges [lo, hi] (pycocotools' areaRng, both ends inclusive, areas in pixels of the mask):
// a GT outside the range is ignored (evaluateImg puts it after the others; a detection matched
// to it is ignored, and one matched to a kept GT stops the search before the ignored ones); an
// unmatched detection outside the range is ignored; ignored detections count neither as TP nor
// FP, ignored GTs not in the recall denominator.
#pragma once

#include <cstddef>
#include <utility>
#include <vector>

#include "libdata/mask_rle.h"

namespace gtforge {

struct CocoMaskRef {
  const MaskRle* rle = nullptr;
  long long area = 0;  // RleArea(*rle)
};

// One image and one category: its GT masks (all scored, none crowd or ignored) and detections.
struct CocoEvalCell {
  int image = 0;  // the image's place in the evaluation's image order (pycocotools: sorted imgIds)
  int category = 0;
  std::vector<CocoMaskRef> gts;
  std::vector<CocoMaskRef> dts;
  std::vector<double> dt_scores;  // per detection, input order
};

struct CocoEvalParams {
  std::vector<double> iou_thresholds;  // np.linspace(.5, .95, 10)
  std::vector<double> rec_thresholds;  // np.linspace(0, 1, 101)
  std::vector<int> max_dets{1, 10, 100};
  // areaRng: all [0, 1e5^2], small [0, 32^2], medium [32^2, 96^2], large [96^2, 1e5^2]; the
  // first must be 'all' (the per-category tables are of it).
  std::vector<std::pair<double, double>> area_ranges{{0, 1e10}, {0, 1024}, {1024, 9216}, {9216, 1e10}};
};
CocoEvalParams DefaultCocoEvalParams();
// np.linspace(start, stop, num) bit for bit: i * ((stop - start) / (num - 1)) + start, the last stop.
std::vector<double> NumpyLinspace(double start, double stop, int num);

struct CocoCategoryScores {
  int category = 0;
  long long num_gt = 0, num_dt = 0;  // all GT; detections kept (<= maxDets[-1] per image)
  // precision[t][r] at maxDets[-1] and recall[m][t] per maxDets[m]; -1 everywhere without GT.
  std::vector<std::vector<double>> precision;
  std::vector<std::vector<double>> recall;
  double ap = -1;  // mean precision over t and r (detectron2's per-category AP); -1 without GT
};

struct CocoMaskScores {
  CocoEvalParams params;
  std::vector<CocoCategoryScores> categories;  // in the order given
  // summarize()'s stats for area 'all': AP@[.5:.95], AP50, AP75 (maxDets 100), AR per maxDets.
  double ap = -1, ap50 = -1, ap75 = -1;
  std::vector<double> ar;  // AR1, AR10, AR100
  // summarize()'s AP and AR (maxDets[-1]) per area range, in params.area_ranges order: [0] is
  // 'all' (= ap, ar.back()), then APs/APm/APl and ARs/ARm/ARl; -1 when no GT is in the range.
  std::vector<double> ap_by_area, ar_by_area;
};

// Runs evaluate and accumulate over `cells` for the listed categories (cells of other categories
// are not scored; pycocotools' catIds are the GT file's categories). The cells' IoUs and
// matching run on `threads` threads; the result does not depend on their number.
CocoMaskScores EvaluateCocoMasks(const std::vector<CocoEvalCell>& cells, const std::vector<int>& categories,
                                 const CocoEvalParams& params = DefaultCocoEvalParams(), int threads = 1);

// A category's AP at IoU threshold index t (mean of precision[t] over the recall thresholds) and
// its AR at maxDets[-1] (mean of recall over t); -1 without GT.
double CategoryApAt(const CocoCategoryScores& c, size_t t);
double CategoryAr(const CocoCategoryScores& c);

// The IoU of every detection (rows) with every GT (columns), each as RleIou.
std::vector<std::vector<double>> CocoIouMatrix(const std::vector<CocoMaskRef>& dts, const std::vector<CocoMaskRef>& gts);

}  // namespace gtforge
