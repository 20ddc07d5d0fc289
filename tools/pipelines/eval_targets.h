// The evaluation targets of a BOP split, shared by `gtforge eval pose` and `eval mask`: from a
// targets file (test_targets_bop19.json: {scene_id, im_id, obj_id, inst_count}), else every GT with
// visib_fract >= 0.1 (its count per image and object is that target's inst_count), with each
// target image's GT annotations.
#pragma once

#include <filesystem>
#include <map>
#include <set>
#include <string>
#include <utility>
#include <vector>

#include "formats/dataset_paths.h"
#include "libdata/bop.h"

namespace gtforge {

struct EvalTargetImage {
  int scene_id = 0, im_id = 0;
  std::filesystem::path scene_dir;
  FrameCamera camera;
  std::vector<GtPose> gt;
  std::vector<double> visib_fract;  // per GT
  std::map<int, int> inst_count;    // target objects of this image
};

struct EvalTargets {
  std::string source;                    // the targets file, or the visib_fract rule
  std::filesystem::path file;            // the targets file; empty for the visib_fract rule
  std::vector<EvalTargetImage> images;   // target images, by (scene_id, im_id)
  std::set<std::pair<int, int>> dataset_images;  // (scene_id, im_id) of every image of the scenes read
  std::set<int> split_scenes;  // every scene folder of the split (read or not)
};

// `targets_path`, else DATASET/test_targets_bop19.json when present, else the visib_fract rule
// over every scene folder of `split`. Throws std::runtime_error naming the file for an
// inst_count <= 0, a target scene or image missing from the split, a scene without
// scene_gt_info.json, an image without a scene_camera.json entry.
EvalTargets ReadEvalTargets(const DatasetPaths& paths, const std::string& split,
                            const std::filesystem::path& targets_path);

// The numeric scene folder ids of `split_dir`, sorted; throws when it is not a folder.
std::vector<int> SceneIdsOfSplit(const std::filesystem::path& split_dir);

// bop19's valid GTs of one target image (Bop19ValidGts: per target object its inst_count GTs of
// highest visib_fract).
std::vector<char> ValidTargetGts(const EvalTargetImage& image);

}  // namespace gtforge
