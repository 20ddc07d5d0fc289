// The BOP dataset model in memory (metres; formats/ converts to the files' millimetres).
#pragma once

#include <Eigen/Core>
#include <array>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include "libdata/camera.h"
#include "libdata/rigid3.h"

namespace gtforge {

// camera.json: the dataset-wide camera.
struct BopCamera {
  PinholeCamera camera;
  double depth_scale = 1.0;  // depth_mm = png value * depth_scale
};

// One entry of scene_camera.json.
struct FrameCamera {
  Eigen::Matrix3d K = Eigen::Matrix3d::Identity();
  double depth_scale = 1.0;
  std::optional<Rigid3> cam_from_world;  // cam_R_w2c / cam_t_w2c
};

// One entry of scene_gt.json.
struct GtPose {
  int obj_id = 0;
  Rigid3 cam_from_model;
};

// One entry of scene_gt_info.json (bop_toolkit calc_gt_info.py rules).
struct GtInfo {
  std::array<int, 4> bbox_obj{-1, -1, -1, -1};    // x, y, w, h with w = max - min; unclipped
  std::array<int, 4> bbox_visib{-1, -1, -1, -1};  // of mask_visib
  int px_count_all = 0;    // whole silhouette, including the part outside the image
  int px_count_valid = 0;  // silhouette pixels inside the image with depth > 0
  int px_count_visib = 0;  // pixels of mask_visib
  double visib_fract = 0;  // px_count_visib / px_count_all, 0 when px_count_all = 0
};

struct ContinuousSymmetry {
  Eigen::Vector3d axis = Eigen::Vector3d::UnitZ();
  Eigen::Vector3d offset = Eigen::Vector3d::Zero();  // metres
};

// One entry of models_info.json.
struct ModelInfo {
  double diameter = 0;                        // metres, largest vertex-vertex distance
  Eigen::Vector3d min = Eigen::Vector3d::Zero();   // metres
  Eigen::Vector3d size = Eigen::Vector3d::Zero();  // metres
  std::vector<Eigen::Matrix4d> symmetries_discrete;  // translation part in metres
  std::vector<ContinuousSymmetry> symmetries_continuous;
};

// All annotation files of one scene folder, keyed by im_id.
struct BopScene {
  int scene_id = 0;
  std::map<int, FrameCamera> camera;
  std::map<int, std::vector<GtPose>> gt;
  std::map<int, std::vector<GtInfo>> gt_info;  // same order as gt
};

struct TestTarget {
  int scene_id = 0, im_id = 0, obj_id = 0, inst_count = 0;
};

// Which on-disk convention to write or read.
enum class DatasetLayout { kBop, kSixd };

}  // namespace gtforge
