// gtforge eval det: 3D detection mAP / AR exactly as VoteNet and mmdet3d compute it
// (DESIGN.md §4.4, docs/eval_det.md), printed as seed 000's Table 1 and written as JSON, CSV
// and PR-curve PNGs. Also registers `gtforge bench eval-det`.
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <iostream>
#include <memory>
#include <set>
#include <stdexcept>
#include <string>
#include <vector>

#include "formats/atomic_file.h"
#include "formats/detection_io.h"
#include "formats/pr_curve_png.h"
#include "libdata/parallel.h"
#include "libdata/scannet_det_classes.h"
#include "tools/cli.h"
#include "tools/eval_det_bench.h"

namespace gtforge {

namespace fs = std::filesystem;

namespace {

struct EvalDetArgs {
  std::string gt, pred, output, labels = "class";
  std::vector<double> iou{0.25, 0.5};
  int threads = DefaultThreadCount();
  bool overwrite = false;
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

// Seed 000 Table 1 layout: classes as columns, one row per metric and threshold, mean last.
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

std::string ThresholdTag(double iou) {
  char b[32];
  std::snprintf(b, sizeof b, "%.2f", iou);
  return b;
}

int RunEvalDet(const EvalDetArgs& a) {
  const fs::path out(a.output);
  std::vector<fs::path> outputs = {out / "metrics.json", out / "metrics.csv"};
  std::set<std::string> tags;
  if (a.iou.empty()) throw CLI::ValidationError("--iou", "expected at least one threshold in [0, 1)");
  for (double t : a.iou) {
    if (!(t >= 0 && t < 1)) throw CLI::ValidationError("--iou", "thresholds must be in [0, 1), got " + std::to_string(t));
    if (!tags.insert(ThresholdTag(t)).second)
      throw CLI::ValidationError("--iou", "thresholds must differ in their first two decimals");
    outputs.push_back(out / ("pr_curve_iou" + ThresholdTag(t) + ".png"));
  }
  if (!a.overwrite)
    for (const fs::path& p : outputs)
      if (fs::exists(p)) throw std::runtime_error(p.string() + " exists (pass --overwrite to replace it)");
  const DetIntLabels labels = a.labels == "nyu40" ? DetIntLabels::kNyu40 : DetIntLabels::kClassIndex;
  std::vector<std::string> warnings;
  const DetGroundTruth gt = ReadDetGroundTruth(a.gt, labels, &warnings);
  const auto pred = ReadDetPredictions(a.pred, labels, &warnings);
  for (const std::string& w : warnings) std::cerr << "warning: " << w << "\n";
  const std::vector<DetEvalScene> scenes = JoinDetScenes(gt, pred);
  size_t n_gt = 0, n_pred = 0, scenes_without_pred = 0;
  for (const DetEvalScene& s : scenes) {
    n_gt += s.gt.size();
    n_pred += s.pred.size();
    scenes_without_pred += pred.count(s.name) ? 0 : 1;
  }
  DetEvalOptions o;
  o.iou_thresholds = a.iou;
  o.threads = a.threads;
  const std::vector<ThresholdDetResult> results = EvaluateDetections(scenes, o);

  std::printf("ground truth: %s (%zu scenes, %zu boxes", a.gt.c_str(), scenes.size(), n_gt);
  if (gt.ignored_boxes) std::printf(", %d boxes of other nyu40 classes ignored", gt.ignored_boxes);
  std::printf(")\npredictions:  %s (%zu boxes", a.pred.c_str(), n_pred);
  if (scenes_without_pred) std::printf(", %zu GT scenes without a prediction entry", scenes_without_pred);
  std::printf(")\n");
  PrintTable(results);

  // Everything is computed before the first file is written.
  const nlohmann::json info = {{"gt", a.gt}, {"pred", a.pred}, {"num_scenes", scenes.size()},
                               {"num_gt", n_gt}, {"num_pred", n_pred}, {"gt_ignored_boxes", gt.ignored_boxes},
                               {"protocol", "VoteNet eval_det / mmdet3d indoor_eval, axis-aligned IoU, "
                                            "VOC all-point AP; ties in score keep input order"}};
  const std::string json = DetMetricsJson(results, info), csv = DetMetricsCsv(results);
  std::vector<std::pair<fs::path, std::string>> pngs;
  for (const ThresholdDetResult& r : results) {
    std::vector<PrCurve> curves;
    for (const ClassDetResult& c : r.classes) {
      if (!c.has_gt) continue;
      char ap[32];
      std::snprintf(ap, sizeof ap, "AP %.1f", 100.0 * c.ap);
      curves.push_back({ScanNetDetClassName(c.label), ap, c.recall_curve, c.precision_curve});
    }
    char title[96];
    std::snprintf(title, sizeof title, "PR curves at IoU %.2f  (mAP %.2f)", r.iou, 100.0 * r.map);
    pngs.emplace_back(out / ("pr_curve_iou" + ThresholdTag(r.iou) + ".png"), EncodePrCurvePng(title, curves));
  }
  WriteFileAtomic(outputs[0], json);
  WriteFileAtomic(outputs[1], csv);
  for (const auto& [path, bytes] : pngs) WriteFileAtomic(path, bytes);
  std::printf("wrote %s: metrics.json, metrics.csv, %zu PR-curve PNG(s)\n", a.output.c_str(), pngs.size());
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
  det->add_option("--labels", a->labels, "meaning of integer JSON labels: class (index 0..17) or nyu40")
      ->check(CLI::IsMember({"class", "nyu40"}));
  det->add_option("-j,--threads", a->threads, "worker threads (default: all cores)")->check(CLI::PositiveNumber);
  det->add_flag("--overwrite", a->overwrite, "replace existing metrics files");
  det->callback([a, &exit_code] { exit_code = RunEvalDet(*a); });

  // `gtforge bench eval-det` when the bench command exists (registered before this), else `eval bench`.
  CLI::App* bench = nullptr;
  for (CLI::App* sub : app.get_subcommands([](CLI::App* s) { return s->get_name() == "bench"; })) bench = sub;
  if (bench)
    AddEvalDetBench(*bench, "eval-det", exit_code);
  else
    AddEvalDetBench(*eval, "bench", exit_code);
}

}  // namespace gtforge
