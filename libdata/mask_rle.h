// Binary masks as COCO run-length encodings (pycocotools' maskApi RLE), in memory: runs over the
// pixels in column-major order (x slowest, y fastest: numpy's order='F'), alternating 0s and 1s
// and starting with a (possibly empty) run of 0s. Areas, intersections and IoU work on the runs
// directly, as pycocotools' rleArea / rleIou do, so no bitmap is ever unpacked.
#pragma once

#include <cstdint>
#include <vector>

namespace gtforge {

struct MaskRle {
  int height = 0, width = 0;
  std::vector<uint32_t> counts;  // run lengths; their sum is height * width
};

// The RLE of a row-major mask (`width` x `height` bytes, non-zero = in the mask).
MaskRle RleFromRowMajor(const uint8_t* mask, int width, int height);
// The row-major 0/1 bytes of `rle`.
std::vector<uint8_t> RleToRowMajor(const MaskRle& rle);

// Pixels in the mask: the sum of the odd-indexed runs.
long long RleArea(const MaskRle& rle);
// Pixels in both masks (same size; throws std::invalid_argument otherwise).
long long RleIntersection(const MaskRle& a, const MaskRle& b);

// |a and b| / |a or b| given the areas; 0 when both masks are empty (the union is empty). This
// is pycocotools' iou for iscrowd = 0, and clean-pvnet's mask IoU except that its 0/0 is NaN
// (which fails its `iou > 0.7` just as 0 does).
double RleIou(const MaskRle& a, long long area_a, const MaskRle& b, long long area_b);

}  // namespace gtforge
