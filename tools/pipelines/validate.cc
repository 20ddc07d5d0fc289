#include "tools/pipelines/validate.h"

#include <algorithm>
#include <stdexcept>

#include "formats/atomic_file.h"
#include "formats/output_folder.h"
#include "tools/pipelines/validate_bop.h"
#include "tools/pipelines/validate_html.h"
#include "tools/pipelines/validate_kinds.h"
#include "tools/pipelines/usage_error.h"

namespace gtforge {

namespace fs = std::filesystem;

const std::vector<std::string>& ValidateKinds() {
  static const std::vector<std::string> kinds = {"auto", "bop", "sixd", "scannet-votenet", "scannet-mmdet3d",
                                                 "posed-images", "fruxel"};
  return kinds;
}

namespace {

// The first entry of `dir` (recursively to `depth` levels) whose name satisfies `match`.
template <typename Match>
std::optional<fs::path> FindEntry(const fs::path& dir, int depth, Match&& match) {
  std::error_code ec;
  std::vector<fs::path> entries;
  for (const auto& e : fs::directory_iterator(dir, ec)) entries.push_back(e.path());
  std::sort(entries.begin(), entries.end());
  for (const fs::path& p : entries)
    if (match(p)) return p;
  if (depth > 0)
    for (const fs::path& p : entries)
      if (fs::is_directory(p))
        if (auto hit = FindEntry(p, depth - 1, match)) return hit;
  return std::nullopt;
}

// report.json and report.html in options.report_dir (when set), through the output policy.
void WriteReportFiles(const ValidateOptions& o, const ValidationReport& report, const BopReportPictures& pictures) {
  if (o.report_dir.empty()) return;
  StagedFolder out(o.report_dir, {o.overwrite});
  WriteFileAtomic(out.path() / "report.json", ReportJson(report).dump(2) + "\n");
  WriteFileAtomic(out.path() / "report.html", ValidationReportHtml(report, pictures));
  out.Commit();
}

bool EndsWith(const std::string& s, const std::string& tail) {
  return s.size() >= tail.size() && s.compare(s.size() - tail.size(), tail.size(), tail) == 0;
}

}  // namespace

DetectedKind DetectDatasetKind(const fs::path& dataset) {
  if (!fs::is_directory(dataset)) throw std::runtime_error(dataset.string() + ": not a folder");
  auto rel = [&](const fs::path& p) { return p.lexically_relative(dataset).generic_string(); };
  auto named = [](const std::string& name) { return [name](const fs::path& p) { return p.filename() == name; }; };
  auto ends = [](const char* tail) { return [tail](const fs::path& p) { return EndsWith(p.filename().string(), tail); }; };
  if (auto gt = FindEntry(dataset, 2, named("scene_gt.json"))) {
    std::string because = (fs::exists(dataset / "camera.json") ? "camera.json and " : "") + rel(*gt);
    if (auto f = FindEntry(dataset, 2, named("scene_fruxel.json")))
      because += "; it also holds fruxel volumes (" + rel(*f) + "): check them with --kind fruxel";
    return {"bop", because};
  }
  if (fs::exists(dataset / "camera.json")) return {"bop", "camera.json"};
  if (auto gt = FindEntry(dataset, 2, named("gt.yml"))) return {"sixd", rel(*gt)};
  if (fs::exists(dataset / "camera.yml")) return {"sixd", "camera.yml"};
  if (fs::is_directory(dataset / "votenet") && fs::is_directory(dataset / "mmdet3d"))
    if (auto m = FindEntry(dataset / "mmdet3d", 0, ends("_axis_align_matrix.npy")))
      return {"scannet-mmdet3d", "mmdet3d/" + m->filename().string() + " beside votenet/"};
  if (auto m = FindEntry(dataset, 0, ends("_axis_align_matrix.npy"))) return {"scannet-mmdet3d", rel(*m)};
  if (auto v = FindEntry(dataset, 0, ends("_vert.npy"))) return {"scannet-votenet", rel(*v)};
  if (auto i = FindEntry(dataset, 1, named("index.json"))) return {"posed-images", rel(*i) + " (gtforge scannet images)"};
  if (auto i = FindEntry(dataset, 2, named("intrinsic.txt"))) return {"posed-images", rel(*i) + " (mmdet3d posed_images)"};
  if (fs::is_directory(dataset / "FruxelModels")) return {"fruxel", "FruxelModels/ (Z-GAN layout)"};
  if (auto f = FindEntry(dataset, 3, named("scene_fruxel.json"))) return {"fruxel", rel(*f)};
  throw std::runtime_error(dataset.string() +
                           ": not a dataset gtforge knows (no scene_gt.json, camera.json, gt.yml, *_vert.npy, "
                           "intrinsic.txt, FruxelModels/ or scene_fruxel.json); name it with --kind");
}

void CheckValidateOptions(const ValidateOptions& o) {
  if (std::find(ValidateKinds().begin(), ValidateKinds().end(), o.kind) == ValidateKinds().end())
    throw UsageError("--kind: unknown kind \"" + o.kind + "\"");
  if (!(o.depth_tolerance_mm > 0)) throw UsageError("--depth-tolerance: expected a number > 0 (mm)");
  if (!(o.depth_bias_mm > 0)) throw UsageError("--depth-bias: expected a number > 0 (mm)");
  if (!(o.min_depth_share >= 0 && o.min_depth_share <= 1)) throw UsageError("--min-depth-share: expected 0..1");
  if (!(o.min_mask_iou >= 0 && o.min_mask_iou <= 1)) throw UsageError("--min-iou: expected 0..1");
  if (o.every < 1) throw UsageError("--every: expected a number >= 1");
  if (o.max_frames < -1 || o.max_frames == 0) throw UsageError("--max-frames: expected a number >= 1");
  if (o.exact_mode != "auto" && o.exact_mode != "on" && o.exact_mode != "off")
    throw UsageError("--exact: expected auto, on or off");
  if (!(o.exact_min_iou >= 0 && o.exact_min_iou <= 1)) throw std::invalid_argument("exact_min_iou: expected 0..1");
  if (!(o.exact_depth_residual_mm > 0)) throw std::invalid_argument("exact_depth_residual_mm: expected > 0");
  if (o.fix && (o.every != 1 || o.max_frames >= 0))
    throw UsageError("--fix needs the full pass (it rewrites whole files): drop --every / --max-frames");
}

ValidationReport RunValidate(const ValidateOptions& o, ProgressReporter& progress) {
  CheckValidateOptions(o);
  if (!o.report_dir.empty()) CheckFolderWritable(o.report_dir, o.overwrite);
  DetectedKind kind{o.kind, "--kind " + o.kind};
  if (o.kind == "auto") kind = DetectDatasetKind(o.dataset);
  if (o.fix && kind.kind != "bop")
    throw UsageError("--fix: only BOP datasets have derivable files gtforge rewrites (scene_gt_info, models_info, "
                     "test targets); this is " + kind.kind + " (" + kind.because + ")");
  if (kind.kind != "bop" && kind.kind != "sixd") {
    if (!fs::is_directory(o.dataset)) throw std::runtime_error(o.dataset.string() + ": not a folder");
    ValidationReport report = kind.kind == "posed-images" ? RunValidatePosedImages(o, progress)
                              : kind.kind == "fruxel"     ? RunValidateFruxel(o, progress)
                                                          : RunValidateScannet(o, kind.kind, progress);
    report.path = o.dataset.string();
    report.detection = kind.because + (report.detection.empty() ? "" : "; " + report.detection);
    report.settings = {{"every", o.every}, {"max_frames", o.max_frames}};
    WriteReportFiles(o, report, {});
    return report;
  }
  ValidateOptions resolved = o;
  resolved.exact = o.exact_mode == "on" || (o.exact_mode == "auto" && fs::exists(o.dataset / kManifestName));
  if (resolved.exact) resolved.min_mask_iou = std::max(o.min_mask_iou, o.exact_min_iou);
  BopReportPictures pictures;
  ValidationReport report = RunValidateBop(resolved, kind.kind == "sixd" ? DatasetLayout::kSixd : DatasetLayout::kBop,
                                           progress, o.report_dir.empty() ? nullptr : &pictures);
  report.path = o.dataset.string();
  report.detection = kind.because;
  report.exact = resolved.exact;
  report.exact_because = o.exact_mode != "auto" ? "--exact " + o.exact_mode
                         : resolved.exact       ? "auto: the folder holds a gtforge manifest, so its depth and masks are taken "
                                                  "as rendered at the stored poses; --exact off for captured depth"
                                                : "auto: no gtforge manifest";
  report.settings = {{"depth_tolerance_mm", o.depth_tolerance_mm}, {"depth_bias_mm", o.depth_bias_mm},
                     {"min_depth_share", o.min_depth_share}, {"min_iou", resolved.min_mask_iou},
                     {"exact", resolved.exact}, {"exact_depth_residual_mm", o.exact_depth_residual_mm},
                     {"every", o.every}, {"max_frames", o.max_frames}, {"fix", o.fix}};
  WriteReportFiles(o, report, pictures);
  return report;
}

}  // namespace gtforge
