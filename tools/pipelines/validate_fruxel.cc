// validate, fruxel volumes (DESIGN.md §3.2): the scene output of `gtforge fruxel` in a BOP dataset
// ({split}/{scene}/scene_fruxel.json + fruxel/{im_id:06d}.npy|npz), checked against the grid it
// states and the frame's masks and depth; and the Z-GAN layout (FruxelModels/ + ColorImages/).
//
// Silhouette and front depth compare only columns whose image block, widened by one pixel, lies
// wholly inside or wholly outside the masks (so sampling conventions at outlines do not count):
// inside the union of `mask` (all annotated objects, occluded parts included) with its visible
// depth in [z_near, z_far) a column must be occupied; outside every mask it must be empty; and
// inside the union of `mask_visib` the frontmost occupied slice's centre must lie within one
// slice of the stored depth range of the block.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <regex>
#include <set>

#include "formats/bop_io.h"
#include "formats/dataset_paths.h"
#include "formats/image_check.h"
#include "formats/image_io.h"
#include "formats/json_reader.h"
#include "formats/npy.h"
#include "formats/npz.h"
#include "libdata/bop_checks.h"
#include "libdata/fruxel_convert.h"
#include "libdata/parallel.h"
#include "tools/pipelines/validate_kinds.h"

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

struct FruxelScene {
  fs::path dir;
  std::string rel;
  FruxelGrid grid;            // camera K per frame set in the job
  std::string labels = "occupancy", dtype = "|u1";
  std::map<int, FrameCamera> cameras;
  std::map<int, std::vector<GtPose>> gt;
  int image_width = 0, image_height = 0;
};

struct VolumeJob {
  size_t scene = 0;
  int im_id = 0;
  fs::path file;
};

