#include "tools/pipelines/eval_pose_inputs.h"

#include <algorithm>
#include <cmath>
#include <numeric>
#include <set>
#include <stdexcept>
#include <tuple>

#include "formats/dataset_paths.h"
#include "tools/pipelines/eval_targets.h"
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

  const EvalTargets targets = ReadEvalTargets(paths, split, targets_path);
  in.targets_source = targets.source;
  const std::set<ImageKey>& dataset_images = targets.dataset_images;
  std::map<ImageKey, PoseEvalImage> images;
  for (const EvalTargetImage& t : targets.images) {
    for (const auto& [obj_id, n] : t.inst_count)
      if (!in.models_info.count(obj_id))
        throw std::runtime_error(in.targets_source + ": target obj_id " + std::to_string(obj_id) + " is not in models_info.json");
    PoseEvalImage& im = images[{t.scene_id, t.im_id}];
    im.scene_id = t.scene_id;
    im.im_id = t.im_id;
    im.camera = t.camera;
    im.gt = t.gt;
    im.visib_fract = t.visib_fract;
    im.inst_count = t.inst_count;
    im.depth_path = paths.DepthPath(t.scene_dir, t.im_id);
  }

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
