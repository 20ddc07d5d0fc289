// An ImVoxelNet training dataset over ScanNet-style posed images (formats/multiview_io.h): sample
// i of epoch e is scene i with n views drawn by MultiViewPipeline's rule (libdata/sampler.h,
// from (seed, e, i)), its images decoded and resized as ImVoxelNet's pipeline does (Resize to fit
// 640x480 keeping the ratio, Pad to 480x640, RGB uint8, not normalised), the encoder's arrays
// (libdata/imvoxel_encoder.h) and the boxes. Arrays added here:
//   images  (n, pad_h, pad_w, 3) u8   view_ids (n) i32 (indices into the scene's frames)
//   img_shape (2) i32  resized h, w before padding; ori_shape (2) i32  stored h, w
//   boxes (M, 6) f32  gt_boxes_upright_depth (cx, cy, cz, dx, dy, dz), aligned frame
//   labels (M) i32    class index 0..17 (ImVoxelNet's gt_labels_3d); M = 0 without a boxes folder
// Same (seed, epoch, index) -> byte-identical arrays, for any thread count.
#pragma once

#include <cstddef>
#include <cstdint>
#include <vector>

#include "formats/multiview_io.h"
#include "libdata/batch.h"
#include "libdata/imvoxel_encoder.h"

namespace gtforge {

struct ImVoxelDatasetOptions {
  MultiViewDatasetOptions data;
  ImVoxelEncoderOptions encoder;
  size_t views = 20;  // n_images (20 train / 50 test in ImVoxelNet's configs)
  int stride = 4;
  int fit_width = 640, fit_height = 480, pad_width = 640, pad_height = 480;
  bool images = true;  // decode the images (false: cameras, targets and boxes only)
  uint64_t seed = 0;
  int threads = 1;     // image decoding
};

class ImVoxelDataset {
 public:
  explicit ImVoxelDataset(ImVoxelDatasetOptions options);  // reads every scene's index
  size_t size() const { return scenes_.size(); }
  const std::vector<MultiViewScene>& scenes() const { return scenes_; }
  const ImVoxelDatasetOptions& options() const { return options_; }
  // Throws std::out_of_range for a bad index, std::runtime_error naming the file on bad input
  // (an image whose size differs from the scene's).
  Batch Get(size_t index, uint64_t epoch) const;

 private:
  ImVoxelDatasetOptions options_;
  std::vector<MultiViewScene> scenes_;
};

}  // namespace gtforge
