#include "formats/bop_dataset.h"

#include <algorithm>
#include <optional>
#include <set>
#include <stdexcept>

#include "formats/bop_io.h"
#include "formats/dataset_paths.h"
#include "formats/image_io.h"
#include "formats/keypoints_io.h"
#include "formats/mesh_io.h"
#include "formats/scene_fruxel_io.h"
#include "formats/sixd_io.h"

namespace gtforge {
namespace fs = std::filesystem;

struct BopDatasetReader::Scene {
  std::string split;
  fs::path dir;
  BopScene annotations;
  std::map<int, std::vector<std::array<int, 4>>> obj_bb;  // SIXD gt.yml
  std::optional<SceneFruxelInfo> fruxel;
};

namespace {

std::vector<fs::path> SortedDirs(const fs::path& dir) {
  std::vector<fs::path> out;
  for (const auto& e : fs::directory_iterator(dir))
    if (e.is_directory()) out.push_back(e.path());
  std::sort(out.begin(), out.end());
  return out;
}

bool IsNumber(const std::string& s) { return !s.empty() && s.size() < 9 && s.find_first_not_of("0123456789") == std::string::npos; }

PixelBox ToBox(const std::array<int, 4>& b) {
  if (b[2] < 0 || b[3] < 0) return {-1, -1, -1, -1};
  return {double(b[0]), double(b[1]), double(b[2]), double(b[3])};
}

// A 0/255 (or 0/1) mask file of the frame's size as 0/1.
Image8 ReadMask01(const fs::path& path, int width, int height) {
  if (!fs::is_regular_file(path)) throw std::runtime_error(path.string() + ": missing");
  Image8 m = ReadPng8(path);
  if (m.channels != 1 || m.width != width || m.height != height)
    throw std::runtime_error(path.string() + ": expected a " + std::to_string(width) + "x" + std::to_string(height) +
                             " single-channel mask (the camera's size), got " + std::to_string(m.width) + "x" +
                             std::to_string(m.height) + "x" + std::to_string(m.channels));
  for (uint8_t& v : m.data) v = v != 0;
  return m;
}

}  // namespace

BopDatasetReader::~BopDatasetReader() = default;
BopDatasetReader::BopDatasetReader(BopDatasetReader&&) noexcept = default;

BopDatasetReader::BopDatasetReader(BopDatasetOptions options) : options_(std::move(options)) {
  const fs::path& root = options_.root;
  if (!fs::is_directory(root)) throw std::runtime_error(root.string() + ": not a folder (expected a BOP or SIXD dataset)");
  if (fs::is_regular_file(root / "camera.json")) {
    layout_ = DatasetLayout::kBop;
    camera_ = ReadBopCamera(root / "camera.json");
  } else if (fs::is_regular_file(root / "camera.yml")) {
    layout_ = DatasetLayout::kSixd;
    camera_ = ReadSixdCamera(root / "camera.yml");
  } else {
    throw std::runtime_error(root.string() + ": no camera.json (BOP) or camera.yml (SIXD 2017): not a dataset "
                             "folder (`gtforge render SPEC -o DATASET` writes one)");
  }
  const DatasetPaths paths(root, layout_);
  std::vector<fs::path> splits;
  if (options_.splits.empty()) {
    for (const fs::path& d : SortedDirs(root))
      if (d.filename() != "models") splits.push_back(d);
  } else {
    for (const std::string& s : options_.splits) {
      if (!fs::is_directory(root / s)) throw std::runtime_error((root / s).string() + ": no such split folder");
      splits.push_back(root / s);
    }
  }
  for (const fs::path& split : splits)
    for (const fs::path& dir : SortedDirs(split)) {
      const fs::path gt = paths.SceneGtPath(dir), cam = paths.SceneCameraPath(dir);
      if (!fs::is_regular_file(gt) || !fs::is_regular_file(cam)) continue;
      Scene s;
      s.split = split.filename().string();
      s.dir = dir;
      if (layout_ == DatasetLayout::kBop) {
        s.annotations = ReadBopSceneFolder(dir);
      } else {
        s.annotations.scene_id = IsNumber(dir.filename().string()) ? std::stoi(dir.filename().string()) : 0;
        s.annotations.camera = ReadSixdInfo(cam);
        SixdGt g = ReadSixdGt(gt);
        s.annotations.gt = std::move(g.poses);
        s.obj_bb = std::move(g.obj_bb);
      }
      if (fs::is_regular_file(dir / "scene_fruxel.json")) s.fruxel = ReadSceneFruxel(dir / "scene_fruxel.json");
      for (const auto& [im_id, poses] : s.annotations.gt)
        if (!s.annotations.camera.count(im_id))
          throw std::runtime_error(cam.string() + ": no entry for im_id " + std::to_string(im_id) + " of " +
                                   gt.filename().string());
      scenes_.push_back(std::move(s));
    }
  for (size_t k = 0; k < scenes_.size(); ++k)
    for (const auto& entry : scenes_[k].annotations.gt)
      frames_.push_back({scenes_[k].split, scenes_[k].annotations.scene_id, entry.first, k});
  if (frames_.empty())
    throw std::runtime_error(root.string() + ": no annotated frames (expected {split}/{scene}/" +
                             paths.SceneGtPath("").filename().string() + " with " +
                             paths.SceneCameraPath("").filename().string() + ")");
}

fs::path BopDatasetReader::SceneDir(size_t frame) const { return scenes_.at(id(frame).scene).dir; }

bool BopDatasetReader::has_fruxels() const {
  return std::all_of(scenes_.begin(), scenes_.end(), [](const Scene& s) { return s.fruxel.has_value(); });
}

bool BopDatasetReader::has_keypoints() const { return fs::is_regular_file(options_.root / "models" / "keypoints.json"); }

void BopDatasetReader::Require(const BopReadOptions& read, bool models, bool keypoints) const {
  const fs::path& root = options_.root;
  for (const Scene& s : scenes_) {
    auto need = [&](const char* folder, const std::string& how) {
      if (!fs::is_directory(s.dir / folder))
        throw std::runtime_error((s.dir / folder).string() + ": missing (" + how + ")");
    };
    if (read.rgb) need("rgb", "the frames' colour images; `gtforge render` writes them");
    if (read.depth) need("depth", "the frames' depth images; `gtforge render` writes them");
    if (read.masks) need("mask", "the objects' full silhouettes; `gtforge render` writes them");
    if (read.masks_visib) need("mask_visib", "the objects' visible masks; `gtforge render` writes them");
    if (read.fruxel && !s.fruxel)
      throw std::runtime_error((s.dir / "scene_fruxel.json").string() + ": missing: the dataset has no fruxel volumes; "
                               "run `gtforge fruxel " + root.string() + "` first");
  }
  if (models) {
    const DatasetPaths paths(root, layout_);
    for (int obj_id : ObjectIds())
      if (!fs::is_regular_file(paths.ModelPath(obj_id)))
        throw std::runtime_error(paths.ModelPath(obj_id).string() + ": missing (the model of obj_id " +
                                 std::to_string(obj_id) + ", annotated in the scenes)");
  }
  if (keypoints && !has_keypoints())
    throw std::runtime_error((root / "models" / "keypoints.json").string() + ": missing: run `gtforge keypoints " +
                             root.string() + "` first");
}

BopFrame BopDatasetReader::Read(size_t frame, const BopReadOptions& read) const {
  const BopFrameId& fid = id(frame);
  const Scene& s = scenes_[fid.scene];
  const DatasetPaths paths(options_.root, layout_);
  const FrameCamera& cam = s.annotations.camera.at(fid.im_id);
  BopFrame f;
  f.split = fid.split;
  f.scene_id = fid.scene_id;
  f.im_id = fid.im_id;
  f.width = camera_.camera.width;
  f.height = camera_.camera.height;
  f.K = cam.K;
  const std::vector<GtPose>& poses = s.annotations.gt.at(fid.im_id);
  const auto info = s.annotations.gt_info.find(fid.im_id);
  const auto bb = s.obj_bb.find(fid.im_id);
  for (size_t g = 0; g < poses.size(); ++g) {
    FrameObject o;
    o.obj_id = poses[g].obj_id;
    o.gt_id = static_cast<int>(g);
    o.cam_from_model = poses[g].cam_from_model;
    if (info != s.annotations.gt_info.end()) {
      const GtInfo& gi = info->second.at(g);
      o.bbox_obj = ToBox(gi.bbox_obj);
      o.bbox_visib = ToBox(gi.bbox_visib);
      o.visib_fract = gi.visib_fract;
    } else if (bb != s.obj_bb.end() && g < bb->second.size()) {
      o.bbox_obj = ToBox(bb->second[g]);
    }
    if (read.masks) o.mask = ReadMask01(paths.MaskPath(s.dir, fid.im_id, o.gt_id), f.width, f.height);
    if (read.masks_visib) {
      o.mask_visib = ReadMask01(paths.MaskVisibPath(s.dir, fid.im_id, o.gt_id), f.width, f.height);
      o.bbox_visib = MaskBox(o.mask_visib);
    }
    f.objects.push_back(std::move(o));
  }
  if (read.rgb) {
    fs::path rgb = paths.RgbPath(s.dir, fid.im_id, "png");
    if (!fs::is_regular_file(rgb)) rgb = paths.RgbPath(s.dir, fid.im_id, "jpg");
    if (!fs::is_regular_file(rgb))
      throw std::runtime_error(paths.RgbPath(s.dir, fid.im_id, "png").string() + ": missing (.png or .jpg)");
    f.rgb = ReadPng8(rgb);
    if (f.rgb.width != f.width || f.rgb.height != f.height)
      throw std::runtime_error(rgb.string() + ": image is " + std::to_string(f.rgb.width) + "x" +
                               std::to_string(f.rgb.height) + ", the camera file says " + std::to_string(f.width) +
                               "x" + std::to_string(f.height));
    if (f.rgb.channels == 1 || f.rgb.channels == 4) {  // grey or RGBA -> RGB
      Image8 c(f.width, f.height, 3);
      for (size_t p = 0; p < static_cast<size_t>(f.width) * f.height; ++p)
        for (int k = 0; k < 3; ++k) c.data[3 * p + k] = f.rgb.data[p * f.rgb.channels + (f.rgb.channels == 1 ? 0 : k)];
      f.rgb = std::move(c);
    }
  }
  if (read.depth) {
    const fs::path path = paths.DepthPath(s.dir, fid.im_id);
    if (!fs::is_regular_file(path)) throw std::runtime_error(path.string() + ": missing");
    const Image16 d = ReadPng16(path);
    if (d.width != f.width || d.height != f.height)
      throw std::runtime_error(path.string() + ": depth is " + std::to_string(d.width) + "x" + std::to_string(d.height) +
                               ", the camera file says " + std::to_string(f.width) + "x" + std::to_string(f.height));
    f.depth_mm = ImageF(d.width, d.height, 1);
    for (size_t p = 0; p < d.data.size(); ++p) f.depth_mm.data[p] = static_cast<float>(d.data[p] * cam.depth_scale);
  }
  if (read.fruxel) {
    if (!s.fruxel)
      throw std::runtime_error((s.dir / "scene_fruxel.json").string() + ": missing: run `gtforge fruxel " +
                               options_.root.string() + "` first");
    f.fruxel = ReadFrameFruxel(s.dir, *s.fruxel, fid.im_id, f.K, f.width, f.height);
  }
  return f;
}

std::vector<int> BopDatasetReader::ObjectIds() const {
  std::set<int> ids;
  for (const Scene& s : scenes_)
    for (const auto& entry : s.annotations.gt)
      for (const GtPose& p : entry.second) ids.insert(p.obj_id);
  return {ids.begin(), ids.end()};
}

std::map<int, ObjectModel> BopDatasetReader::ReadModels(std::vector<int> obj_ids) const {
  if (obj_ids.empty()) obj_ids = ObjectIds();
  const DatasetPaths paths(options_.root, layout_);
  std::map<int, ModelKeypoints> keypoints;
  if (has_keypoints()) keypoints = ReadKeypointsJson(options_.root / "models" / "keypoints.json");
  std::map<int, ObjectModel> out;
  for (int obj_id : obj_ids) {
    const fs::path file = paths.ModelPath(obj_id);
    if (!fs::is_regular_file(file))
      throw std::runtime_error(file.string() + ": missing (the model of obj_id " + std::to_string(obj_id) + ")");
    ObjectModel m;
    m.points = LoadMesh(file, 0.001).vertices;  // BOP and SIXD models are in mm
    const auto k = keypoints.find(obj_id);
    if (k != keypoints.end()) {
      m.keypoints = k->second.fps;
      m.keypoints.push_back(k->second.centre);
    }
    out[obj_id] = std::move(m);
  }
  return out;
}

}  // namespace gtforge
