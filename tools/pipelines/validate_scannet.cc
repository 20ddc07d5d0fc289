// validate, ScanNet exports (DESIGN.md §3.3): the VoteNet and mmdet3d npy layouts of `scannet
// export` (and its --layout both folder, checked against each other), scene by scene in parallel
// (validate_scannet_scene.cc).
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <map>
#include <set>

#include "libdata/parallel.h"
#include "libdata/scannet_boxes.h"
#include "tools/pipelines/validate_kinds.h"
#include "tools/pipelines/validate_scannet.h"

namespace gtforge {

namespace fs = std::filesystem;

namespace {

std::string Fmt(const char* fmt, double a, double b = 0, double c = 0) {
  char buf[300];
  std::snprintf(buf, sizeof buf, fmt, a, b, c);
  return buf;
}

// Scene names of a layout folder, and a warning for each .npy that fits no scene file name.
std::vector<std::string> Scenes(const fs::path& dir, const Layout& layout, FindingSink& sink) {
  std::set<std::string> scenes;
  std::error_code ec;
  std::vector<fs::path> entries;
  for (const auto& e : fs::directory_iterator(dir, ec)) entries.push_back(e.path());
  std::sort(entries.begin(), entries.end());
  const std::vector<std::string>& own = layout.mmdet3d ? kMmdet3dFiles : kVotenetFiles;
  for (const fs::path& p : entries) {
    const std::string name = p.filename().string();
    if (p.extension() != ".npy") continue;
    auto suffix = std::find_if(kScannetSuffixes.begin(), kScannetSuffixes.end(), [&](const std::string& s) {
      return name.size() > s.size() && name.compare(name.size() - s.size(), s.size(), s) == 0;
    });
    const std::string rel = (layout.sub / name).generic_string();
    if (suffix == kScannetSuffixes.end()) {
      sink.Add(MakeFinding("layout", rel, "not a file of the export layout (ignored)", Severity::kWarning));
      continue;
    }
    if (std::find(own.begin(), own.end(), *suffix) == own.end()) {
      sink.Add(MakeFinding("layout", rel, std::string("belongs to the ") + (layout.mmdet3d ? "VoteNet" : "mmdet3d") +
                                              " layout, not this one (ignored)", Severity::kWarning));
      continue;
    }
    scenes.insert(name.substr(0, name.size() - suffix->size()));
  }
  return {scenes.begin(), scenes.end()};
}

// --layout both: votenet's points are mmdet3d's aligned by its axis_align_matrix, same labels.
void CrossCheck(const std::string& scene, const SceneFiles& vn, const SceneFiles& mm, FindingSink& sink) {
  if (!vn.vert || !mm.vert || !mm.align) return;
  sink.Items("counts");
  const std::string file = "votenet/" + scene + "_vert.npy";
  if (vn.vert->size() != mm.vert->size()) {
    sink.Add(MakeFinding("counts", file, "vertex count differs from mmdet3d/" + scene + "_vert.npy"));
    return;
  }
  sink.Items("axis_align");
  double worst = 0;
  std::array<double, 16> a{};
  for (int k = 0; k < 16; ++k) a[k] = (*mm.align)(k / 4, k % 4);
  for (size_t i = 0; i < vn.vert->size() / 6; ++i) {
    const float* m = &(*mm.vert)[i * 6];
    const auto p = ScannetAlignPoint(a, m[0], m[1], m[2]);
    for (int c = 0; c < 3; ++c) worst = std::max(worst, std::abs(static_cast<double>((*vn.vert)[i * 6 + c]) - p[c]));
  }
  if (worst > kBoxTolerance)
    sink.Add(MakeFinding("axis_align", file,
                         "differs from mmdet3d/" + scene + "_vert.npy aligned by its axis_align_matrix by up to " +
                             Fmt("%.4g m", worst)));
}

}  // namespace

ValidationReport RunValidateScannet(const ValidateOptions& o, const std::string& kind, ProgressReporter& progress) {
  ValidationReport report;
  report.kind = kind;
  report.unit = "scene";
  std::vector<Layout> layouts;
  const bool both = fs::is_directory(o.dataset / "votenet") && fs::is_directory(o.dataset / "mmdet3d");
  if (both) layouts = {{"votenet", false}, {"mmdet3d", true}};
  else layouts = {{"", kind == "scannet-mmdet3d"}};
  std::vector<std::pair<size_t, std::string>> jobs;  // (layout, scene)
  for (size_t l = 0; l < layouts.size(); ++l)
    for (const std::string& s : Scenes(o.dataset / layouts[l].sub, layouts[l], report.sink)) jobs.push_back({l, s});
  if (jobs.empty())
    throw std::runtime_error(o.dataset.string() + ": no {scene}_vert.npy / _bbox.npy files: not a `scannet export` folder");
  std::vector<FindingSink> sinks(jobs.size());
  std::vector<SceneFiles> files(jobs.size());
  {
    ProgressTask task(progress, "validate " + kind, static_cast<long long>(jobs.size()));
    ParallelFor(static_cast<int>(jobs.size()), o.threads, [&](int i) {
      files[i] = CheckScannetScene(o.dataset, layouts[jobs[i].first], jobs[i].second, sinks[i]);
      task.Advance();
    });
    task.Finish();
  }
  std::map<std::string, std::map<size_t, size_t>> by_scene;  // scene -> layout -> job
  for (size_t i = 0; i < jobs.size(); ++i) {
    report.sink.Merge(std::move(sinks[i]));
    by_scene[jobs[i].second][jobs[i].first] = i;
  }
  if (both)
    for (const auto& [scene, at] : by_scene)
      if (at.size() == 2) CrossCheck(scene, files[at.at(0)], files[at.at(1)], report.sink);
  report.frames_total = report.frames_checked = static_cast<int>(by_scene.size());
  if (both) report.detection = "votenet/ and mmdet3d/ (scannet export --layout both): both checked, and against each other";
  return report;
}

}  // namespace gtforge
