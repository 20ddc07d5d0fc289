// `gtforge decode`, inputs: the BOP dataset (camera, models with their keypoints, scenes) and the
// network's maps.
//
// Maps on disk (MAPS_DIR), one float32 npy per instance, C order:
//   MAPS_DIR/{scene_id:06d}/{im_id:06d}_{gt_id:06d}.npy   (gt_id: the index in scene_gt.json)
//   distance decoder: shape (H, W, 1 + N): channel 0 the mask (> 0.5 = the object), channel
//                     1 + k the distance in pixels from the pixel centre to keypoint k;
//   vector decoder:   shape (H, W, 1 + 2N): channel 0 the mask, channels 1 + 2k, 2 + 2k the unit
//                     vector (du, dv) towards keypoint k (PVNet's vertex layout, x first).
// H, W are camera.json's; N = K + 1 keypoints in keypoints.json order (K FPS points, the centre).
// An instance without a file is not decoded (counted).
#pragma once

#include <filesystem>
#include <map>
#include <memory>
#include <string>
#include <vector>

#include "libdata/bop.h"
#include "libdata/image.h"
#include "libdata/keypoint_targets.h"
#include "libdata/mesh.h"
#include "libdata/pose_error.h"
#include "tools/pipelines/progress.h"

namespace gtforge {

struct DecodeModel {
  TriangleMesh mesh;                        // metres
  std::vector<Eigen::Vector3d> keypoints;   // N = K + 1, metres; empty: none known
  std::shared_ptr<const PosePoints> vertices;  // for ADD
  double diameter = 0;                      // metres
};

struct DecodeFrame {
  int scene_id = 0, im_id = 0;
  std::filesystem::path scene_dir;
  FrameCamera camera;
  std::vector<GtPose> gt;
  std::vector<GtInfo> gt_info;  // empty when the scene has no scene_gt_info.json
};

struct DecodeDataset {
  BopCamera camera;
  std::map<int, DecodeModel> models;  // every obj_id of models_info.json
  std::vector<DecodeFrame> frames;    // (scene_id, im_id) order
  std::string keypoints_source;       // the file read, or "computed (k = 8)"
};

// Throws std::runtime_error naming the file on bad input.
DecodeDataset ReadDecodeDataset(const std::filesystem::path& dataset, const std::string& split,
                                const std::filesystem::path& keypoints_path, ProgressReporter& progress);

std::filesystem::path InstanceMapsPath(const std::filesystem::path& maps_dir, int scene_id, int im_id, int gt_id);

// Reads one maps file (layout above) for `keypoints` keypoints; throws std::runtime_error naming
// the file and the expected shape or dtype. Values are not checked here (the decoder reports
// non-finite ones as a skip).
KeypointMaps ReadInstanceMaps(const std::filesystem::path& path, int width, int height, int keypoints,
                              bool distances);

// The mask_visib of an instance (1 = object) and the depth in metres (empty when the frame has
// no depth file).
Image8 ReadVisibleMask(const DecodeFrame& frame, int gt_id);
ImageF ReadDepthMetres(const DecodeFrame& frame);

}  // namespace gtforge
