#include "formats/coco_results_io.h"

#include <algorithm>
#include <cmath>
#include <nlohmann/json.hpp>
#include <stdexcept>

#include "formats/coco_rle.h"
#include "formats/json_reader.h"

namespace gtforge {

namespace {

constexpr long long kMaxSide = 1 << 16;

MaskRle ReadSegmentation(const JsonRef& seg) {
  if (seg.value().is_array())
    seg.Fail("polygon segmentations are not supported; expected an RLE object {\"size\": [h, w], \"counts\": ...}");
  seg.ExpectObject();
  const JsonRef size = seg["size"];
  if (size.ArraySize() != 2) size.Expected("[height, width]");
  const int h = size[0].IntIn(1, kMaxSide), w = size[1].IntIn(1, kMaxSide);
  const JsonRef counts = seg["counts"];
  if (counts.value().is_string()) return DecodeCocoRleString(counts.String(), h, w, counts.Where());
  if (!counts.value().is_array()) counts.Expected("a compressed RLE string or a list of run lengths");
  std::vector<long long> runs;
  for (size_t i = 0; i < counts.ArraySize(); ++i) runs.push_back(counts[i].IntIn(0, static_cast<long long>(h) * w));
  return CocoRleFromCounts(runs, h, w, counts.Where());
}

// [x, y, w, h] of the mask's pixels (pycocotools' toBbox), all 0 when empty.
std::vector<int> MaskBox(const MaskRle& rle) {
  int x0 = rle.width, y0 = rle.height, x1 = -1, y1 = -1;
  long long pos = 0;
  for (size_t k = 0; k < rle.counts.size(); ++k) {
    const long long end = pos + rle.counts[k];
    if (k % 2 == 1 && end > pos) {
      const int xa = static_cast<int>(pos / rle.height), xb = static_cast<int>((end - 1) / rle.height);
      x0 = std::min(x0, xa);
      x1 = std::max(x1, xb);
      y0 = std::min(y0, xa == xb ? static_cast<int>(pos % rle.height) : 0);
      y1 = std::max(y1, xa == xb ? static_cast<int>((end - 1) % rle.height) : rle.height - 1);
    }
    pos = end;
  }
  if (x1 < 0) return {0, 0, 0, 0};
  return {x0, y0, x1 - x0 + 1, y1 - y0 + 1};
}

}  // namespace

std::vector<CocoSegmentationResult> ReadCocoSegmentationResults(const std::filesystem::path& path) {
  const nlohmann::json root = ParseJsonFile(path);
  const JsonRef list(root, path.string());
  if (!root.is_array()) list.Expected("a list of segmentation results");
  std::vector<CocoSegmentationResult> out;
  out.reserve(root.size());
  for (size_t i = 0; i < root.size(); ++i) {
    const JsonRef e = list[i];
    e.ExpectObject();
    CocoSegmentationResult r;
    r.index = static_cast<int>(i);
    r.scene_id = e["scene_id"].IntIn(0, 1LL << 30);
    r.image_id = e["image_id"].IntIn(0, 1LL << 30);
    r.category_id = e["category_id"].IntIn(0, 1LL << 30);
    r.score = e["score"].NumberIn(-1e300, 1e300);
    r.mask = ReadSegmentation(e["segmentation"]);
    if (auto t = e.Find("time")) r.time = t->NumberIn(-1, 1e9);
    out.push_back(std::move(r));
  }
  return out;
}

std::string CocoSegmentationResultsJson(const std::vector<CocoSegmentationResult>& results, bool compressed) {
  nlohmann::json list = nlohmann::json::array();
  for (const CocoSegmentationResult& r : results) {
    nlohmann::json seg = {{"size", {r.mask.height, r.mask.width}}};
    if (compressed) seg["counts"] = EncodeCocoRleString(r.mask);
    else seg["counts"] = r.mask.counts;
    list.push_back({{"scene_id", r.scene_id}, {"image_id", r.image_id}, {"category_id", r.category_id},
                    {"score", r.score}, {"bbox", MaskBox(r.mask)}, {"segmentation", seg}, {"time", r.time}});
  }
  return list.dump() + "\n";
}

}  // namespace gtforge
