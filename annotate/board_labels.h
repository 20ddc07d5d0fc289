// Pose-label propagation for objects static on an ArUco board (DESIGN.md §4.2): every frame's
// cam_from_model = cam_from_board * board_from_model, and its BOP masks and gt_info rendered with
// the Embree renderer from those poses.
#pragma once

#include <vector>

#include "libdata/bop.h"
#include "libdata/camera.h"
#include "libdata/image.h"
#include "libdata/rigid3.h"
#include "render/ray_scene.h"

namespace gtforge {

struct BoardLabelOptions {
  // With captured depth, an object pixel is visible when the model surface is not behind the
  // captured surface by more than delta, or the capture has no depth there (bop_toolkit's
  // 'bop19' visibility rule). Without depth, visible = first hit among the labelled objects.
  double visib_delta_m = 0.015;
  int threads = 1;
};

struct BoardLabelFrame {
  std::vector<GtPose> gt;                  // one per object, in the scene's instance order
  std::vector<GtInfo> gt_info;
  std::vector<Image8> masks, masks_visib;  // 0/1
};

// `objects` holds the labelled objects only, each placed at world_from_model = board_from_model;
// `obj_ids` gives the obj_id of each instance. `captured_depth` (metres, 0 = none; may be null)
// must have the camera's size.
BoardLabelFrame LabelBoardFrame(const RayScene& objects, const std::vector<int>& obj_ids,
                                const PinholeCamera& camera, const Rigid3& cam_from_board,
                                const ImageF* captured_depth, const BoardLabelOptions& options);

}  // namespace gtforge
