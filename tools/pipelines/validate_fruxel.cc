// validate, fruxel volumes (DESIGN.md §3.2): the scene output of `gtforge fruxel` in a BOP dataset
// ({split}/{scene}/scene_fruxel.json + fruxel/{im_id:06d}.npy|npz): scene_fruxel.json, one volume
// per frame, each checked by validate_fruxel_volume.cc; the Z-GAN layout in validate_fruxel_zgan.cc.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <set>

#include "formats/bop_io.h"
#include "formats/dataset_paths.h"
#include "formats/json_reader.h"
#include "libdata/parallel.h"
#include "tools/pipelines/validate_fruxel.h"

namespace gtforge {

namespace fs = std::filesystem;

namespace {

std::string Fmt(const char* fmt, double a, double b = 0, double c = 0) {
  char buf[300];
  std::snprintf(buf, sizeof buf, fmt, a, b, c);
  return buf;
}

const std::vector<std::string> kFruxelKeys = {"z_near", "z_far",  "slices", "slice_thickness", "downsample", "width",
                                              "height", "labels", "rule",   "samples",         "z_test",     "dtype",
                                              "shape",  "layout", "files"};


// Reads scene_fruxel.json and the scene's BOP files; false when the scene cannot be checked.
bool ReadScene(const fs::path& root, FruxelScene& s, FindingSink& sink) {
  const std::string file = (fs::path(s.rel) / "scene_fruxel.json").generic_string();
  sink.Items("schema");
  try {
    const nlohmann::json j = ParseJsonFile(s.dir / "scene_fruxel.json");
    const JsonRef r(j, file);
    r.ExpectObject();
    for (const auto& [k, v] : j.items())
      if (std::find(kFruxelKeys.begin(), kFruxelKeys.end(), k) == kFruxelKeys.end())
        sink.Add(MakeFinding("schema", file, "unknown key \"" + k + "\" (" + UnknownKeyMessage(k, kFruxelKeys) + ")",
                             Severity::kWarning));
    s.grid.z_near = r["z_near"].Number();
    s.grid.z_far = r["z_far"].Number();
    s.grid.slices = r["slices"].IntIn(1, 65535);
    s.grid.downsample = r["downsample"].IntIn(1, 1 << 16);
    s.labels = r["labels"].String();
    if (s.labels != "occupancy" && s.labels != "instance" && s.labels != "class" && s.labels != "fraction")
      r["labels"].Fail("expected occupancy, instance, class or fraction");
    s.dtype = r["dtype"].String();
    const bool wide = s.labels == "instance" || s.labels == "class";
    if (s.dtype != (wide ? "<u2" : "|u1")) r["dtype"].Fail(std::string("expected \"") + (wide ? "<u2" : "|u1") + "\" for " + s.labels + " labels");
    const int W = r["width"].IntIn(1, 1 << 16), H = r["height"].IntIn(1, 1 << 16);
    if (!(s.grid.z_near > 0 && s.grid.z_near < s.grid.z_far && std::isfinite(s.grid.z_far)))
      r["z_far"].Fail(Fmt("expected 0 < z_near < z_far, got z_near %g, z_far %g", s.grid.z_near, s.grid.z_far));
    if (std::abs(r["slice_thickness"].Number() - s.grid.slice_thickness()) > 1e-9)
      r["slice_thickness"].Fail(Fmt("expected (z_far - z_near) / slices = %.9g", s.grid.slice_thickness()));
    const std::vector<int> shape = r["shape"].Ints(3);
    if (shape != std::vector<int>{H, W, s.grid.slices}) r["shape"].Fail("expected [height, width, slices]");
    const BopCamera cam = ReadBopCamera(root / "camera.json");
    s.image_width = cam.camera.width, s.image_height = cam.camera.height;
    if (W * s.grid.downsample != s.image_width || H * s.grid.downsample != s.image_height)
      r["width"].Fail("width x height times downsample is not camera.json's image size " + std::to_string(s.image_width) +
                      "x" + std::to_string(s.image_height));
  } catch (const std::exception& e) {
    sink.Add(MakeFinding("schema", file, e.what()));
    return false;
  }
  const DatasetPaths paths(root, DatasetLayout::kBop);
  try {
    s.cameras = ReadSceneCamera(paths.SceneCameraPath(s.dir));
    s.gt = ReadSceneGt(paths.SceneGtPath(s.dir));
  } catch (const std::exception& e) {
    sink.Add(MakeFinding("layout", (fs::path(s.rel) / "scene_gt.json").generic_string(),
                         std::string(e.what()) + " (validate the BOP dataset itself: --kind bop)"));
    return false;
  }
  return true;
}

}  // namespace

// The labels of a 3-D '|u1' / '<u2' array, or a dtype_shape finding.
std::optional<std::vector<uint16_t>> FruxelLabelsOf(const NpyArray& a, const std::string& file,
                                                    const std::vector<size_t>& shape, const std::string& dtype,
                                                    FindingSink& sink) {
  sink.Items("dtype_shape");
  const std::string descr = NpyDescr(a.dtype);
  if (a.shape != shape || (!dtype.empty() && descr != dtype) || (a.dtype != NpyDtype::kU1 && a.dtype != NpyDtype::kU2)) {
    std::string got = "(", want = "(";
    for (size_t i = 0; i < a.shape.size(); ++i) got += (i ? ", " : "") + std::to_string(a.shape[i]);
    for (size_t i = 0; i < shape.size(); ++i) want += (i ? ", " : "") + std::to_string(shape[i]);
    sink.Add(MakeFinding("dtype_shape", file, "'" + descr + "' of shape " + got + "), expected '" +
                                                  (dtype.empty() ? "|u1" : dtype) + "' of shape " + want + ")"));
    return std::nullopt;
  }
  std::vector<uint16_t> l(a.size());
  for (size_t c = 0; c < l.size(); ++c)
    l[c] = a.dtype == NpyDtype::kU1 ? static_cast<uint8_t>(a.data[c])
                                    : static_cast<uint16_t>(static_cast<uint8_t>(a.data[2 * c]) |
                                                            (static_cast<uint8_t>(a.data[2 * c + 1]) << 8));
  return l;
}

ValidationReport RunValidateFruxel(const ValidateOptions& o, ProgressReporter& progress) {
  ValidationReport report;
  report.kind = "fruxel";
  report.unit = "volume";
  if (fs::is_directory(o.dataset / "FruxelModels")) {
    CheckZganLayout(o.dataset, o, report, progress);
    report.detection = "Z-GAN layout";
    return report;
  }
  std::vector<FruxelScene> scenes;
  std::error_code ec;
  std::vector<std::string> orphans;  // fruxel/ folders without their scene_fruxel.json
  for (auto it = fs::recursive_directory_iterator(o.dataset, ec); it != fs::recursive_directory_iterator(); ++it) {
    if (it.depth() > 2) it.disable_recursion_pending();
    if (it->path().filename() == "scene_fruxel.json") {
      FruxelScene s;
      s.dir = it->path().parent_path();
      s.rel = s.dir.lexically_relative(o.dataset).generic_string();
      scenes.push_back(std::move(s));
    } else if (it->path().filename() == "fruxel" && it->is_directory() &&
               !fs::exists(it->path().parent_path() / "scene_fruxel.json")) {
      orphans.push_back(it->path().lexically_relative(o.dataset).generic_string());
    }
  }
  std::sort(scenes.begin(), scenes.end(), [](const FruxelScene& a, const FruxelScene& b) { return a.rel < b.rel; });
  if (scenes.empty())
    throw std::runtime_error(o.dataset.string() + ": no {split}/{scene}/scene_fruxel.json and no FruxelModels/: not fruxel volumes");
  report.sink.Items("layout", static_cast<long long>(scenes.size() + orphans.size()));
  for (const std::string& dir : orphans)
    report.sink.Add(MakeFinding("layout", dir, "fruxel volumes without scene_fruxel.json beside them (their grid is unknown)"));
  std::vector<VolumeJob> all;
  for (size_t i = 0; i < scenes.size(); ++i) {
    FruxelScene& s = scenes[i];
    if (!ReadScene(o.dataset, s, report.sink)) continue;
    std::set<std::string> expected;
    for (const auto& [im, poses] : s.gt) {
      report.sink.Items("ids");
      const std::string stem = PadId(im, 6);
      fs::path file = s.dir / "fruxel" / (stem + ".npy");
      if (!fs::exists(file)) file = s.dir / "fruxel" / (stem + ".npz");
      expected.insert(file.filename().string());
      if (!fs::exists(file)) {
        Finding f = MakeFinding("ids", (fs::path(s.rel) / "fruxel" / (stem + ".npy")).generic_string(),
                                "missing (scene_gt.json has im " + std::to_string(im) + ")");
        f.im_id = im;
        report.sink.Add(std::move(f));
        continue;
      }
      all.push_back({i, im, file});
    }
    for (const auto& e : fs::directory_iterator(s.dir / "fruxel", ec))
      if (!expected.count(e.path().filename().string()))
        report.sink.Add(MakeFinding("ids", (fs::path(s.rel) / "fruxel" / e.path().filename()).generic_string(),
                                    "no frame of scene_gt.json has this name", Severity::kWarning));
  }
  std::vector<VolumeJob> jobs;
  for (size_t k = 0; k < all.size(); k += static_cast<size_t>(o.every))
    if (o.max_frames < 0 || static_cast<int>(jobs.size()) < o.max_frames) jobs.push_back(all[k]);
  report.frames_total = static_cast<int>(all.size());
  report.frames_checked = static_cast<int>(jobs.size());
  std::vector<FindingSink> sinks(jobs.size());
  std::vector<long long> disagree(jobs.size(), 0);
  {
    ProgressTask task(progress, "validate fruxel", static_cast<long long>(jobs.size()));
    ParallelFor(static_cast<int>(jobs.size()), o.threads, [&](int i) {
      disagree[i] = CheckFruxelVolume(scenes[jobs[i].scene], jobs[i], sinks[i], nullptr);
      task.Advance();
    });
    task.Finish();
  }
  for (FindingSink& s : sinks) report.sink.Merge(std::move(s));
  if (!o.report_dir.empty()) {  // the worst volumes pictured, drawn again
    std::vector<size_t> order;
    for (size_t i = 0; i < jobs.size(); ++i)
      if (disagree[i] > 0) order.push_back(i);
    std::stable_sort(order.begin(), order.end(), [&](size_t a, size_t b) { return disagree[a] > disagree[b]; });
    for (size_t k = 0; k < order.size() && static_cast<int>(k) < o.html_frames; ++k) {
      FindingSink scratch;
      Image8 map;
      CheckFruxelVolume(scenes[jobs[order[k]].scene], jobs[order[k]], scratch, &map);
      report.figures.push_back(FruxelVolumeFigure(scenes[jobs[order[k]].scene], jobs[order[k]], std::move(map)));
    }
  }
  report.detection = std::to_string(scenes.size()) + " scene(s) with scene_fruxel.json";
  return report;
}

}  // namespace gtforge
