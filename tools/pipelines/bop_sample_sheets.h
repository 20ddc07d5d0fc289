// PNG sheets of what the pose and fruxel encoders produced (`gtforge sample --show`):
//   PoseSheet    every crop (up to 24, 4 per row, shown at >= 128 px): the visible mask tinted,
//                the visible box (green), and the model points projected with the crop's K and
//                pose (yellow dots), labelled "obj O gt G": the dots must cover the object
//   FruxelSampleSheet  formats/fruxel_sheet.h's contact sheet of the sample's volume: the image,
//                the front depth, and 8 slices spread over the occupied range
#pragma once

#include "libdata/batch.h"
#include "libdata/image.h"

namespace gtforge {

Image8 PoseSheet(const Batch& sample);
Image8 FruxelSampleSheet(const Batch& sample);

}  // namespace gtforge
