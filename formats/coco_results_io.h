// BOP challenge 2D segmentation results (DESIGN.md §3.4b; bop_toolkit's eval_bop22_coco.py reads
// them): a JSON list of {scene_id, image_id, category_id, score, segmentation: {size: [h, w],
// counts}, time, bbox}, counts either a compressed RLE string (formats/coco_rle.h) or a list of
// run lengths. `bbox` is not used; other keys are ignored as pycocotools' loadRes ignores them.
#pragma once

#include <filesystem>
#include <string>
#include <vector>

#include "libdata/mask_rle.h"

namespace gtforge {

struct CocoSegmentationResult {
  int scene_id = 0, image_id = 0, category_id = 0;
  double score = 0;
  MaskRle mask;
  double time = -1;  // seconds per image, -1 unknown
  int index = 0;     // position in the file's list
};

// Throws std::runtime_error "<file>: [i].field: expected ..." for a malformed entry: a missing
// field, ids that are not non-negative integers, a score that is not finite, a polygon
// segmentation, a size that is not two positive integers, counts that are malformed or do not
// sum to h * w.
std::vector<CocoSegmentationResult> ReadCocoSegmentationResults(const std::filesystem::path& path);

// The JSON text of `results` (compressed string counts, or lists when `compressed` is false);
// the bbox written is the mask's [x, y, w, h] ([0, 0, 0, 0] when empty).
std::string CocoSegmentationResultsJson(const std::vector<CocoSegmentationResult>& results, bool compressed = true);

}  // namespace gtforge
