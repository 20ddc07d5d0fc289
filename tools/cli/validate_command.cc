// gtforge validate PATH: options, the summary table and the exit code of
// tools/pipelines/validate.h (0 clean, 3 problems found, 1 unreadable input, 2 usage).
#include <cstdio>
#include <memory>

#include "libdata/parallel.h"
#include "tools/cli/cli.h"
#include "tools/cli/progress_bar.h"
#include "tools/pipelines/validate.h"

namespace gtforge {

namespace {

int RunValidateCommand(const ValidateOptions& o, bool quiet, int max_listed) {
  try {
    CheckValidateOptions(o);
  } catch (const std::invalid_argument& e) {
    throw UsageError(e.what());
  }
  ProgressBar progress("validate", quiet);
  const ValidationReport r = RunValidate(o, progress);
  std::string splits;
  for (const std::string& x : r.splits) splits += (splits.empty() ? ", splits " : ", ") + x;
  std::printf("%s: %s dataset (detected from %s)%s; %d of %d %s(s) checked\n", r.path.c_str(), r.kind.c_str(),
              r.detection.c_str(), splits.c_str(), r.frames_checked, r.frames_total, r.unit.c_str());
  if (!r.exact_because.empty()) std::printf("exact mode %s (%s)\n", r.exact ? "on" : "off", r.exact_because.c_str());
  std::printf("%s", SummaryTable(r).c_str());
  int listed = 0;
  for (const Finding& f : r.sink.findings()) {
    if (max_listed >= 0 && listed >= max_listed) break;
    ++listed;
    std::printf("%s %s: %s%s%s: %s\n", f.fixed ? "fixed" : f.severity == Severity::kError ? "error" : "warning",
                f.check.c_str(), f.file.c_str(), FindingIds(f).empty() ? "" : " ", FindingIds(f).c_str(), f.message.c_str());
  }
  const long long total = static_cast<long long>(r.sink.findings().size());
  if (listed < total) std::printf("... %lld more finding(s) (all of them in report.json with -o)\n", total - listed);
  for (const std::string& f : r.fixed_files) std::printf("--fix rewrote %s (old file kept as %s.bak)\n", f.c_str(), f.c_str());
  if (!o.report_dir.empty())
    std::printf("wrote %s: report.json, report.html\n", o.report_dir.string().c_str());
  const long long errors = r.sink.errors();
  std::printf("%s: %lld problem(s), %lld warning(s)\n", errors ? "PROBLEMS" : "CLEAN", errors, r.sink.warnings());
  return errors ? 3 : 0;
}

}  // namespace

void AddValidateCommand(CLI::App& app, int& exit_code) {
  auto* cmd = app.add_subcommand(
      "validate",
      "Check a dataset on disk and say exactly what is wrong: BOP / SIXD (files, schema, ids, rotations, intrinsics, "
      "images, masks, models_info, scene_gt_info and test targets recomputed, every GT object re-rendered at its pose "
      "against the stored depth and masks), ScanNet npy exports, posed images and fruxel volumes.");
  cmd->footer(
      "Examples:\n"
      "  gtforge validate out/demo                       # full pass, summary table\n"
      "  gtforge validate out/demo -o out/demo_report    # + report.json and report.html\n"
      "  gtforge validate out/demo --max-frames 20 --every 5   # a quick pass\n"
      "  gtforge validate out/demo --fix                 # rewrite scene_gt_info / models_info / test targets\n"
      "  gtforge validate out/scannet_export             # ScanNet npy export (VoteNet, mmdet3d or --layout both)\n"
      "  gtforge validate out/posed_images               # scannet images / mmdet3d posed_images\n"
      "  gtforge validate out/demo --kind fruxel         # the fruxel volumes of a BOP dataset\n"
      "Kinds (detected from the folder, said on the first line; --kind to name one):\n"
      "  bop, sixd        layout, schema, ids, R, K, depth_scale, images, masks, models_info, scene_gt_info (SIXD:\n"
      "                   gt.yml obj_bb), test targets, and the re-render below\n"
      "  scannet-votenet, scannet-mmdet3d   dtypes and shapes of every .npy, counts, values, nyu40 labels of the 18\n"
      "                   classes, axis_align_matrix a rotation about z, every box row recomputed from _vert +\n"
      "                   _ins_label + _sem_label (a box larger than its points is a warning: --max-points exports)\n"
      "  posed-images     intrinsics, every pose a finite rigid 4x4, images decoded (one size per scene), depth PNGs,\n"
      "                   index.json against the files\n"
      "  fruxel           scene_fruxel.json, shapes and dtypes, label values, the silhouette against the masks and\n"
      "                   the front slice against the depth (within one slice); or the Z-GAN layout\n"
      "Pose checks: each GT object is re-rendered at its pose with gtforge's Embree renderer (pixel centres at integer\n"
      "(u, v), OpenCV); per GT: the share of mask_visib pixels whose stored depth is within --depth-tolerance of the\n"
      "render, the median offset (--depth-bias), and the IoU of stored mask / mask_visib with the render (--min-iou).\n"
      "Exact mode (--exact; auto: on for folders gtforge wrote, i.e. with a gtforge manifest) tightens both for data\n"
      "whose depth and masks were rendered at the stored poses: it catches a pose rotated by 1 degree. Use\n"
      "--exact off for captured depth (e.g. `aruco label --depth` on a real capture).\n"
      "A failing mask is diagnosed: swapped with another GT, offset by whole pixels, or OpenGL pixel centres.\n"
      "--fix rewrites only derivable files, atomically, keeping the old one as *.bak; never images or poses.\n"
      "Exit codes: 0 clean, 3 problems found, 1 unreadable input (not a dataset), 2 usage error.");
  auto o = std::make_shared<ValidateOptions>();
  o->threads = DefaultThreadCount();
  auto quiet = std::make_shared<bool>(false);
  auto max_listed = std::make_shared<int>(50);
  auto report = std::make_shared<std::string>();
  cmd->add_option("path", o->dataset, "the dataset folder")->required();
  cmd->add_option("--kind", o->kind, "auto (detect from the folder), bop, sixd, scannet-votenet, scannet-mmdet3d, "
                                     "posed-images or fruxel")
      ->check(CLI::IsMember(ValidateKinds()));
  cmd->add_option("-o,--output", *report, "folder for report.json and report.html (gtforge's output policy)");
  cmd->add_flag("--overwrite", o->overwrite, "replace a report folder gtforge wrote");
  cmd->add_option("--depth-tolerance", o->depth_tolerance_mm, "stored vs rendered depth per pixel [mm] (default 10)");
  cmd->add_option("--depth-bias", o->depth_bias_mm, "largest |median(stored - rendered depth)| per GT [mm] (default 2)");
  cmd->add_option("--min-depth-share", o->min_depth_share,
                  "least share of mask_visib pixels whose depth agrees (default 0.95)");
  cmd->add_option("--min-iou", o->min_mask_iou, "least IoU of stored mask / mask_visib with the re-render (default 0.98)");
  cmd->add_option("--exact", o->exact_mode,
                  "auto, on or off: exact mode for rendered datasets (mask IoU >= 0.995, p95 |stored - rendered depth| "
                  "<= max(0.5 mm, depth_scale)); auto = on when the folder holds a gtforge manifest")
      ->check(CLI::IsMember({"auto", "on", "off"}));
  cmd->add_option("--max-frames", o->max_frames, "check at most N frames (default: all)");
  cmd->add_option("--every", o->every, "check every K-th frame (default 1)");
  cmd->add_flag("--fix", o->fix, "rewrite scene_gt_info.json, models_info.json and test_targets_bop19.json from the "
                                 "recomputed values where they differ (old files kept as *.bak); BOP only; needs the full pass");
  cmd->add_option("--html-frames", o->html_frames, "worst frames (bop, sixd) or volumes (fruxel) pictured in report.html (default 6)")
      ->check(CLI::NonNegativeNumber);
  cmd->add_option("--list", *max_listed, "findings printed on the terminal (default 50, -1: all)");
  cmd->add_option("-j,--threads", o->threads, "worker threads (default: all cores)")->check(CLI::PositiveNumber);
  cmd->add_flag("-q,--quiet", *quiet, "no progress output");
  cmd->callback([o, quiet, max_listed, report, &exit_code] {
    o->report_dir = *report;
    exit_code = RunValidateCommand(*o, *quiet, *max_listed);
  });
}

}  // namespace gtforge
