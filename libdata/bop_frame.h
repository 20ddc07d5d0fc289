// One annotated frame of a BOP / SIXD dataset in memory, as the training readers
// (formats/bop_dataset.h) fill it and the augmentations (libdata/augment.h) and encoders
// (libdata/pose_encoder.h, libdata/fruxel_encoder.h) take it. Metres for poses and model points;
// depth in millimetres as BOP stores it (depth_mm = png value * depth_scale). Boxes are
// [x, y, w, h] in OpenCV pixel coordinates with w = max - min (bop_toolkit's rule), doubles so
// that an augmented box keeps its exact position; -1 everywhere when unknown.
#pragma once

#include <Eigen/Core>
#include <array>
#include <optional>
#include <string>
#include <vector>

#include "libdata/fruxel_grid.h"
#include "libdata/image.h"
#include "libdata/rigid3.h"

namespace gtforge {

using PixelBox = std::array<double, 4>;  // x, y, w, h; w < 0: unknown

inline bool BoxKnown(const PixelBox& b) { return b[2] >= 0 && b[3] >= 0; }

// One scene_gt entry of the frame.
struct FrameObject {
  int obj_id = 0;
  int gt_id = 0;                            // index in the frame's scene_gt list
  Rigid3 cam_from_model;                    // metres
  PixelBox bbox_obj{-1, -1, -1, -1};        // gt_info bbox_obj (SIXD: obj_bb), unclipped
  PixelBox bbox_visib{-1, -1, -1, -1};      // gt_info bbox_visib, or from mask_visib when read
  double visib_fract = -1;                  // gt_info; -1 when unknown
  Image8 mask, mask_visib;                  // 0/1, frame size; empty when not read
};

struct BopFrame {
  std::string split;
  int scene_id = 0, im_id = 0;
  int width = 0, height = 0;                // image size (camera.json / camera.yml)
  Eigen::Matrix3d K = Eigen::Matrix3d::Identity();
  Image8 rgb;                               // RGB, 8 bit; empty when not read
  ImageF depth_mm;                          // 0 = no depth; empty when not read
  std::vector<FrameObject> objects;         // scene_gt order
  std::optional<FruxelVolume> fruxel;       // {scene}/fruxel/{im_id}.npy when read
  // A horizontal flip was applied (libdata/augment.h): the frame shows the mirror image of the
  // scene, so its poses hold for the mirrored models (x -> -x in the model frame).
  bool mirrored = false;
};

// The smallest box [x, y, w, h] (w = max - min) around the non-zero pixels; unknown when empty.
inline PixelBox MaskBox(const Image8& mask) {
  int x0 = mask.width, y0 = mask.height, x1 = -1, y1 = -1;
  for (int y = 0; y < mask.height; ++y)
    for (int x = 0; x < mask.width; ++x)
      if (mask.data[static_cast<size_t>(y) * mask.width + x]) {
        x0 = x < x0 ? x : x0, x1 = x > x1 ? x : x1;
        y0 = y < y0 ? y : y0, y1 = y > y1 ? y : y1;
      }
  if (x1 < 0) return {-1, -1, -1, -1};
  return {double(x0), double(y0), double(x1 - x0), double(y1 - y0)};
}

// A model as the pose encoder needs it: its points (the mesh vertices, metres, model frame) and,
// when `gtforge keypoints` wrote models/keypoints.json, the FPS keypoints followed by the centre.
struct ObjectModel {
  std::vector<Eigen::Vector3f> points;
  std::vector<Eigen::Vector3f> keypoints;  // empty when unknown
};

}  // namespace gtforge
