// gtforge eval pose: options, the per-object table (AR_VSD, AR_MSSD, AR_MSPD, AR and the
// ADD(-S) / 2D projection / 5 cm 5 deg accuracies) and the counts of tools/pipelines/eval_pose.h.
#include <cmath>
#include <cstdio>
#include <memory>
#include <string>

#include "libdata/parallel.h"
#include "tools/cli/cli.h"
#include "tools/cli/eval_commands.h"
#include "tools/cli/progress_bar.h"
#include "tools/pipelines/eval_pose.h"

namespace gtforge {

namespace {

struct EvalPoseArgs : EvalPoseOptions {
  EvalPoseArgs() { threads = DefaultThreadCount(); }
  bool no_vsd = false, quiet = false;
};

std::string Pct(double v) {
  if (!std::isfinite(v)) return "-";
  char b[16];
  std::snprintf(b, sizeof b, "%.1f", 100 * v);
  return b;
}

double ObjectValue(const PoseMetricScores* m, int obj) {
  if (!m) return NAN;
  auto it = m->object_average_recall.find(obj);
  return it == m->object_average_recall.end() ? NAN : it->second;
}

void PrintTable(const EvalPoseReport& r) {
  const PoseEvalScores& s = r.scores;
  const char* names[] = {"vsd", "mssd", "mspd", "add_s", "proj", "5cm5deg"};
  std::printf("%-8s %8s %7s %7s %7s %7s %7s %7s %8s\n", "object", "targets", "AR_VSD", "AR_MSSD", "AR_MSPD", "AR",
              "ADD(-S)", "proj5px", "5cm5deg");
  auto row = [&](const std::string& label, long long targets, auto value) {
    double v[6];
    for (int k = 0; k < 6; ++k) v[k] = value(s.Find(names[k]));
    const double ar = std::isfinite(v[0]) ? (v[0] + v[1] + v[2]) / 3 : NAN;
    std::printf("%-8s %8lld %7s %7s %7s %7s %7s %7s %8s\n", label.c_str(), targets, Pct(v[0]).c_str(),
                Pct(v[1]).c_str(), Pct(v[2]).c_str(), Pct(ar).c_str(), Pct(v[3]).c_str(), Pct(v[4]).c_str(),
                Pct(v[5]).c_str());
  };
  for (int obj : r.obj_ids) {
    long long targets = 0;
    if (const PoseMetricScores* m = s.Find("mssd"); m && !m->recalls.empty()) {
      auto it = m->recalls[0].by_object.find(obj);
      if (it != m->recalls[0].by_object.end()) targets = it->second.targets;
    }
    row("obj " + std::to_string(obj), targets, [&](const PoseMetricScores* m) { return ObjectValue(m, obj); });
  }
  row("all", r.inputs.target_instances, [](const PoseMetricScores* m) { return m ? m->average_recall : NAN; });
}

int RunEvalPoseCommand(EvalPoseArgs& a) {
  a.vsd = !a.no_vsd;
  ProgressBar progress("eval pose", a.quiet);
  const EvalPoseReport r = RunEvalPose(a, progress);
  const PoseEvalInputCounts& c = r.inputs.counts;
  std::printf("ground truth: %s/%s (%zu target images, %lld target instances; targets: %s)\n", a.dataset.c_str(),
              a.split.c_str(), r.inputs.images.size(), r.inputs.target_instances, r.inputs.targets_source.c_str());
  std::printf("estimates:    %s (%lld rows, %lld evaluated", a.pred.c_str(), c.csv_rows, c.evaluated);
  if (c.beyond_inst_count) std::printf(", %lld beyond the inst_count best of their image and object", c.beyond_inst_count);
  if (c.image_not_in_dataset) std::printf(", %lld for images not in the split (skipped)", c.image_not_in_dataset);
  if (c.image_not_a_target) std::printf(", %lld for images without targets (skipped)", c.image_not_a_target);
  if (c.object_not_a_target) std::printf(", %lld for objects not a target of their image (skipped)", c.object_not_a_target);
  std::printf(")\n");
  PrintTable(r);
  if (!a.vsd) std::printf("VSD not computed (--no-vsd): AR_VSD and AR are left out\n");
  std::printf("errors computed in %.2f s (%.0f estimates/s, %d threads)\n", r.error_seconds,
              r.error_seconds > 0 ? c.evaluated / r.error_seconds : 0.0, a.threads);
  std::printf("wrote %s: scores.json, errors.csv, %zu plot(s) in plots/\n", a.output.c_str(), r.plots);
  return 0;
}

}  // namespace

void AddEvalPoseCommand(CLI::App& eval, int& exit_code) {
  auto* cmd = eval.add_subcommand(
      "pose", "6D pose errors and BOP19 scores (AR_VSD, AR_MSSD, AR_MSPD, AR) as bop_toolkit computes them, plus "
              "ADD(-S), 2D projection and 5 cm 5 deg accuracies (docs/eval_pose.md).");
  cmd->footer(
      "Inputs: a BOP dataset (camera.json, models/ with models_info.json, SPLIT/*/scene_gt*.json and depth/),\n"
      "and a BOP19 results CSV: scene_id,im_id,obj_id,score,R,t,time (R row-major, t in mm, time -1 if unknown).\n"
      "Targets: DATASET/test_targets_bop19.json when present (or --targets), else every GT with visib_fract >= 0.1.\n"
      "Examples:\n"
      "  gtforge eval pose --dataset out/demo --split train_pbr --pred preds.csv -o out/eval_pose\n"
      "  gtforge eval pose --dataset lmo --pred mymethod_lmo-test.csv --no-vsd -o out/lmo_eval\n"
      "Exit codes: 0 ok, 1 bad input (nothing is written), 2 usage error.");
  auto a = std::make_shared<EvalPoseArgs>();
  cmd->add_option("--dataset", a->dataset, "BOP dataset folder")->required();
  cmd->add_option("--split", a->split, "split folder holding the scenes (default test)");
  cmd->add_option("--pred", a->pred, "BOP19 results CSV")->required();
  cmd->add_option("--targets", a->targets, "targets JSON (default DATASET/test_targets_bop19.json when present)");
  cmd->add_option("-o,--output", a->output, "folder for scores.json, errors.csv and plots/")->required();
  cmd->add_flag("--no-vsd", a->no_vsd, "skip VSD (no rendering): MSSD, MSPD and the accuracies only");
  cmd->add_option("--vsd-delta", a->vsd_delta_mm, "VSD visibility tolerance in mm (default 15; 5 for ITODD)")
      ->check(CLI::PositiveNumber);
  cmd->add_option("-j,--threads", a->threads, "worker threads (default: all cores)")->check(CLI::PositiveNumber);
  cmd->add_flag("--overwrite", a->overwrite, "replace output files gtforge wrote");
  cmd->add_flag("-q,--quiet", a->quiet, "no progress output");
  cmd->callback([a, &exit_code] { exit_code = RunEvalPoseCommand(*a); });
}

}  // namespace gtforge
