// The BOP (scene-wise, BOP19+) part of `gtforge validate` (tools/pipelines/validate.h), in three
// steps: the annotation files (layout, schema, ids, rotations, intrinsics, depth_scale;
// validate_bop_files.cc), the models (models_info recomputed; validate_bop_models.cc) and every
// selected frame (images, masks, the re-render against depth and masks, gt_info recomputed;
// validate_bop_frames.cc). test_targets and --fix are in validate_bop.cc.
#pragma once

#include <array>
#include <filesystem>
#include <map>
#include <memory>
#include <optional>
#include <set>
#include <string>
#include <vector>

#include "libdata/bop.h"
#include "render/annotation_rerender.h"
#include "tools/pipelines/validate.h"
#include "tools/pipelines/validate_report.h"

namespace gtforge {

struct BopSceneOnDisk {
  std::string split;
  int scene_id = 0;
  std::filesystem::path dir;
  std::map<int, FrameCamera> camera;            // readable entries of scene_camera.json
  std::map<int, std::vector<GtPose>> gt;        // scene_gt.json (empty when unreadable)
  std::optional<std::map<int, std::vector<GtInfo>>> gt_info;  // scene_gt_info.json when readable
  bool gt_readable = false;
  std::map<int, std::string> rgb_ext;           // im_id -> "png" / "jpg" of the rgb file found
  bool has_depth = false, has_masks = false;    // depth/, mask/ + mask_visib/ folders exist
  std::map<int, std::vector<std::array<int, 4>>> obj_bb;  // SIXD gt.yml's obj_bb, same order as gt
};

struct BopOnDisk {
  std::filesystem::path root;
  DatasetLayout layout = DatasetLayout::kBop;   // kSixd: SIXD 2017 (YAML, no gt_info, no test targets)
  std::optional<BopCamera> camera;              // camera.json when readable
  std::optional<std::map<int, ModelInfo>> models_info;
  std::map<int, std::filesystem::path> model_files;  // obj_id -> models/obj_*.ply
  std::vector<BopSceneOnDisk> scenes;
  std::optional<std::vector<TestTarget>> test_targets;
  bool has_test_targets_file = false;
  std::vector<std::string> splits;
};

// The dataset's path of `p`, relative to root, for findings.
std::string RelPath(const BopOnDisk& d, const std::filesystem::path& p);

// Reads every annotation file it can, recording layout / schema / ids / rotation / intrinsics /
// depth_scale findings. Throws std::runtime_error only when `root` is not a folder at all.
BopOnDisk ReadBopAnnotations(const std::filesystem::path& root, DatasetLayout layout, FindingSink& sink);

// Ids across the scene's files (validate_bop_ids.cc); sets s.rgb_ext, has_depth, has_masks.
// `known_objects`: obj_ids with a model file and a models_info entry.
void CheckSceneIds(const BopOnDisk& d, BopSceneOnDisk& s, const std::set<int>& known_objects, FindingSink& sink);

// The loaded models: obj_id -> index in `library`.
struct BopModels {
  std::unique_ptr<MeshLibrary> library;
  std::map<int, int> mesh_of_obj;
  std::map<int, ModelInfo> recomputed;  // models_info recomputed from the meshes
};
// Loads models/obj_*.ply and compares models_info.json with the recomputed values.
BopModels CheckBopModels(const BopOnDisk& d, FindingSink& sink, int threads);

struct BopFrameRef {
  size_t scene = 0;  // index into BopOnDisk::scenes
  int im_id = 0;
};

struct FrameOutcome {
  FindingSink sink;
  std::optional<std::vector<GtInfo>> gt_info;  // recomputed, when the frame allowed it
  double badness = 0;                          // for the report's worst frames (0 = clean)
};

// All per-frame checks of one frame.
FrameOutcome CheckBopFrame(const BopOnDisk& d, const BopModels& models, const BopFrameRef& frame,
                           const ValidateOptions& options, int threads);

// The pictures of a frame for report.html: stored RGB with the re-rendered silhouettes outlined,
// and the depth difference (stored - rendered); empty images when the frame cannot be drawn.
struct FramePictures {
  Image8 overlay, depth_difference;
};
FramePictures DrawBopFrame(const BopOnDisk& d, const BopModels& models, const BopFrameRef& frame,
                           const ValidateOptions& options, int threads);

// A worst frame of the report, with its pictures.
struct BopFramePicture {
  std::string split;
  int scene_id = 0, im_id = 0;
  double badness = 0;
  FramePictures pictures;
};
using BopReportPictures = std::vector<BopFramePicture>;

// The BOP (or SIXD 2017) pass; fills `pictures` (when given) with the worst frames, at most
// options.html_frames. SIXD: gt.yml's obj_bb is compared with the recomputed bbox_obj (the
// gt_info check); there are no test targets.
ValidationReport RunValidateBop(const ValidateOptions& options, DatasetLayout layout, ProgressReporter& progress,
                                BopReportPictures* pictures);

}  // namespace gtforge
