// gtforge eval mask: options, the per-object table (IoU statistics, AP70, COCO mask AP) and the
// counts of tools/pipelines/eval_mask.h.
#include <cmath>
#include <cstdio>
#include <memory>
#include <string>

#include "libdata/parallel.h"
#include "tools/cli/cli.h"
#include "tools/cli/eval_commands.h"
#include "tools/cli/progress_bar.h"
#include "tools/pipelines/eval_mask.h"

namespace gtforge {

namespace {

struct EvalMaskArgs : EvalMaskOptions {
  EvalMaskArgs() { threads = DefaultThreadCount(); }
  std::string dataset_arg, pred_arg, targets_arg, output_arg;
  bool quiet = false;
};

std::string Pct(double v) {
  if (!(v > -1) || !std::isfinite(v)) return "-";
  char b[16];
  std::snprintf(b, sizeof b, "%.1f", 100 * v);
  return b;
}

std::string Iou(const IouSummary& s, double v) {
  if (s.count == 0) return "-";
  char b[16];
  std::snprintf(b, sizeof b, "%.3f", v);
  return b;
}

void PrintTable(const EvalMaskReport& r) {
  const MaskEvalScores& s = r.scores;
  std::printf("%-8s %9s %8s %8s %8s %6s | %6s %6s %6s %6s %9s\n", "object", "instances", "mean IoU", "median", "q25",
              "AP70", "AP", "AP50", "AP75", "AR100", "coco gt/dt");
  auto row = [&](const std::string& label, const IouSummary& iou, double ap, double ap50, double ap75, double ar,
                 long long gts, long long dts) {
    const std::string counts = std::to_string(gts) + "/" + std::to_string(dts);
    std::printf("%-8s %9lld %8s %8s %8s %6s | %6s %6s %6s %6s %9s\n", label.c_str(), iou.count,
                Iou(iou, iou.mean).c_str(), Iou(iou, iou.median).c_str(), Iou(iou, iou.q25).c_str(),
                iou.count ? Pct(iou.ap70).c_str() : "-", Pct(ap).c_str(), Pct(ap50).c_str(), Pct(ap75).c_str(),
                Pct(ar).c_str(), counts.c_str());
  };
  const CocoMaskScores& c = s.coco;
  auto threshold_index = [&](double v) {
    for (size_t t = 0; t < c.params.iou_thresholds.size(); ++t)
      if (c.params.iou_thresholds[t] == v) return t;
    return size_t{0};
  };
  for (const CocoCategoryScores& k : c.categories) {
    auto it = s.object_iou.find(k.category);
    if (k.num_gt == 0 && k.num_dt == 0 && it == s.object_iou.end()) continue;
    row("obj " + std::to_string(k.category), it == s.object_iou.end() ? IouSummary() : it->second, k.ap,
        CategoryApAt(k, threshold_index(0.5)), CategoryApAt(k, threshold_index(0.75)), CategoryAr(k), k.num_gt, k.num_dt);
  }
  row("all", s.all_iou, c.ap, c.ap50, c.ap75, c.ar.empty() ? -1 : c.ar.back(), s.coco_gts, s.coco_dets);
  if (c.ar.size() == 3) std::printf("COCO AR1 %s, AR10 %s, AR100 %s (percent)\n", Pct(c.ar[0]).c_str(), Pct(c.ar[1]).c_str(), Pct(c.ar[2]).c_str());
  if (c.ap_by_area.size() == 4 && c.ar_by_area.size() == 4)
    std::printf("COCO by mask area (small <= 32^2 <= medium <= 96^2 <= large px, ends inclusive as pycocotools): APs %s, APm %s, APl %s, ARs %s, ARm %s, ARl %s "
                "(percent; -: no GT in range)\n", Pct(c.ap_by_area[1]).c_str(), Pct(c.ap_by_area[2]).c_str(),
                Pct(c.ap_by_area[3]).c_str(), Pct(c.ar_by_area[1]).c_str(), Pct(c.ar_by_area[2]).c_str(),
                Pct(c.ar_by_area[3]).c_str());
}

int RunEvalMaskCommand(EvalMaskArgs& a) {
  a.dataset = a.dataset_arg;
  a.pred = a.pred_arg;
  a.targets = a.targets_arg;
  a.output = a.output_arg;
  ProgressBar progress("eval mask", a.quiet);
  const EvalMaskReport r = RunEvalMask(a, progress);
  const MaskEvalCounts& c = r.inputs.counts;
  std::printf("ground truth: %s/%s mask_visib (%zu target images, %lld target instances; targets: %s)\n",
              a.dataset_arg.c_str(), a.split.c_str(), r.inputs.images.size(), r.scores.all_iou.count,
              r.inputs.targets_source.c_str());
  std::printf("predictions:  %s (%s, %lld %s, %lld evaluated", a.pred_arg.c_str(),
              r.inputs.pred_format == "png" ? "PNG per GT instance" : "COCO RLE results", c.pred_entries,
              r.inputs.pred_format == "png" ? "PNGs" : "entries", c.evaluated);
  if (c.image_not_a_target) std::printf(", %lld for images without targets (skipped)", c.image_not_a_target);
  if (c.missing_png) std::printf(", %lld GT instances without a PNG (IoU 0)", c.missing_png);
  if (c.empty_png) std::printf(", %lld empty PNGs (IoU 0)", c.empty_png);
  std::printf(")\n");
  PrintTable(r);
  std::printf("AP70: share of target instances with IoU > 0.7 (clean-pvnet); AP..AR100: pycocotools COCOeval segm\n");
  std::printf("scored in %.3f s; wrote %s: scores.json, instances.csv, %zu PR-curve PNG(s)\n", r.score_seconds,
              a.output_arg.c_str(), r.plots);
  return 0;
}

}  // namespace

void AddEvalMaskCommand(CLI::App& eval, int& exit_code) {
  auto* cmd = eval.add_subcommand(
      "mask", "Predicted instance masks against a BOP split's mask_visib: per-instance IoU statistics, the "
              "clean-pvnet / seed 002 AP70, and COCO mask AP@[.5:.95], AP50, AP75, AR as pycocotools computes them "
              "(docs/eval_mask.md).");
  cmd->footer(
      "Predictions: a folder mirroring the split, PRED/{scene_id:06d}/mask_visib/{im_id:06d}_{gt_id:06d}.png (8-bit\n"
      "0/255, one per GT instance, no scores), or a BOP challenge 2D segmentation results JSON: a list of {scene_id,\n"
      "image_id, category_id, score, segmentation: {size: [h, w], counts}, time}, counts a COCO compressed RLE string\n"
      "or a list of run lengths (column-major).\n"
      "Targets: DATASET/test_targets_bop19.json when present (or --targets), else every GT with visib_fract >= 0.1;\n"
      "the COCO AP matches every non-empty GT of the target images, as bop_toolkit's eval_bop22_coco.py does.\n"
      "Examples:\n"
      "  gtforge eval mask out/demo --split train_pbr --pred out/demo/train_pbr -o out/eval_mask\n"
      "  gtforge eval mask lmo --pred mymethod_lmo-test.json -o out/lmo_masks\n"
      "Exit codes: 0 ok, 1 bad input (nothing is written), 2 usage error.");
  auto a = std::make_shared<EvalMaskArgs>();
  cmd->add_option("dataset,--dataset", a->dataset_arg, "BOP dataset folder")->required();
  cmd->add_option("--split", a->split, "split folder holding the scenes (default test)");
  cmd->add_option("--pred", a->pred_arg, "PNG folder or COCO RLE results JSON")->required();
  cmd->add_option("--targets", a->targets_arg, "targets JSON (default DATASET/test_targets_bop19.json when present)");
  cmd->add_option("-o,--output", a->output_arg, "folder for scores.json, instances.csv, pr_curve_iou*.png")->required();
  cmd->add_option("-j,--threads", a->threads, "worker threads for reading and scoring masks; the output is the same for any count (default: all cores)")
      ->check(CLI::PositiveNumber);
  cmd->add_flag("--overwrite", a->overwrite, "replace output files gtforge wrote");
  cmd->add_flag("-q,--quiet", a->quiet, "no progress output");
  cmd->callback([a, &exit_code] { exit_code = RunEvalMaskCommand(*a); });
}

}  // namespace gtforge
