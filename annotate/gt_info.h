// scene_gt_info.json entries from rendered buffers, by bop_toolkit's calc_gt_info.py rules
// (DESIGN.md §3.1). For synthetic frames the first hit per pixel is known, so mask_visib is the
// exact set of pixels whose first hit is the object.
#pragma once

#include "libdata/bop.h"
#include "libdata/image.h"
#include "render/renderer.h"

namespace gtforge {

// 0/1 mask of the pixels whose first hit is `instance`.
Image8 VisibleMask(const ImageI& instance_map, int instance);

// gt_info of one object from its full silhouette, its visible mask and the frame's depth.
GtInfo ComputeGtInfo(const Silhouette& full, const Image8& visible_mask, const ImageF& depth);

}  // namespace gtforge