// The labels of a 3-D '|u1' / '<u2' array, or a dtype_shape finding.
std::optional<std::vector<uint16_t>> Labels(const NpyArray& a, const std::string& file, const std::vector<size_t>& shape,
                                            const std::string& dtype, FindingSink& sink) {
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

// Union of the frame's masks of one folder ("mask" / "mask_visib"), 0/1, and the gt of each pixel
// (-1 none); nullopt when a mask is missing or unreadable.
std::optional<Image8> MaskUnion(const FruxelScene& s, int im, bool visib, int W, int H, ImageI* owner) {
  const DatasetPaths paths(fs::path(), DatasetLayout::kBop);
  Image8 u(W, H, 1, 0);
  if (owner) *owner = ImageI(W, H, 1, -1);
  for (size_t g = 0; g < s.gt.at(im).size(); ++g) {
    const fs::path p = visib ? paths.MaskVisibPath(s.dir, im, static_cast<int>(g)) : paths.MaskPath(s.dir, im, static_cast<int>(g));
    if (!fs::exists(p)) return std::nullopt;
    Image8 m;
    try {
      m = MaskToBinary(ReadPng8(p));
    } catch (const std::exception&) {
      return std::nullopt;
    }
    if (m.width != W || m.height != H || m.channels != 1) return std::nullopt;
    for (size_t i = 0; i < m.data.size(); ++i)
      if (m.data[i]) u.data[i] = 1, owner ? (owner->data[i] = static_cast<int>(g)) : 0;
  }
  return u;
}

struct Region {
  int all_in = 1, any_in = 0, owner = -2;  // owner: the one gt of mask_visib over the region (-1 mixed)
  double dmin = INFINITY, dmax = 0;
};

// Column colours of the report's map (legend in kMapLegend).
const uint8_t kAgreeEmpty[3] = {40, 40, 40}, kAgreeFull[3] = {60, 170, 60}, kLooseEmpty[3] = {90, 90, 90},
              kLooseFull[3] = {30, 100, 30}, kShouldFill[3] = {230, 30, 30}, kShouldEmpty[3] = {40, 90, 240},
              kLabelOff[3] = {230, 0, 230}, kDepthOff[3] = {250, 210, 0};
const char* kMapLegend =
    "Left: the volume's columns (scaled to the image): green occupied inside the masks, dark grey empty outside, dimmer "
    "where the column is not clear-cut; red empty inside the masks, blue occupied outside every mask, magenta front "
    "label not the visible GT's, yellow front slice more than one slice from the stored depth. Right: the stored RGB.";

// Checks one volume; returns how many columns disagree (0 = clean). With `map`, draws the columns.
long long CheckVolume(const FruxelScene& s, const VolumeJob& job, FindingSink& sink, Image8* map) {
  const std::string file = (fs::path(s.rel) / job.file.lexically_relative(s.dir)).generic_string();
  FruxelGrid g = s.grid;
  const auto cam = s.cameras.find(job.im_id);
  if (cam == s.cameras.end()) return 0;  // ids
  g.camera = PinholeCamera::FromK(cam->second.K, s.image_width, s.image_height);
  NpyArray a;
  try {
    a = ReadNpyOrNpz(job.file, job.file.extension() == ".npz" ? "fruxel" : "");
  } catch (const std::exception& e) {
    sink.Items("dtype_shape");
    sink.Add(MakeFinding("dtype_shape", file, e.what()));
    return 0;
  }
  const auto labels = Labels(a, file, {static_cast<size_t>(g.height()), static_cast<size_t>(g.width()),
                                       static_cast<size_t>(g.slices)}, s.dtype, sink);
  if (!labels) return 0;
  FruxelVolume v{g, FruxelLabels::kOccupancy, *labels};
  const std::vector<GtPose>& gt = s.gt.at(job.im_id);
  std::set<int> allowed;
  if (s.labels == "occupancy") allowed = {0, 1};
  if (s.labels == "instance") for (size_t k = 0; k <= gt.size(); ++k) allowed.insert(static_cast<int>(k));
  if (s.labels == "class") { allowed.insert(0); for (const GtPose& p : gt) allowed.insert(p.obj_id); }
  sink.Items("values");
  if (!allowed.empty()) {
    std::map<int, long long> bad;
    for (uint16_t l : v.labels) if (!allowed.count(l)) ++bad[l];
    if (!bad.empty()) {
      Finding f = MakeFinding("values", file, std::to_string(bad.begin()->second) + " cell(s) hold " +
                                                  std::to_string(bad.begin()->first) + ", not a " + s.labels + " label of this frame" +
                                                  (s.labels == "occupancy" ? " (expected 0/1)" : ""));
      f.im_id = job.im_id;
      sink.Add(std::move(f));
      return 0;
    }
  }
  // Masks and depth of the frame.
  const int W = s.image_width, H = s.image_height;
  ImageI owner;
  const std::optional<Image8> visib = MaskUnion(s, job.im_id, true, W, H, &owner);
  std::optional<Image8> full = MaskUnion(s, job.im_id, false, W, H, nullptr);
  if (!full) full = visib;
  if (!full) return 0;  // no masks: nothing to compare with (said by the BOP check)
  std::optional<Image16> depth;
  const fs::path depth_path = DatasetPaths(fs::path(), DatasetLayout::kBop).DepthPath(s.dir, job.im_id);
  try {
    if (fs::exists(depth_path)) depth = ReadPng16(depth_path);
    if (depth && (depth->width != W || depth->height != H)) depth.reset();
  } catch (const std::exception&) {
    depth.reset();
  }
  const ImageI front = FruxelFrontLabel(v);
  const ImageF front_depth = FruxelDepth(v);
  const int f = g.downsample;
  long long should_fill = 0, should_empty = 0, depth_off = 0, label_off = 0, compared = 0, depth_compared = 0;
  double worst_slices = 0;
  if (map) *map = Image8(W, H, 3, 0);
  auto paint = [&](int i, int j, const uint8_t* rgb) {
    if (!map) return;
    for (int y = f * j; y < f * j + f; ++y)
      for (int x = f * i; x < f * i + f; ++x)
        for (int c = 0; c < 3; ++c) map->at(x, y, c) = rgb[c];
  };
  for (int j = 0; j < g.height(); ++j)
    for (int i = 0; i < g.width(); ++i) {
      Region r;
      for (int y = std::max(0, f * j - 1); y <= std::min(H - 1, f * j + f); ++y)
        for (int x = std::max(0, f * i - 1); x <= std::min(W - 1, f * i + f); ++x) {
          const bool in = full->at(x, y) != 0;
          r.all_in &= in;
          r.any_in |= in;
          const int o = visib ? owner.at(x, y) : -1;
          r.owner = r.owner == -2 ? o : r.owner == o ? o : -1;
          if (depth) {
            const double d = depth->at(x, y) * cam->second.depth_scale / 1000.0;
            if (d > 0) r.dmin = std::min(r.dmin, d), r.dmax = std::max(r.dmax, d);
          }
        }
      const bool occupied = front.at(i, j) != 0;
      const bool in_range = depth ? r.dmin >= g.z_near && r.dmax < g.z_far : true;
      const bool clear = !r.any_in || (r.all_in && in_range);
      compared += clear;
      paint(i, j, occupied ? (clear ? kAgreeFull : kLooseFull) : (clear ? kAgreeEmpty : kLooseEmpty));
      if (!r.any_in && occupied) ++should_empty, paint(i, j, kShouldEmpty);
      if (r.all_in && in_range && r.owner >= 0 && !occupied) ++should_fill, paint(i, j, kShouldFill);
      if (!occupied || r.owner < 0) continue;
      if ((s.labels == "instance" && front.at(i, j) != r.owner + 1) ||
          (s.labels == "class" && front.at(i, j) != gt[static_cast<size_t>(r.owner)].obj_id))
        ++label_off, paint(i, j, kLabelOff);
      if (!depth || !in_range) continue;
      ++depth_compared;
      const double z = front_depth.at(i, j), s_z = g.slice_thickness();
      const double off = std::max({0.0, r.dmin - s_z - z, z - r.dmax - s_z}) / s_z;
      worst_slices = std::max(worst_slices, off);
      if (off > 0) ++depth_off, paint(i, j, kDepthOff);
    }
  sink.Items("silhouette");
  sink.Observe("silhouette", static_cast<double>(should_fill + should_empty + label_off),
               std::to_string(should_fill + should_empty + label_off) + " column(s) disagree at " + file);
  if (should_fill + should_empty + label_off > 0) {
    Finding fnd = MakeFinding("silhouette", file,
                              std::to_string(should_fill) + " column(s) empty inside the masks (depth within the grid), " +
                                  std::to_string(should_empty) + " occupied outside every mask" +
                                  (label_off ? ", " + std::to_string(label_off) + " whose front label is not the visible gt's" : "") +
                                  ", of " + std::to_string(compared) + " clear-cut columns");
    fnd.im_id = job.im_id;
    fnd.numbers = {{"empty_inside", should_fill}, {"occupied_outside", should_empty}, {"front_label_off", label_off},
                   {"compared_columns", compared}};
    sink.Add(std::move(fnd));
  }
  const long long disagree = should_fill + should_empty + label_off + depth_off;
  if (!depth) return disagree;
  sink.Items("front_depth");
  sink.Observe("front_depth", worst_slices, Fmt("%.2f slice(s) beyond the one-slice tolerance", worst_slices) + " at " + file);
  if (depth_off > 0) {
    Finding fnd = MakeFinding("front_depth", file,
                              std::to_string(depth_off) + " of " + std::to_string(depth_compared) +
                                  " column(s) have their frontmost occupied slice more than one slice (" +
                                  Fmt("%.4g m", g.slice_thickness()) + ") from the stored depth");
    fnd.im_id = job.im_id;
    fnd.numbers = {{"columns_off", depth_off}, {"compared_columns", depth_compared}};
    sink.Add(std::move(fnd));
  }
  return disagree;
}

// The report's figure of a volume: its column map beside the stored RGB.
ReportFigure VolumeFigure(const FruxelScene& s, const VolumeJob& job, Image8 map) {
  ReportFigure fig;
  fig.file = (fs::path(s.rel) / job.file.lexically_relative(s.dir)).generic_string();
  fig.title = fig.file;
  fig.legend = kMapLegend;
  fig.images.push_back({"fruxel columns", std::move(map)});
  for (const char* ext : {"png", "jpg"}) {
    const fs::path rgb = DatasetPaths(fs::path(), DatasetLayout::kBop).RgbPath(s.dir, job.im_id, ext);
    if (!fs::exists(rgb)) continue;
    try {
      fig.images.push_back({"stored RGB", ReadPng8(rgb)});
    } catch (const std::exception&) {
      // said by the BOP checks
    }
    break;
  }
  return fig;
}

// Z-GAN: FruxelModels/<name>.npy (|u1 0/1, (H, W, D), one shape) beside ColorImages/<name>.<png|jpg>.
void CheckZgan(const fs::path& root, const ValidateOptions& o, ValidationReport& report, ProgressReporter& progress) {
  std::map<std::string, fs::path> models, images;
  for (const auto& e : fs::directory_iterator(root / "FruxelModels"))
    if (e.path().extension() == ".npy") models[e.path().stem().string()] = e.path();
  if (fs::is_directory(root / "ColorImages"))
    for (const auto& e : fs::directory_iterator(root / "ColorImages"))
      if (e.path().extension() == ".png" || e.path().extension() == ".jpg") images[e.path().stem().string()] = e.path();
  report.sink.Items("layout");
  if (!fs::is_directory(root / "ColorImages")) report.sink.Add(MakeFinding("layout", "ColorImages", "missing"));
  if (models.empty()) report.sink.Add(MakeFinding("layout", "FruxelModels", "no .npy volumes"));
  for (const auto& [name, p] : images)
    if (!models.count(name)) {
      report.sink.Items("ids");
      report.sink.Add(MakeFinding("ids", "ColorImages/" + p.filename().string(), "has no FruxelModels/" + name + ".npy"));
    }
  std::vector<std::pair<std::string, fs::path>> jobs(models.begin(), models.end());
  std::vector<std::pair<std::string, fs::path>> picked;
  for (size_t k = 0; k < jobs.size(); k += static_cast<size_t>(o.every))
    if (o.max_frames < 0 || static_cast<int>(picked.size()) < o.max_frames) picked.push_back(jobs[k]);
  report.frames_total = static_cast<int>(jobs.size());
  report.frames_checked = static_cast<int>(picked.size());
  std::vector<FindingSink> sinks(picked.size());
  std::vector<std::vector<size_t>> shapes(picked.size());
  ProgressTask task(progress, "validate fruxel", static_cast<long long>(picked.size()));
  ParallelFor(static_cast<int>(picked.size()), o.threads, [&](int i) {
    const auto& [name, path] = picked[i];
    FindingSink& sink = sinks[i];
    const std::string file = "FruxelModels/" + path.filename().string();
    sink.Items("dtype_shape");
    try {
      const NpyArray a = ReadNpy(path);
      if (a.dtype != NpyDtype::kU1 || a.shape.size() != 3) {
        sink.Add(MakeFinding("dtype_shape", file, std::string("'") + NpyDescr(a.dtype) + "' of " + std::to_string(a.shape.size()) +
                                                      " dimension(s), expected '|u1' (H, W, D) as Z-GAN's loader reads"));
      } else {
        shapes[i] = a.shape;
        sink.Items("values");
        const long long other = std::count_if(a.data.begin(), a.data.end(), [](char c) { return c != 0 && c != 1; });
        if (other) sink.Add(MakeFinding("values", file, std::to_string(other) + " cell(s) neither 0 nor 1"));
      }
    } catch (const std::exception& e) {
      sink.Add(MakeFinding("dtype_shape", file, e.what()));
    }
    sink.Items("ids");
    auto img = images.find(name);
    if (img == images.end()) {
      sink.Add(MakeFinding("ids", file, "has no ColorImages/" + name + ".png or .jpg"));
    } else if (!shapes[i].empty()) {
      sink.Items("images");
      const std::string ifile = "ColorImages/" + img->second.filename().string();
      if (CompleteImageFile(img->second, ifile, "images", sink, true)) {
        try {
          const Image8 im = ReadPng8(img->second);
          const int h = static_cast<int>(shapes[i][0]), w = static_cast<int>(shapes[i][1]);
          if (im.width % w || im.height % h || im.width / w != im.height / h)
            sink.Add(MakeFinding("images", ifile, std::to_string(im.width) + "x" + std::to_string(im.height) +
                                                      " is not one integer multiple of the volume's " + std::to_string(w) +
                                                      "x" + std::to_string(h)));
        } catch (const std::exception& e) {
          sink.Add(MakeFinding("images", ifile, e.what()));
        }
      }
    }
    task.Advance();
  });
  task.Finish();
  const std::vector<size_t>* first = nullptr;
  for (size_t i = 0; i < picked.size(); ++i) {
    report.sink.Merge(std::move(sinks[i]));
    if (shapes[i].empty()) continue;
    if (!first) first = &shapes[i];
    else if (shapes[i] != *first) {
      report.sink.Items("dtype_shape");
      report.sink.Add(MakeFinding("dtype_shape", "FruxelModels/" + picked[i].second.filename().string(),
                                  "shape differs from FruxelModels/" + picked[0].second.filename().string() +
                                      "'s (a Z-GAN batch needs one shape)"));
    }
  }
}

}  // namespace

