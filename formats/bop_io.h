// BOP19 annotation files (DESIGN.md §3.1), written and read as bop_toolkit's inout.py does:
// one top-level key (or list element) per line, members sorted, numbers as Python's repr().
// Memory holds metres; the files hold millimetres (cam_t_*, model extents, symmetry offsets).
// Every writer goes through WriteFileAtomic; every reader throws std::runtime_error naming the
// file, the key path and what was expected.
#pragma once

#include <filesystem>
#include <map>
#include <nlohmann/json.hpp>
#include <string>
#include <utility>
#include <vector>

#include "formats/json_reader.h"
#include "libdata/bop.h"

namespace gtforge {

// The BOP19 pose-results CSV row: scene_id,im_id,obj_id,score,R,t,time (t in mm on disk).
struct BopPoseResult {
  int scene_id = 0, im_id = 0, obj_id = 0;
  double score = 0;
  Rigid3 cam_from_model;  // metres in memory
  double time = -1;       // seconds per image, -1 if unknown
  int line = 0;           // line number in the file it was read from (0: not read)
};

// camera.json: cx, cy, depth_scale, fx, fy, height, width.
void WriteBopCamera(const std::filesystem::path& path, const BopCamera& camera);
BopCamera ReadBopCamera(const std::filesystem::path& path);
// The camera.json fields of a parsed object (shared with SIXD's camera.yml).
BopCamera ReadCameraFields(const JsonRef& root);

// scene_camera.json: per im_id cam_K, depth_scale and, when set, cam_R_w2c / cam_t_w2c (mm).
void WriteSceneCamera(const std::filesystem::path& path, const std::map<int, FrameCamera>& cameras);
std::map<int, FrameCamera> ReadSceneCamera(const std::filesystem::path& path);
// One per-image camera entry, as BOP's scene_camera.json and SIXD's info.yml hold it: cam_K,
// depth_scale (required when `depth_scale_required`, else 1 when absent), and cam_R_w2c with
// cam_t_w2c (mm) together or neither.
FrameCamera ReadFrameCamera(const JsonRef& entry, bool depth_scale_required);

// scene_gt.json: per im_id a list of {cam_R_m2c, cam_t_m2c (mm), obj_id}.
void WriteSceneGt(const std::filesystem::path& path, const std::map<int, std::vector<GtPose>>& gt);
std::map<int, std::vector<GtPose>> ReadSceneGt(const std::filesystem::path& path);

// scene_gt_info.json: per im_id a list (scene_gt order) of bbox_obj, bbox_visib, px_count_*,
// visib_fract.
void WriteSceneGtInfo(const std::filesystem::path& path,
                      const std::map<int, std::vector<GtInfo>>& gt_info);
std::map<int, std::vector<GtInfo>> ReadSceneGtInfo(const std::filesystem::path& path);

// models_info.json: per obj_id diameter, min_*, size_* (mm) and, when non-empty,
// symmetries_discrete (16 floats, translation mm) / symmetries_continuous ({axis, offset mm}).
void WriteModelsInfo(const std::filesystem::path& path, const std::map<int, ModelInfo>& models);
std::map<int, ModelInfo> ReadModelsInfo(const std::filesystem::path& path);

// test_targets_bop19.json: a list of {im_id, inst_count, obj_id, scene_id}, in the given order.
void WriteTestTargets(const std::filesystem::path& path, const std::vector<TestTarget>& targets);
std::vector<TestTarget> ReadTestTargets(const std::filesystem::path& path);

// Reads scene_camera.json and scene_gt.json of `scene_dir` and scene_gt_info.json when present;
// scene_id comes from the folder name when it is a number (0 otherwise). Checks that gt_info has
// the same images and list lengths as gt.
BopScene ReadBopSceneFolder(const std::filesystem::path& scene_dir);

// BOP19 results CSV with header "scene_id,im_id,obj_id,score,R,t,time"; R and t space-separated.
void WriteBopResults(const std::filesystem::path& path, const std::vector<BopPoseResult>& results);
std::vector<BopPoseResult> ReadBopResults(const std::filesystem::path& path);

// The bop_toolkit save_json text of a top-level object whose members are given in order:
// "{\n  \"k\": <json.dumps(v, sort_keys=True)>,\n ...\n}" (no trailing newline).
std::string BopJsonObjectText(const std::vector<std::pair<std::string, nlohmann::json>>& members);
// The same for a top-level list: "[\n  <elem>,\n ...\n]".
std::string BopJsonListText(const std::vector<nlohmann::json>& elements);
// Python json.dumps(v, sort_keys=True) of one value: ", " and ": " separators.
std::string PythonJsonDumps(const nlohmann::json& v);

}  // namespace gtforge
