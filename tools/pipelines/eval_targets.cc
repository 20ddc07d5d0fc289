#include "tools/pipelines/eval_targets.h"

#include <algorithm>
#include <stdexcept>

#include "formats/bop_io.h"
#include "libdata/pose_matching.h"

namespace gtforge {

namespace fs = std::filesystem;

namespace {

using ImageKey = std::pair<int, int>;  // scene_id, im_id

}  // namespace

std::vector<int> SceneIdsOfSplit(const fs::path& split_dir) {
  if (!fs::is_directory(split_dir)) throw std::runtime_error(split_dir.string() + ": split folder not found (--split)");
  std::vector<int> ids;
  for (const auto& e : fs::directory_iterator(split_dir)) {
    const std::string n = e.path().filename().string();
    if (e.is_directory() && !n.empty() && n.size() <= 9 && n.find_first_not_of("0123456789") == std::string::npos)
      ids.push_back(std::stoi(n));
  }
  std::sort(ids.begin(), ids.end());
  return ids;
}

EvalTargets ReadEvalTargets(const DatasetPaths& paths, const std::string& split, const fs::path& targets_path) {
  EvalTargets out;
  // Targets: (scene, image) -> obj_id -> inst_count.
  std::map<ImageKey, std::map<int, int>> targets;
  out.file = targets_path;
  if (out.file.empty() && fs::exists(paths.TestTargetsPath())) out.file = paths.TestTargetsPath();
  const bool from_file = !out.file.empty();
  if (from_file) {
    out.source = out.file.string();
    for (const TestTarget& t : ReadTestTargets(out.file)) {
      if (t.inst_count <= 0)
        throw std::runtime_error(out.source + ": scene " + std::to_string(t.scene_id) + " im " + std::to_string(t.im_id) +
                                 " obj " + std::to_string(t.obj_id) + ": inst_count must be > 0");
      targets[{t.scene_id, t.im_id}][t.obj_id] = t.inst_count;
    }
  } else {
    out.source = "every GT with visib_fract >= 0.1 (no " + paths.TestTargetsPath().filename().string() + ")";
  }
  for (int s : SceneIdsOfSplit(paths.root / split)) out.split_scenes.insert(s);
  std::set<int> scene_ids = out.split_scenes;
  if (from_file) {
    scene_ids.clear();
    for (const auto& [key, objs] : targets) scene_ids.insert(key.first);
  }

  std::map<ImageKey, EvalTargetImage> images;
  for (int scene_id : scene_ids) {
    const fs::path dir = paths.SceneDir(split, scene_id);
    if (!fs::is_directory(dir)) throw std::runtime_error(dir.string() + ": scene folder of a target not found");
    const BopScene scene = ReadBopSceneFolder(dir);
    if (scene.gt_info.empty() && !scene.gt.empty())
      throw std::runtime_error(paths.SceneGtInfoPath(dir).string() + ": not found (the targets need visib_fract)");
    for (const auto& [im_id, gts] : scene.gt) {
      const ImageKey key{scene_id, im_id};
      out.dataset_images.insert(key);
      std::map<int, int> im_targets;
      if (from_file) {
        auto t = targets.find(key);
        if (t == targets.end()) continue;
        im_targets = t->second;
      } else {
        for (size_t g = 0; g < gts.size(); ++g)
          if (scene.gt_info.at(im_id)[g].visib_fract >= 0.1) ++im_targets[gts[g].obj_id];
        if (im_targets.empty()) continue;
      }
      auto cam = scene.camera.find(im_id);
      if (cam == scene.camera.end())
        throw std::runtime_error(paths.SceneCameraPath(dir).string() + ": no entry for im_id " + std::to_string(im_id));
      EvalTargetImage& im = images[key];
      im.scene_id = scene_id;
      im.im_id = im_id;
      im.scene_dir = dir;
      im.camera = cam->second;
      im.gt = gts;
      for (const GtInfo& info : scene.gt_info.at(im_id)) im.visib_fract.push_back(info.visib_fract);
      im.inst_count = im_targets;
    }
  }
  for (const auto& [key, objs] : targets)
    if (!images.count(key))
      throw std::runtime_error(out.source + ": target scene " + std::to_string(key.first) + " im " +
                               std::to_string(key.second) + " has no entry in " + split + "'s scene_gt.json");
  for (auto& [key, im] : images) out.images.push_back(std::move(im));
  return out;
}

std::vector<char> ValidTargetGts(const EvalTargetImage& im) {
  std::vector<int> obj_ids;
  for (const GtPose& g : im.gt) obj_ids.push_back(g.obj_id);
  return Bop19ValidGts(obj_ids, im.visib_fract, im.inst_count);
}

}  // namespace gtforge