ValidationReport RunValidateFruxel(const ValidateOptions& o, ProgressReporter& progress) {
  ValidationReport report;
  report.kind = "fruxel";
  report.unit = "volume";
  if (fs::is_directory(o.dataset / "FruxelModels")) {
    CheckZgan(o.dataset, o, report, progress);
    report.detection = "Z-GAN layout";
    return report;
  }
  std::vector<FruxelScene> scenes;
  std::error_code ec;
  for (auto it = fs::recursive_directory_iterator(o.dataset, ec); it != fs::recursive_directory_iterator(); ++it) {
    if (it.depth() > 2) it.disable_recursion_pending();
    if (it->path().filename() == "scene_fruxel.json") {
      FruxelScene s;
      s.dir = it->path().parent_path();
      s.rel = s.dir.lexically_relative(o.dataset).generic_string();
      scenes.push_back(std::move(s));
    }
  }
  std::sort(scenes.begin(), scenes.end(), [](const FruxelScene& a, const FruxelScene& b) { return a.rel < b.rel; });
  if (scenes.empty())
    throw std::runtime_error(o.dataset.string() + ": no {split}/{scene}/scene_fruxel.json and no FruxelModels/: not fruxel volumes");
  report.sink.Items("layout", static_cast<long long>(scenes.size()));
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
      disagree[i] = CheckVolume(scenes[jobs[i].scene], jobs[i], sinks[i], nullptr);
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
      CheckVolume(scenes[jobs[order[k]].scene], jobs[order[k]], scratch, &map);
      report.figures.push_back(VolumeFigure(scenes[jobs[order[k]].scene], jobs[order[k]], std::move(map)));
    }
  }
  report.detection = std::to_string(scenes.size()) + " scene(s) with scene_fruxel.json";
  return report;
}

}  // namespace gtforge
