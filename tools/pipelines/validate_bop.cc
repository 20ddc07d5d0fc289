// validate, BOP: the whole pass (files, models, frames in parallel), test_targets_bop19.json
// against scene_gt_info, and --fix.
#include <algorithm>
#include <set>
#include <tuple>

#include "annotate/test_targets.h"
#include "formats/atomic_file.h"
#include "formats/bop_io.h"
#include "formats/dataset_paths.h"
#include "libdata/parallel.h"
#include "tools/pipelines/validate_bop.h"

namespace gtforge {

namespace fs = std::filesystem;

namespace {

using GtInfoByFrame = std::map<std::pair<size_t, int>, std::vector<GtInfo>>;  // (scene index, im_id)

// The split test_targets_bop19.json refers to: "test" when present, else the only / first split.
std::string TargetSplit(const BopOnDisk& d) {
  if (std::find(d.splits.begin(), d.splits.end(), "test") != d.splits.end()) return "test";
  return d.splits.empty() ? "" : d.splits.front();
}

// The gt_info of a frame: recomputed when available, else the stored one.
const std::vector<GtInfo>* FrameGtInfo(const BopOnDisk& d, const GtInfoByFrame& recomputed, size_t scene, int im,
                                       bool prefer_recomputed) {
  if (prefer_recomputed) {
    auto it = recomputed.find({scene, im});
    if (it != recomputed.end()) return &it->second;
  }
  const BopSceneOnDisk& s = d.scenes[scene];
  if (!s.gt_info) return nullptr;
  auto it = s.gt_info->find(im);
  return it == s.gt_info->end() || it->second.size() != s.gt.at(im).size() ? nullptr : &it->second;
}

// Expected targets of the images that `listed` names (all images of the split when empty).
std::vector<TestTarget> ExpectedTargets(const BopOnDisk& d, const GtInfoByFrame& recomputed,
                                        const std::set<std::pair<int, int>>& listed, bool prefer_recomputed) {
  std::vector<TestTarget> out;
  const std::string split = TargetSplit(d);
  for (size_t i = 0; i < d.scenes.size(); ++i) {
    const BopSceneOnDisk& s = d.scenes[i];
    if (s.split != split) continue;
    for (const auto& [im, gt] : s.gt) {
      if (!listed.empty() && !listed.count({s.scene_id, im})) continue;
      const std::vector<GtInfo>* info = FrameGtInfo(d, recomputed, i, im, prefer_recomputed);
      if (!info) continue;
      for (const TestTarget& t : TestTargetsOfImage(s.scene_id, im, gt, *info)) out.push_back(t);
    }
  }
  return out;
}

void CheckTestTargets(const BopOnDisk& d, const GtInfoByFrame& recomputed, FindingSink& sink) {
  const std::string file = RelPath(d, DatasetPaths(d.root, d.layout).TestTargetsPath());
  if (!d.has_test_targets_file) {
    sink.Items("test_targets");
    sink.Add(MakeFinding("test_targets", file, "missing (BOP19 test sets list their targets there)", Severity::kWarning));
    return;
  }
  if (!d.test_targets) return;  // a schema finding
  std::set<std::pair<int, int>> listed;
  std::map<std::tuple<int, int, int>, int> stored;
  for (const TestTarget& t : *d.test_targets) {
    listed.insert({t.scene_id, t.im_id});
    sink.Items("test_targets");
    if (!stored.emplace(std::make_tuple(t.scene_id, t.im_id, t.obj_id), t.inst_count).second) {
      Finding f = MakeFinding("test_targets", file, "scene_id/im_id/obj_id listed twice");
      f.scene_id = t.scene_id, f.im_id = t.im_id, f.obj_id = t.obj_id;
      sink.Add(std::move(f));
    }
  }
  std::set<std::pair<int, int>> images;
  for (const BopSceneOnDisk& s : d.scenes)
    if (s.split == TargetSplit(d))
      for (const auto& [im, gt] : s.gt) images.insert({s.scene_id, im});
  std::map<std::tuple<int, int, int>, int> expected;
  for (const TestTarget& t : ExpectedTargets(d, recomputed, listed, /*prefer_recomputed=*/false))
    expected[{t.scene_id, t.im_id, t.obj_id}] = t.inst_count;
  for (const auto& [key, count] : stored) {
    const auto [scene, im, obj] = key;
    Finding f = MakeFinding("test_targets", file, "");
    f.scene_id = scene, f.im_id = im, f.obj_id = obj;
    if (!images.count({scene, im})) {
      f.message = "no such image in " + TargetSplit(d) + "/ (scene_gt.json)";
    } else {
      auto e = expected.find(key);
      const int want = e == expected.end() ? 0 : e->second;
      if (want == count) continue;
      f.message = "inst_count " + std::to_string(count) + ", scene_gt_info has " + std::to_string(want) +
                  " instance(s) with visib_fract >= 0.1";
      f.numbers = {{"inst_count", count}, {"expected", want}};
    }
    sink.Add(std::move(f));
  }
  for (const auto& [key, count] : expected) {
    if (stored.count(key)) continue;
    const auto [scene, im, obj] = key;
    Finding f = MakeFinding("test_targets", file, "missing target: " + std::to_string(count) +
                                                      " instance(s) with visib_fract >= 0.1 in scene_gt_info");
    f.scene_id = scene, f.im_id = im, f.obj_id = obj;
    sink.Add(std::move(f));
  }
}

// Writes `path` through `write`, keeping the old file as path.bak; marks the findings on it fixed.
template <typename Write>
void Rewrite(const BopOnDisk& d, const fs::path& path, Write&& write, ValidationReport& report) {
  if (fs::exists(path)) WriteFileAtomic(path.string() + ".bak", ReadFileBytes(path));
  write();
  const std::string rel = RelPath(d, path);
  report.fixed_files.push_back(rel);
  for (Finding& f : report.sink.mutable_findings())
    if (f.file == rel && f.severity == Severity::kError) f.fixed = true;
}

bool HasErrorsOn(const ValidationReport& report, const std::string& rel, const std::string& check = "") {
  for (const Finding& f : report.sink.findings())
    if (f.file == rel && f.severity == Severity::kError && (check.empty() || f.check == check)) return true;
  return false;
}

void Fix(const BopOnDisk& d, const BopModels& models, const GtInfoByFrame& recomputed, ValidationReport& report,
         ProgressReporter& progress) {
  const DatasetPaths paths(d.root, d.layout);
  for (size_t i = 0; i < d.scenes.size(); ++i) {
    const BopSceneOnDisk& s = d.scenes[i];
    const fs::path path = paths.SceneGtInfoPath(s.dir);
    if (!s.gt_readable || (fs::exists(path) && !HasErrorsOn(report, RelPath(d, path)))) continue;
    const bool pose_problems = std::any_of(report.sink.findings().begin(), report.sink.findings().end(), [&](const Finding& f) {
      return (f.check == "pose_mask" || f.check == "pose_depth") && f.scene_id == s.scene_id &&
             f.file.rfind(s.split + "/", 0) == 0;
    });
    if (pose_problems) {  // recomputing from a wrong pose would bake it into scene_gt_info
      progress.Note("--fix: " + RelPath(d, path) + " not rewritten: the scene has pose problems (see pose_mask / pose_depth)");
      continue;
    }
    std::map<int, std::vector<GtInfo>> info;
    for (const auto& [im, gt] : s.gt) {
      auto it = recomputed.find({i, im});
      if (it == recomputed.end()) break;
      info[im] = it->second;
    }
    if (info.size() != s.gt.size()) {
      progress.Note("--fix: " + RelPath(d, path) + " not rewritten: some frames lack the masks or depth it is computed from");
      continue;
    }
    Rewrite(d, path, [&] { WriteSceneGtInfo(path, info); }, report);
  }
  const fs::path info_path = paths.ModelsInfoPath();
  if (HasErrorsOn(report, RelPath(d, info_path), "models_info") || (!fs::exists(info_path) && !models.recomputed.empty())) {
    std::map<int, ModelInfo> infos = models.recomputed;
    if (d.models_info)
      for (auto& [obj, m] : infos) {
        auto old = d.models_info->find(obj);
        if (old == d.models_info->end()) continue;
        m.symmetries_discrete = old->second.symmetries_discrete;  // symmetries are not derivable
        m.symmetries_continuous = old->second.symmetries_continuous;
      }
    Rewrite(d, info_path, [&] { WriteModelsInfo(info_path, infos); }, report);
  }
  const fs::path targets_path = paths.TestTargetsPath();
  if (HasErrorsOn(report, RelPath(d, targets_path), "test_targets") || !d.has_test_targets_file) {
    std::set<std::pair<int, int>> listed;
    if (d.test_targets)
      for (const TestTarget& t : *d.test_targets) listed.insert({t.scene_id, t.im_id});
    const std::vector<TestTarget> targets = ExpectedTargets(d, recomputed, listed, /*prefer_recomputed=*/true);
    Rewrite(d, targets_path, [&] { WriteTestTargets(targets_path, targets); }, report);
    for (Finding& f : report.sink.mutable_findings())
      if (f.check == "test_targets" && f.file == RelPath(d, targets_path)) f.fixed = true;
  }
}

}  // namespace

ValidationReport RunValidateBop(const ValidateOptions& o, DatasetLayout layout, ProgressReporter& progress,
                                BopReportPictures* pictures) {
  ValidationReport report;
  report.kind = layout == DatasetLayout::kSixd ? "sixd" : "bop";
  const BopOnDisk d = ReadBopAnnotations(o.dataset, layout, report.sink);
  report.splits = d.splits;
  const BopModels models = CheckBopModels(d, report.sink, o.threads);
  std::vector<BopFrameRef> all;
  for (size_t i = 0; i < d.scenes.size(); ++i)
    for (const auto& [im, gt] : d.scenes[i].gt) all.push_back({i, im});
  std::vector<BopFrameRef> frames;
  for (size_t k = 0; k < all.size(); k += static_cast<size_t>(o.every))
    if (o.max_frames < 0 || static_cast<int>(frames.size()) < o.max_frames) frames.push_back(all[k]);
  report.frames_total = static_cast<int>(all.size());
  report.frames_checked = static_cast<int>(frames.size());
  std::vector<FrameOutcome> outcomes(frames.size());
  {
    ProgressTask task(progress, "validate", static_cast<long long>(frames.size()));
    ParallelFor(static_cast<int>(frames.size()), o.threads, [&](int i) {
      outcomes[i] = CheckBopFrame(d, models, frames[i], o, 1);
      task.Advance();
    });
  }
  GtInfoByFrame recomputed;
  std::vector<std::pair<double, size_t>> worst;
  for (size_t i = 0; i < frames.size(); ++i) {
    if (outcomes[i].gt_info) recomputed[{frames[i].scene, frames[i].im_id}] = std::move(*outcomes[i].gt_info);
    if (outcomes[i].badness > 0) worst.push_back({-outcomes[i].badness, i});
    report.sink.Merge(std::move(outcomes[i].sink));
  }
  if (layout == DatasetLayout::kBop) CheckTestTargets(d, recomputed, report.sink);
  if (o.fix) Fix(d, models, recomputed, report, progress);
  if (pictures) {
    std::stable_sort(worst.begin(), worst.end());
    for (size_t k = 0; k < worst.size() && static_cast<int>(k) < o.html_frames; ++k) {
      const BopFrameRef& f = frames[worst[k].second];
      BopFramePicture p;
      p.scene_id = d.scenes[f.scene].scene_id;
      p.split = d.scenes[f.scene].split;
      p.im_id = f.im_id;
      p.badness = -worst[k].first;
      p.pictures = DrawBopFrame(d, models, f, o, o.threads);
      pictures->push_back(std::move(p));
    }
  }
  return report;
}

}  // namespace gtforge
