// The pose encoder (DESIGN.md §4.8b): a BopFrame -> one square crop per visible object with the
// camera the crop implies, its masks, pose and model points (the keypoint targets of PVNet /
// seed 002 come in part 2 from these arrays). With N kept objects, S = crop_size, P = points:
//   rgb           (N, S, S, 3) u8   bilinear crop of the frame's RGB image
//   mask_visib    (N, S, S) u8      0/1, nearest; mask (N, S, S) u8 too when the frame has masks
//   depth         (N, S, S) f32     millimetres, nearest (0 = none), when the frame's depth was read
//                                   (a crop or zoom changes K, not depth)
//   K             (N, 3, 3) f32     the crop's camera: crop_from_image * frame K
//   crop_from_image (N, 2, 3) f32   u' = a u + b, v' = c v + d (OpenCV pixel centres)
//   box           (N, 4) f32        the visible box [x, y, w, h] in crop pixels (w = max - min)
//   box_image     (N, 4) f32        the same box in the frame
//   pose          (N, 3, 4) f32     [R | t] cam_from_model, metres
//   obj_id, gt_id (N) i32;  visib_fract (N) f32 (-1 unknown)
//   model_points  (N, P, 3) f32     model-frame points, metres: vertex floor(i V / P) for i < P
//   keypoints_3d  (N, K, 3) f32     FPS keypoints + centre (`gtforge keypoints`), only when every
//                                   kept object's model has the same K > 0 of them
//   frame_K (3, 3) f32, image_size (2) i32 (H, W)
//   info: mirrored ("1" when the frame was flipped: model points and keypoints are mirrored,
//   x -> -x, so that pose and K project them onto the masks)
// The crop: the box's centre c (its visible box, else bbox_obj), side L = padding * (max(w, h)
// + 1) pixels (at least min_side), scale s = S / L; crop_from_image maps c to the crop centre
// ((S - 1) / 2) : u' = s (u - c_x) + (S - 1) / 2 (the zoom-in of CDPN / GDR-Net without its
// random jitter; use the augmentations for that). Objects with fewer than min_pixels visible
// pixels (or an unknown box) are left out; N may be 0.
#pragma once

#include <map>

#include "libdata/batch.h"
#include "libdata/bop_frame.h"
#include "libdata/image_warp.h"

namespace gtforge {

struct PoseEncoderOptions {
  int crop_size = 128;      // S
  double padding = 1.5;     // crop side / box side
  double min_side = 8;      // pixels
  int points = 1000;        // P
  int min_pixels = 1;       // visible pixels an object needs (counted on mask_visib when read)

  // Throws std::invalid_argument naming the bad option.
  void Check() const;
};

// The crop of a box (see above).
PixelMap CropFromImage(const PixelBox& box, const PoseEncoderOptions& options);

// Throws std::invalid_argument when a kept object has no model in `models` (naming the obj_id).
void EncodePose(const BopFrame& frame, const std::map<int, ObjectModel>& models, const PoseEncoderOptions& options,
                Batch& batch);

}  // namespace gtforge
