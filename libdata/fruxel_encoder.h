// The fruxel encoder (Z-GAN, seed 001; DESIGN.md §3.2, §4.8b): a BopFrame with its fruxel volume
// -> the image and the volume as the target. With an H x W image and an H' x W' x D grid
// (H' = H / f, W' = W / f):
//   image        (H, W, 3) u8       the frame's RGB image (after the augmentations)
//   fruxel       (H', W', D) u8     occupancy 0/1 (target kOccupancy: label != 0; a fraction
//                                   volume counts from 128, i.e. half the rays inside), or
//                (H', W', D) u16    the volume's labels (target kLabels: instance gt_id + 1,
//                                   class obj_id, fraction 0..255, as `gtforge fruxel` wrote them)
//   front_depth  (H', W') f32       camera depth of the frontmost occupied slice's centre
//                                   (libdata/fruxel_convert.h FruxelDepth), 0 = empty column
//   K (3, 3) f32 of the image; fruxel_K (3, 3) f32 of the column grid (FruxelGrid::ColumnCamera:
//   pixel (i, j) of it is column (i, j)); fruxel_range (3) f32 z_near, z_far, slice thickness
//   info: labels (occupancy|instance|class|fraction), target, mirrored
// The layout is Z-GAN's FruxelModels/<name>.npy: (H, W, D), slice 0 nearest.
#pragma once

#include "libdata/batch.h"
#include "libdata/bop_frame.h"

namespace gtforge {

struct FruxelEncoderOptions {
  enum class Target { kOccupancy, kLabels } target = Target::kOccupancy;
};

// Throws std::invalid_argument when the frame has no volume or its grid is not the image's.
void EncodeFruxel(const BopFrame& frame, const FruxelEncoderOptions& options, Batch& batch);

}  // namespace gtforge
