// validate, BOP part 1: the annotation files (layout, schema, rotation, intrinsics, depth_scale;
// the ids across files in validate_bop_ids.cc), read with formats/bop_io.h's readers; a file that does not read is a schema
// finding and the checks that need it are skipped for its scene.
#include <algorithm>
#include <regex>
#include <set>
#include <stdexcept>

#include "formats/bop_io.h"
#include "formats/dataset_paths.h"
#include "formats/atomic_file.h"
#include "formats/json_reader.h"
#include "formats/sixd_io.h"
#include "libdata/bop_checks.h"
#include "tools/pipelines/validate_bop.h"

namespace gtforge {

namespace fs = std::filesystem;
using nlohmann::json;

std::string RelPath(const BopOnDisk& d, const fs::path& p) { return p.lexically_relative(d.root).generic_string(); }

namespace {

const std::vector<std::string> kCameraKeys = {"cx", "cy", "depth_scale", "fx", "fy", "height", "width"};
const std::vector<std::string> kSceneCameraKeys = {"cam_K", "cam_R_w2c", "cam_t_w2c", "depth_scale"};
const std::vector<std::string> kSceneGtKeys = {"cam_R_m2c", "cam_t_m2c", "obj_id"};
const std::vector<std::string> kGtInfoKeys = {"bbox_obj",       "bbox_visib",     "px_count_all",
                                              "px_count_valid", "px_count_visib", "visib_fract"};
const std::vector<std::string> kModelsInfoKeys = {"diameter", "min_x", "min_y", "min_z", "size_x", "size_y",
                                                  "size_z", "symmetries_continuous", "symmetries_discrete"};
// SIXD 2017 (sixd_toolkit's files): info.yml may carry view_level, gt.yml carries obj_bb.
const std::vector<std::string> kSixdInfoKeys = {"cam_K", "cam_R_w2c", "cam_t_w2c", "depth_scale", "view_level"};
const std::vector<std::string> kSixdGtKeys = {"cam_R_m2c", "cam_t_m2c", "obj_bb", "obj_id"};
const std::vector<std::string> kSixdModelsInfoKeys = {"diameter", "min_x",  "min_y", "min_z",
                                                      "size_x",   "size_y", "size_z"};
const std::vector<std::string> kTestTargetKeys = {"im_id", "inst_count", "obj_id", "scene_id"};

std::vector<fs::path> SortedDirs(const fs::path& dir) {
  std::vector<fs::path> out;
  std::error_code ec;
  for (const auto& e : fs::directory_iterator(dir, ec))
    if (e.is_directory()) out.push_back(e.path());
  std::sort(out.begin(), out.end());
  return out;
}

bool IsNumber(const std::string& s) {
  return !s.empty() && s.size() <= 9 && s.find_first_not_of("0123456789") == std::string::npos;
}

// The shape of a BOP JSON file, for the unknown-key scan.
enum class Shape { kObject, kPerId, kPerIdList, kList };

// One warning per unknown key of the file's entries, with how many entries have it.
void WarnUnknownKeys(const json& doc, Shape shape, const std::vector<std::string>& allowed, const std::string& file,
                     FindingSink& sink) {
  std::map<std::string, int> unknown;
  auto scan = [&](const json& entry) {
    if (!entry.is_object()) return;
    for (const auto& [k, v] : entry.items())
      if (std::find(allowed.begin(), allowed.end(), k) == allowed.end()) ++unknown[k];
  };
  if (shape == Shape::kObject) scan(doc);
  else if (shape == Shape::kList && doc.is_array()) for (const json& e : doc) scan(e);
  else if (doc.is_object()) {
    for (const auto& [id, v] : doc.items()) {
      if (shape == Shape::kPerId) scan(v);
      else if (v.is_array()) for (const json& e : v) scan(e);
    }
  }
  for (const auto& [k, n] : unknown) {
    Finding f = MakeFinding("schema", file, "unknown key \"" + k + "\" in " + std::to_string(n) + " entr" +
                                                (n == 1 ? "y" : "ies") + " (" + UnknownKeyMessage(k, allowed) + ")",
                            Severity::kWarning);
    f.numbers = {{"key", k}, {"entries", n}};
    sink.Add(std::move(f));
  }
}

// Parses a JSON (or SIXD YAML) file for the unknown-key scan; a syntax error or a duplicate key
// is a schema finding (and nullopt).
std::optional<json> ParseForSchema(const BopOnDisk& d, const fs::path& path, FindingSink& sink) {
  sink.Items("schema");
  try {
    if (path.extension() == ".yml") return ParseSixdYaml(ReadFileBytes(path), path.string());
    return ParseJsonFile(path);
  } catch (const std::exception& e) {
    sink.Add(MakeFinding("schema", RelPath(d, path), e.what()));
    return std::nullopt;
  }
}

// Runs a bop_io reader; its exception is a schema finding.
template <typename Fn>
bool ReadOrReport(const BopOnDisk& d, const fs::path& path, FindingSink& sink, Fn&& read) {
  try {
    read();
    return true;
  } catch (const std::exception& e) {
    sink.Add(MakeFinding("schema", RelPath(d, path), e.what()));
    return false;
  }
}

void CheckRotation(const Eigen::Matrix3d& r, const std::string& file, const std::string& field, int scene, int im, int gt,
                   int obj, FindingSink& sink) {
  sink.Items("rotation");
  const double err = RotationError(r);
  sink.Observe("rotation", err, "max|R^T R - I| + |det - 1| = " + FormatDouble(err));
  const std::string problem = RotationProblem(r);
  if (problem.empty()) return;
  Finding f = MakeFinding("rotation", file, field + ": " + problem);
  f.scene_id = scene, f.im_id = im, f.gt_id = gt, f.obj_id = obj;
  f.numbers = {{"error", err}, {"det", r.determinant()}};
  sink.Add(std::move(f));
}

void CheckIntrinsics(const Eigen::Matrix3d& k, int width, int height, const std::string& file, int scene, int im,
                     FindingSink& sink) {
  sink.Items("intrinsics");
  const std::string problem = IntrinsicsProblem(k, width, height);
  if (problem.empty()) return;
  Finding f = MakeFinding("intrinsics", file, problem);
  f.scene_id = scene, f.im_id = im;
  f.numbers = {{"fx", k(0, 0)}, {"fy", k(1, 1)}, {"cx", k(0, 2)}, {"cy", k(1, 2)}, {"skew", k(0, 1)}};
  sink.Add(std::move(f));
}

// scene_camera.json entry by entry, so one bad entry does not hide the others.
void ReadSceneCameraFile(const BopOnDisk& d, BopSceneOnDisk& s, const fs::path& path, FindingSink& sink) {
  const std::optional<json> doc = ParseForSchema(d, path, sink);
  if (!doc) return;
  const std::string file = RelPath(d, path);
  WarnUnknownKeys(*doc, Shape::kPerId, d.layout == DatasetLayout::kSixd ? kSixdInfoKeys : kSceneCameraKeys, file, sink);
  const JsonRef root(*doc, path.string());
  ReadOrReport(d, path, sink, [&] { root.ExpectObject(); });
  if (!doc->is_object()) return;
  for (const auto& [key, entry] : root.Items()) {
    int im_id = -1;
    if (!ReadOrReport(d, path, sink, [&] { im_id = ParseIdKey(root, key, "im_id"); })) continue;
    sink.Items("depth_scale");
    if (entry.value().is_object() && !entry.value().contains("depth_scale")) {
      Finding f = MakeFinding("depth_scale", file, "\"" + key + "\": no depth_scale (depth_mm = value * depth_scale)");
      f.scene_id = s.scene_id, f.im_id = im_id;
      sink.Add(std::move(f));
    }
    ReadOrReport(d, path, sink, [&] { s.camera[im_id] = ReadFrameCamera(entry, /*depth_scale_required=*/false); });
  }
  const int W = d.camera ? d.camera->camera.width : 1 << 20, H = d.camera ? d.camera->camera.height : 1 << 20;
  for (const auto& [im_id, cam] : s.camera) {
    CheckIntrinsics(cam.K, W, H, file, s.scene_id, im_id, sink);
    if (cam.cam_from_world)
      CheckRotation(cam.cam_from_world->rotation, file, "\"" + std::to_string(im_id) + "\".cam_R_w2c", s.scene_id, im_id,
                    -1, -1, sink);
  }
}

void ReadScene(const BopOnDisk& d, BopSceneOnDisk& s, FindingSink& sink) {
  const DatasetPaths paths(d.root, d.layout);
  const bool sixd = d.layout == DatasetLayout::kSixd;
  const fs::path cam_path = paths.SceneCameraPath(s.dir), gt_path = paths.SceneGtPath(s.dir),
                 info_path = paths.SceneGtInfoPath(s.dir);
  sink.Items("layout", sixd ? 2 : 3);
  for (const fs::path& p : {cam_path, info_path})
    if (!p.empty() && !fs::exists(p)) sink.Add(MakeFinding("layout", RelPath(d, p), "missing"));
  if (fs::exists(cam_path)) ReadSceneCameraFile(d, s, cam_path, sink);
  if (auto doc = ParseForSchema(d, gt_path, sink)) {
    WarnUnknownKeys(*doc, Shape::kPerIdList, sixd ? kSixdGtKeys : kSceneGtKeys, RelPath(d, gt_path), sink);
    s.gt_readable = ReadOrReport(d, gt_path, sink, [&] {
      if (!sixd) {
        s.gt = ReadSceneGt(gt_path);
        return;
      }
      SixdGt g = ReadSixdGt(gt_path);
      s.gt = std::move(g.poses);
      s.obj_bb = std::move(g.obj_bb);
    });
  }
  if (!info_path.empty() && fs::exists(info_path)) {
    if (auto doc = ParseForSchema(d, info_path, sink)) {
      WarnUnknownKeys(*doc, Shape::kPerIdList, kGtInfoKeys, RelPath(d, info_path), sink);
      std::map<int, std::vector<GtInfo>> info;
      if (ReadOrReport(d, info_path, sink, [&] { info = ReadSceneGtInfo(info_path); })) s.gt_info = std::move(info);
    }
  }
  const std::string gt_file = RelPath(d, gt_path);
  for (const auto& [im_id, poses] : s.gt)
    for (size_t g = 0; g < poses.size(); ++g)
      CheckRotation(poses[g].cam_from_model.rotation, gt_file,
                    "\"" + std::to_string(im_id) + "\"[" + std::to_string(g) + "].cam_R_m2c", s.scene_id, im_id,
                    static_cast<int>(g), poses[g].obj_id, sink);
}

// models/obj_*.ply by obj_id.
std::map<int, fs::path> ModelFiles(const fs::path& dir) {
  static const std::regex name(R"(obj_(\d+)\.ply)");
  std::map<int, fs::path> models;
  std::error_code ec;
  for (const auto& e : fs::directory_iterator(dir, ec)) {
    std::smatch m;
    const std::string file = e.path().filename().string();
    if (e.is_regular_file() && std::regex_match(file, m, name)) models[std::stoi(m[1])] = e.path();
  }
  return models;
}

}  // namespace

BopOnDisk ReadBopAnnotations(const fs::path& root, DatasetLayout layout, FindingSink& sink) {
  if (!fs::is_directory(root)) throw std::runtime_error(root.string() + ": not a folder");
  BopOnDisk d;
  d.root = root;
  d.layout = layout;
  const bool sixd = layout == DatasetLayout::kSixd;
  const DatasetPaths paths(root, layout);
  sink.Items("layout", 3);
  // camera.json / camera.yml
  const std::string camera_file = RelPath(d, paths.CameraPath());
  if (!fs::exists(paths.CameraPath())) {
    sink.Add(MakeFinding("layout", camera_file, "missing"));
  } else if (auto doc = ParseForSchema(d, paths.CameraPath(), sink)) {
    WarnUnknownKeys(*doc, Shape::kObject, kCameraKeys, camera_file, sink);
    ReadOrReport(d, paths.CameraPath(), sink, [&] {
      d.camera = sixd ? ReadSixdCamera(paths.CameraPath()) : ReadBopCamera(paths.CameraPath());
    });
    if (d.camera) {
      CheckIntrinsics(d.camera->camera.K(), d.camera->camera.width, d.camera->camera.height, camera_file, -1, -1, sink);
      sink.Items("depth_scale");
      if (!doc->contains("depth_scale"))
        sink.Add(MakeFinding("depth_scale", camera_file, "no depth_scale (optional in bop_toolkit, expected by most loaders)",
                             Severity::kWarning));
    }
  }
  // models
  d.model_files = ModelFiles(paths.ModelsDir());
  if (d.model_files.empty()) sink.Add(MakeFinding("layout", "models", "no models/obj_*.ply"));
  if (!fs::exists(paths.ModelsInfoPath())) {
    sink.Add(MakeFinding("layout", RelPath(d, paths.ModelsInfoPath()), "missing"));
  } else if (auto doc = ParseForSchema(d, paths.ModelsInfoPath(), sink)) {
    WarnUnknownKeys(*doc, Shape::kPerId, sixd ? kSixdModelsInfoKeys : kModelsInfoKeys, RelPath(d, paths.ModelsInfoPath()),
                    sink);
    std::map<int, ModelInfo> info;
    if (ReadOrReport(d, paths.ModelsInfoPath(), sink, [&] {
          info = sixd ? ReadSixdModelsInfo(paths.ModelsInfoPath()) : ReadModelsInfo(paths.ModelsInfoPath());
        }))
      d.models_info = std::move(info);
  }
  // test targets
  d.has_test_targets_file = !sixd && fs::exists(paths.TestTargetsPath());
  if (d.has_test_targets_file) {
    if (auto doc = ParseForSchema(d, paths.TestTargetsPath(), sink)) {
      WarnUnknownKeys(*doc, Shape::kList, kTestTargetKeys, RelPath(d, paths.TestTargetsPath()), sink);
      std::vector<TestTarget> t;
      if (ReadOrReport(d, paths.TestTargetsPath(), sink, [&] { t = ReadTestTargets(paths.TestTargetsPath()); }))
        d.test_targets = std::move(t);
    }
  }
  // scenes
  for (const fs::path& split : SortedDirs(root)) {
    if (split.filename() == "models" || split.filename().string().rfind('.', 0) == 0) continue;
    bool any = false;
    for (const fs::path& dir : SortedDirs(split)) {
      if (!fs::exists(paths.SceneGtPath(dir))) continue;
      BopSceneOnDisk s;
      s.split = split.filename().string();
      s.dir = dir;
      const std::string name = dir.filename().string();
      if (!IsNumber(name)) {
        sink.Add(MakeFinding("layout", RelPath(d, dir), "scene folder name is not a number (expected e.g. 000001)"));
        continue;
      }
      s.scene_id = std::stoi(name);
      ReadScene(d, s, sink);
      d.scenes.push_back(std::move(s));
      any = true;
    }
    if (any) d.splits.push_back(split.filename().string());
  }
  if (d.scenes.empty())
    sink.Add(MakeFinding("layout", "", sixd ? "no {split}/{scene_id}/gt.yml" : "no {split}/{scene_id}/scene_gt.json"));
  std::set<int> known;
  for (const auto& [obj_id, path] : d.model_files)
    if (!d.models_info || d.models_info->count(obj_id)) known.insert(obj_id);
  for (BopSceneOnDisk& s : d.scenes) CheckSceneIds(d, s, known, sink);
  return d;
}

}  // namespace gtforge
