// PNG sheets of what the ImVoxelNet encoder produced, so a person can see that the targets are
// right:
//   RaySheet    up to 8 of the views (half size): each view's own sampled rays as yellow dots at
//               their feature pixels, and the rays of the other views as epipolar segments from
//               their first voxel (green) to their last voxel (red), projected into this view
//   ValidSheet  the valid-view count (mask M) as one Nx x Ny slice per z level (black = no view,
//               bright = all views), with the boxes' footprints outlined on the levels they span
#pragma once

#include "libdata/batch.h"
#include "libdata/image.h"
#include "libdata/imvoxel.h"

namespace gtforge {

Image8 RaySheet(const Batch& sample, int stride);
Image8 ValidSheet(const Batch& sample, const VoxelGridSpec& grid);

}  // namespace gtforge
