// gtforge eval det: options, the per-class table (the layout of ImVoxelNet's / ImVoxelENet's
// ScanNet table: classes as columns, AP and AR at each IoU) and the summary of
// tools/pipelines/eval_det.h.
#include <cmath>
#include <cstdio>
#include <memory>
#include <set>
#include <stdexcept>
#include <string>
#include <vector>

#include "libdata/parallel.h"
#include "libdata/scannet_det_classes.h"
#include "tools/cli/cli.h"
#include "tools/cli/eval_commands.h"
#include "tools/pipelines/eval_det.h"

namespace gtforge {

namespace {

struct EvalDetArgs : EvalDetOptions {
  EvalDetArgs() { threads = DefaultThreadCount(); }
  std::string label_names = "class";  // --labels
};

// A cell of the table: percent with one decimal, "-" for a class absent from both inputs, "n/a"
// for a class with predictions but no GT.
std::string Cell(const ClassDetResult* c, bool ap) {
  if (!c) return "-";
  if (!c->has_gt) return "n/a";
  char b[16];
  std::snprintf(b, sizeof b, "%.1f", 100.0 * (ap ? c->ap : c->recall));
  return b;
}

// Classes as columns, one row per metric and threshold, mean last.
void PrintTable(const std::vector<ThresholdDetResult>& results) {
  std::printf("%-8s", "");
  for (int k = 0; k < kScanNetDetClassCount; ++k) std::printf(" %6s", ScanNetDetClassShortName(k));
  std::printf(" | %6s\n", "mean");
  for (int ap = 1; ap >= 0; --ap) {
    for (const ThresholdDetResult& r : results) {
      std::vector<const ClassDetResult*> by_class(kScanNetDetClassCount, nullptr);
      for (const ClassDetResult& c : r.classes)
        if (c.label >= 0 && c.label < kScanNetDetClassCount) by_class[c.label] = &c;
      char head[16];
      std::snprintf(head, sizeof head, "%s@%.2f", ap ? "AP" : "AR", r.iou);
      std::printf("%-8s", head);
      for (int k = 0; k < kScanNetDetClassCount; ++k) std::printf(" %6s", Cell(by_class[k], ap).c_str());
      const double mean = ap ? r.map : r.ar;
      if (std::isfinite(mean))
        std::printf(" | %6.2f  (%s over %d classes)\n", 100.0 * mean, ap ? "mAP" : "AR", r.classes_in_mean);
      else
        std::printf(" | %6s\n", "n/a");
    }
  }
  std::set<std::string> no_gt;
  for (const ThresholdDetResult& r : results)
    for (const ClassDetResult& c : r.classes)
      if (!c.has_gt) no_gt.insert(ScanNetDetClassName(c.label) + std::string(" (") + std::to_string(c.num_pred) + " predictions)");
  if (!no_gt.empty()) {
    std::printf("classes with predictions but no GT (n/a: AP undefined, NaN in VoteNet/mmdet3d; left out of the means):");
    for (const std::string& s : no_gt) std::printf(" %s", s.c_str());
    std::printf("\n");
  }
}


int RunEvalDetCommand(const EvalDetArgs& a) {
  CheckEvalDetOptions(a);  // UsageError (exit 2) for bad --iou
  const EvalDetReport r = RunEvalDet(a);
  for (const std::string& w : r.warnings) std::fprintf(stderr, "warning: %s\n", w.c_str());
  std::printf("ground truth: %s (%zu scenes, %zu boxes", a.gt.c_str(), r.scenes, r.gt_boxes);
  if (r.gt_ignored_boxes) std::printf(", %d boxes of other nyu40 classes ignored", r.gt_ignored_boxes);
  std::printf(")\npredictions:  %s (%zu boxes", a.pred.c_str(), r.pred_boxes);
  if (r.scenes_without_pred) std::printf(", %zu GT scenes without a prediction entry", r.scenes_without_pred);
  std::printf(")\n");
  PrintTable(r.results);
  std::printf("wrote %s: metrics.json, metrics.csv, %zu PR-curve PNG(s)\n", a.output.c_str(), r.pr_curve_pngs);
  return 0;
}

}  // namespace

void AddEvalCommand(CLI::App& app, int& exit_code) {
  auto* eval = app.add_subcommand("eval", "Evaluate predictions offline against ground truth.");
  eval->require_subcommand(1);
  auto* det = eval->add_subcommand(
      "det", "3D detection per-class AP and recall, mAP and AR, exactly as VoteNet / mmdet3d (docs/eval_det.md).");
  det->footer(
      "Examples:\n"
      "  gtforge eval det --gt scannet_train_detection_data --pred preds.json -o out/eval\n"
      "  gtforge eval det --gt gt.json --pred preds_folder --iou 0.25,0.5 --labels nyu40 -o out/eval\n"
      "Exit codes: 0 ok, 1 bad input (nothing is written), 2 usage error.");
  auto a = std::make_shared<EvalDetArgs>();
  det->add_option("--gt", a->gt, "folder of {scene}_bbox.npy (VoteNet/mmdet3d layout) or a JSON file")->required();
  det->add_option("--pred", a->pred, "JSON file {scene: [{bbox, label, score}]} or folder of {scene}.json")->required();
  det->add_option("-o,--output", a->output, "folder for metrics.json, metrics.csv, pr_curve_iou*.png")->required();
  det->add_option("--iou", a->iou, "IoU thresholds, comma separated (default 0.25,0.5)")
      ->delimiter(',')
      ->check(CLI::Validator(
          [](std::string& v) {  // CLI11 reads an empty value as 0: `--iou ""` would run at IoU 0
            return v.empty() ? std::string("expected a threshold in [0, 1), got an empty value") : std::string();
          },
          "THRESHOLD"));
  det->add_option("--labels", a->label_names, "meaning of integer JSON labels: class (index 0..17) or nyu40")
      ->check(CLI::IsMember({"class", "nyu40"}));
  det->add_option("-j,--threads", a->threads, "worker threads (default: all cores)")->check(CLI::PositiveNumber);
  det->add_flag("--overwrite", a->overwrite, "replace metrics files gtforge wrote");
  det->callback([a, &exit_code] {
    a->labels = a->label_names == "nyu40" ? DetIntLabels::kNyu40 : DetIntLabels::kClassIndex;
    exit_code = RunEvalDetCommand(*a);
  });
  AddEvalPoseCommand(*eval, exit_code);
  AddEvalVoxelCommand(*eval, exit_code);
  AddEvalMaskCommand(*eval, exit_code);

}

}  // namespace gtforge
