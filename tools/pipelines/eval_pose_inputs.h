// `gtforge eval pose`, step 1: the BOP dataset's GT and the BOP19 results CSV, read, checked and
// organised as bop_toolkit's eval_calc_errors.py organises them: per target image, per target
// object, the inst_count best-scored estimates (ties keep CSV order).
#pragma once

#include <filesystem>
#include <map>
#include <string>
#include <vector>

#include "formats/bop_io.h"
#include "libdata/bop.h"

namespace gtforge {

struct PoseEvalEstimate {
  int line = 0;  // in the CSV
  int obj_id = 0;
  double score = 0;
  Rigid3 cam_from_model;
};

struct PoseEvalImage {
  int scene_id = 0, im_id = 0;
  FrameCamera camera;
  std::vector<GtPose> gt;
  std::vector<double> visib_fract;         // per GT
  std::map<int, int> inst_count;           // target objects of this image
  std::vector<PoseEvalEstimate> estimates;  // the evaluated ones, in CSV order
  std::filesystem::path depth_path;
};

// What was read and what was left out (each reported, none silent).
struct PoseEvalInputCounts {
  long long csv_rows = 0;
  long long evaluated = 0;             // estimates whose errors are computed
  long long beyond_inst_count = 0;     // below the inst_count best of their image and object
  long long image_not_in_dataset = 0;  // (scene_id, im_id) with no GT in the split
  long long image_not_a_target = 0;    // an image of the dataset that no target names
  long long object_not_a_target = 0;   // an object that is not a target of its image
  bool times_available = false;        // every row has time >= 0
  double mean_time_per_image = -1;     // over images, when available
};

struct PoseEvalInputs {
  std::filesystem::path dataset;
  std::string split;
  int width = 0, height = 0;            // camera.json
  std::map<int, ModelInfo> models_info;  // obj_id
  std::vector<PoseEvalImage> images;     // target images, by (scene_id, im_id)
  std::string targets_source;            // the targets file or the visib_fract rule
  PoseEvalInputCounts counts;
  long long target_instances = 0;        // valid GTs over all images (the recall denominator)
};

// The numeric scene folder ids of `split_dir`, sorted; throws when it is not a folder.
std::vector<int> SceneIdsOfSplit(const std::filesystem::path& split_dir);

// Largest deviation from a rotation (RotationError) accepted in a CSV row's R.
inline constexpr double kMaxRotationDeviation = 1e-3;

// Reads DATASET/camera.json, models/models_info.json, the targets (`targets_path`, or
// DATASET/test_targets_bop19.json when present, or else every GT with visib_fract >= 0.1), each
// target scene's annotation files, and the CSV. Throws std::runtime_error naming the file (and
// line) for: a malformed row, an obj_id not in models_info, an R that is not a rotation, times
// that differ within one image (bop_toolkit refuses those too), a row repeated (same image,
// object, R and t), a target image missing from the dataset, a scene without scene_gt_info.json.
PoseEvalInputs ReadPoseEvalInputs(const std::filesystem::path& dataset, const std::string& split,
                                  const std::filesystem::path& pred_csv, const std::filesystem::path& targets_path);

}  // namespace gtforge
