#include "tools/pipelines/eval_det.h"

#include <cstdio>
#include <filesystem>
#include <nlohmann/json.hpp>
#include <set>
#include <stdexcept>

#include "formats/atomic_file.h"
#include "formats/output_folder.h"
#include "formats/pr_curve_png.h"
#include "libdata/scannet_det_classes.h"
#include "tools/pipelines/usage_error.h"

namespace gtforge {

namespace fs = std::filesystem;

std::string IouTag(double iou) {
  char b[32];
  std::snprintf(b, sizeof b, "%.2f", iou);
  return b;
}

void CheckEvalDetOptions(const EvalDetOptions& o) {
  if (o.iou.empty()) throw UsageError("--iou: expected at least one threshold in [0, 1)");
  std::set<std::string> tags;
  for (double t : o.iou) {
    if (!(t >= 0 && t < 1)) throw UsageError("--iou: thresholds must be in [0, 1), got " + std::to_string(t));
    if (!tags.insert(IouTag(t)).second)
      throw UsageError("--iou: thresholds must differ in their first two decimals");
  }
}

EvalDetReport RunEvalDet(const EvalDetOptions& a) {
  CheckEvalDetOptions(a);
  std::vector<fs::path> outputs = {"metrics.json", "metrics.csv"};  // relative to the output folder
  for (double t : a.iou) outputs.push_back("pr_curve_iou" + IouTag(t) + ".png");
  StagedParts staged(a.output, outputs, a.overwrite);  // checked now, published by Commit() at the end
  EvalDetReport report;
  const DetGroundTruth gt = ReadDetGroundTruth(a.gt, a.labels, &report.warnings);
  const auto pred = ReadDetPredictions(a.pred, a.labels, &report.warnings);
  const std::vector<DetEvalScene> scenes = JoinDetScenes(gt, pred);
  report.scenes = scenes.size();
  report.gt_ignored_boxes = gt.ignored_boxes;
  for (const DetEvalScene& s : scenes) {
    report.gt_boxes += s.gt.size();
    report.pred_boxes += s.pred.size();
    report.scenes_without_pred += pred.count(s.name) ? 0 : 1;
  }
  DetEvalOptions o;
  o.iou_thresholds = a.iou;
  o.threads = a.threads;
  report.results = EvaluateDetections(scenes, o);

  const nlohmann::json info = {{"gt", a.gt}, {"pred", a.pred}, {"num_scenes", report.scenes},
                               {"num_gt", report.gt_boxes}, {"num_pred", report.pred_boxes},
                               {"gt_ignored_boxes", gt.ignored_boxes},
                               {"protocol", "VoteNet eval_det / mmdet3d indoor_eval, axis-aligned IoU, "
                                            "VOC all-point AP; ties in score keep input order"}};
  WriteFileAtomic(staged.path(outputs[0]), DetMetricsJson(report.results, info));
  WriteFileAtomic(staged.path(outputs[1]), DetMetricsCsv(report.results));
  for (const ThresholdDetResult& r : report.results) {
    std::vector<PrCurve> curves;
    for (const ClassDetResult& c : r.classes) {
      if (!c.has_gt) continue;
      char ap[32];
      std::snprintf(ap, sizeof ap, "AP %.1f", 100.0 * c.ap);
      curves.push_back({ScanNetDetClassName(c.label), ap, c.recall_curve, c.precision_curve});
    }
    char title[96];
    std::snprintf(title, sizeof title, "PR curves at IoU %.2f  (mAP %.2f)", r.iou, 100.0 * r.map);
    WriteFileAtomic(staged.path("pr_curve_iou" + IouTag(r.iou) + ".png"), EncodePrCurvePng(title, curves));
    ++report.pr_curve_pngs;
  }
  staged.Commit();
  return report;
}

}  // namespace gtforge
