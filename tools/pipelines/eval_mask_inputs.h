// `gtforge eval mask`, step 1: the target images of a BOP split with their GT mask_visib, and
// the predicted masks, read and checked (docs/eval_mask.md). Predictions are either
//   - a folder mirroring the split: PRED/{scene_id:06d}/mask_visib/{im_id:06d}_{gt_id:06d}.png,
//     one 0/255 PNG per GT instance (no score: each non-empty PNG is a detection of its GT's
//     object with score 1), or
//   - a BOP/COCO segmentation results JSON (formats/coco_results_io.h), scored detections.
#pragma once

#include <filesystem>
#include <string>
#include <vector>

#include "libdata/mask_rle.h"
#include "tools/pipelines/progress.h"

namespace gtforge {

struct MaskEvalGt {
  int gt_id = 0, obj_id = 0;
  double visib_fract = 0;
  bool target = false;  // a valid bop19 target (ValidTargetGts): scored per instance
  MaskRle mask;         // mask_visib
  long long area = 0;
  int png_det = -1;     // PNG predictions: the index of this GT's detection in `dets` (-1: none)
};

struct MaskEvalDetection {
  int obj_id = 0;
  double score = 1;
  MaskRle mask;
  long long area = 0;
  int source = 0;  // the JSON list index, or the gt_id of a PNG
};

struct MaskEvalImage {
  int scene_id = 0, im_id = 0;
  std::vector<MaskEvalGt> gts;
  std::vector<MaskEvalDetection> dets;  // in input order (JSON list order; PNGs by gt_id)
};

struct MaskEvalCounts {
  long long pred_entries = 0;        // JSON entries or PNG files found
  long long evaluated = 0;           // detections of target images
  long long image_not_a_target = 0;  // entries of a split image without targets (skipped)
  long long missing_png = 0;         // GT instances of target images without a PNG (IoU 0)
  long long empty_png = 0;           // all-zero PNGs (no detection; IoU 0)
  double mean_time_per_image = -1;   // JSON `time` averaged over images when every entry has one >= 0
};

struct MaskEvalInputs {
  std::string pred_format;       // "png" or "coco_rle"
  std::string targets_source;
  int width = 0, height = 0;     // camera.json
  std::vector<int> obj_ids;      // models_info.json: the COCO categories
  std::vector<MaskEvalImage> images;  // target images, by (scene_id, im_id)
  MaskEvalCounts counts;
};

// Reads DATASET/camera.json, models/models_info.json, the targets (tools/pipelines/eval_targets.h),
// every GT mask_visib of the target images, and the predictions (`pred`: a folder of PNGs or a
// JSON file). Throws std::runtime_error naming the file and field for: a mask of the wrong size
// or not 0/255 single-channel, malformed RLE (formats/coco_rle.h), a result or PNG for a scene,
// image or gt_id not in the split, a category_id that is not an object of models_info.json.
MaskEvalInputs ReadMaskEvalInputs(const std::filesystem::path& dataset, const std::string& split,
                                  const std::filesystem::path& pred, const std::filesystem::path& targets, int threads,
                                  ProgressReporter& progress);

// A stored 0/255 single-channel mask PNG of width x height as an RLE; throws naming the file for
// another size, channel count or value (reports the first pixel that is neither 0 nor 255).
MaskRle ReadMaskPngRle(const std::filesystem::path& path, int width, int height);

}  // namespace gtforge
