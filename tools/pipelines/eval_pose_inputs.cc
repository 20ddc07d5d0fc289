#include "tools/pipelines/eval_pose_inputs.h"

#include <algorithm>
#include <cmath>
#include <numeric>
#include <set>
#include <stdexcept>
#include <tuple>

#include "formats/dataset_paths.h"
#include "libdata/pose_matching.h"

namespace gtforge {

namespace fs = std::filesystem;

namespace {

using ImageKey = std::pair<int, int>;  // scene_id, im_id

// The rows' checks that need more than one row or the models: obj_id known, R a rotation, one
// time per image, no repeated row. Names the CSV line.
void CheckRows(const fs::path& csv, const std::vector<BopPoseResult>& rows, const std::map<int, ModelInfo>& models,
               PoseEvalInputCounts& counts) {
  std::map<ImageKey, const BopPoseResult*> time_of_image;
  std::map<std::tuple<int, int, int, std::vector<double>>, int> seen;
  counts.times_available = !rows.empty();
  for (const BopPoseResult& r : rows) {
    const std::string where = csv.string() + ":" + std::to_string(r.line);
    if (!models.count(r.obj_id))
      throw std::runtime_error(where + ": obj_id " + std::to_string(r.obj_id) + " is not in models_info.json");
    const double dev = RotationError(r.cam_from_model.rotation);
    if (!(dev <= kMaxRotationDeviation))
      throw std::runtime_error(where + ": R is not a rotation (|R^T R - I|max + |det R - 1| = " + std::to_string(dev) +
                               ", expected <= 0.001)");
    if (r.time < 0) {
      counts.times_available = false;
    } else {
      auto [it, fresh] = time_of_image.emplace(ImageKey{r.scene_id, r.im_id}, &r);
      if (!fresh && it->second->time >= 0 && std::abs(it->second->time - r.time) > 0.001)
        throw std::runtime_error(where + ": time " + std::to_string(r.time) + " differs from line " +
                                 std::to_string(it->second->line) + "'s " + std::to_string(it->second->time) +
                                 " for the same image (bop_toolkit requires one time per image)");
    }
    std::vector<double> pose(r.cam_from_model.rotation.data(), r.cam_from_model.rotation.data() + 9);
    for (int i = 0; i < 3; ++i) pose.push_back(r.cam_from_model.translation[i]);
    auto [it, fresh] = seen.emplace(std::make_tuple(r.scene_id, r.im_id, r.obj_id, pose), r.line);
    if (!fresh)
      throw std::runtime_error(where + ": repeats line " + std::to_string(it->second) +
                               " (same scene_id, im_id, obj_id, R and t); remove duplicated estimates");
  }
  if (counts.times_available) {
    double sum = 0;
    for (const auto& [key, r] : time_of_image) sum += r->time;
    counts.mean_time_per_image = time_of_image.empty() ? -1 : sum / time_of_image.size();
  }
}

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

PoseEvalInputs ReadPoseEvalInputs(const fs::path& dataset, const std::string& split, const fs::path& pred_csv,
                                  const fs::path& targets_path) {
  const DatasetPaths paths(dataset, DatasetLayout::kBop);
  PoseEvalInputs in;
  in.dataset = dataset;
  in.split = split;
  const BopCamera camera = ReadBopCamera(paths.CameraPath());
  in.width = camera.camera.width;
  in.height = camera.camera.height;
  in.models_info = ReadModelsInfo(paths.ModelsInfoPath());
  for (const auto& [obj_id, info] : in.models_info)
    if (!(info.diameter > 0))
      throw std::runtime_error(paths.ModelsInfoPath().string() + ": obj " + std::to_string(obj_id) + ": diameter must be > 0");

  // Targets: (scene, image) -> obj_id -> inst_count.
  std::map<ImageKey, std::map<int, int>> targets;
  fs::path tpath = targets_path;
  if (tpath.empty() && fs::exists(paths.TestTargetsPath())) tpath = paths.TestTargetsPath();
  const bool from_file = !tpath.empty();
  if (from_file) {
    in.targets_source = tpath.string();
    for (const TestTarget& t : ReadTestTargets(tpath)) {
      if (t.inst_count <= 0)
        throw std::runtime_error(tpath.string() + ": scene " + std::to_string(t.scene_id) + " im " + std::to_string(t.im_id) +
                                 " obj " + std::to_string(t.obj_id) + ": inst_count must be > 0");
      targets[{t.scene_id, t.im_id}][t.obj_id] = t.inst_count;
    }
  } else {
    in.targets_source = "every GT with visib_fract >= 0.1 (no " + paths.TestTargetsPath().filename().string() + ")";
  }
  std::set<int> scene_ids;
  if (from_file) {
    for (const auto& [key, objs] : targets) scene_ids.insert(key.first);
  } else {
    for (int s : SceneIdsOfSplit(dataset / split)) scene_ids.insert(s);
  }

  std::map<ImageKey, PoseEvalImage> images;
  std::set<ImageKey> dataset_images;
  for (int scene_id : scene_ids) {
    const fs::path dir = paths.SceneDir(split, scene_id);
    if (!fs::is_directory(dir)) throw std::runtime_error(dir.string() + ": scene folder of a target not found");
    const BopScene scene = ReadBopSceneFolder(dir);
    if (scene.gt_info.empty() && !scene.gt.empty())
      throw std::runtime_error(paths.SceneGtInfoPath(dir).string() + ": not found (eval pose needs visib_fract)");
    for (const auto& [im_id, gts] : scene.gt) {
      const ImageKey key{scene_id, im_id};
      dataset_images.insert(key);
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
      PoseEvalImage& im = images[key];
      im.scene_id = scene_id;
      im.im_id = im_id;
      im.camera = cam->second;
      im.gt = gts;
      for (const GtInfo& info : scene.gt_info.at(im_id)) im.visib_fract.push_back(info.visib_fract);
      im.inst_count = im_targets;
      im.depth_path = paths.DepthPath(dir, im_id);
      for (const auto& [obj_id, n] : im_targets)
        if (!in.models_info.count(obj_id))
          throw std::runtime_error(in.targets_source + ": target obj_id " + std::to_string(obj_id) + " is not in models_info.json");
    }
  }
  for (const auto& [key, objs] : targets)
    if (!images.count(key))
      throw std::runtime_error(tpath.string() + ": target scene " + std::to_string(key.first) + " im " +
                               std::to_string(key.second) + " has no entry in " + split + "'s scene_gt.json");

  // Estimates, grouped by image and object in CSV order, then the inst_count best of each.
  const std::vector<BopPoseResult> rows = ReadBopResults(pred_csv);
  in.counts.csv_rows = static_cast<long long>(rows.size());
  CheckRows(pred_csv, rows, in.models_info, in.counts);
  std::map<ImageKey, std::map<int, std::vector<const BopPoseResult*>>> by_image;
  for (const BopPoseResult& r : rows) {
    const ImageKey key{r.scene_id, r.im_id};
    auto im = images.find(key);
    if (im == images.end()) {
      ++(dataset_images.count(key) ? in.counts.image_not_a_target : in.counts.image_not_in_dataset);
      continue;
    }
    if (!im->second.inst_count.count(r.obj_id)) {
      ++in.counts.object_not_a_target;
      continue;
    }
    by_image[key][r.obj_id].push_back(&r);
  }
  for (auto& [key, im] : images) {
    std::vector<const BopPoseResult*> chosen;
    for (auto& [obj_id, ests] : by_image[key]) {
      std::stable_sort(ests.begin(), ests.end(),
                       [](const BopPoseResult* a, const BopPoseResult* b) { return a->score > b->score; });
      const size_t keep = std::min(ests.size(), static_cast<size_t>(im.inst_count.at(obj_id)));
      in.counts.beyond_inst_count += static_cast<long long>(ests.size() - keep);
      chosen.insert(chosen.end(), ests.begin(), ests.begin() + keep);
    }
    std::sort(chosen.begin(), chosen.end(), [](const BopPoseResult* a, const BopPoseResult* b) { return a->line < b->line; });
    for (const BopPoseResult* r : chosen) im.estimates.push_back({r->line, r->obj_id, r->score, r->cam_from_model});
    in.counts.evaluated += static_cast<long long>(im.estimates.size());
    std::vector<int> obj_ids;
    for (const GtPose& g : im.gt) obj_ids.push_back(g.obj_id);
    const std::vector<char> valid = Bop19ValidGts(obj_ids, im.visib_fract, im.inst_count);
    in.target_instances += std::accumulate(valid.begin(), valid.end(), 0LL);
    in.images.push_back(std::move(im));
  }
  return in;
}

}  // namespace gtforge
