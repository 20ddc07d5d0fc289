#include "annotate/gt_info.h"

#include <algorithm>
#include <climits>

namespace gtforge {

Image8 VisibleMask(const ImageI& instance_map, int instance) {
  Image8 mask(instance_map.width, instance_map.height, 1, 0);
  for (size_t i = 0; i < instance_map.data.size(); ++i) mask.data[i] = instance_map.data[i] == instance;
  return mask;
}

GtInfo ComputeGtInfo(const Silhouette& full, const Image8& visible, const ImageF& depth) {
  GtInfo info;
  info.px_count_all = static_cast<int>(full.count_all);
  int min_x = INT_MAX, min_y = INT_MAX, max_x = INT_MIN, max_y = INT_MIN;
  for (int y = 0; y < visible.height; ++y) {
    for (int x = 0; x < visible.width; ++x) {
      if (full.mask.at(x, y) && depth.at(x, y) > 0) ++info.px_count_valid;
      if (!visible.at(x, y)) continue;
      ++info.px_count_visib;
      min_x = std::min(min_x, x);
      max_x = std::max(max_x, x);
      min_y = std::min(min_y, y);
      max_y = std::max(max_y, y);
    }
  }
  info.visib_fract = info.px_count_all > 0 ? double(info.px_count_visib) / info.px_count_all : 0.0;
  if (info.px_count_visib > 0) {  // bop_toolkit leaves both boxes at -1 for invisible objects
    info.bbox_obj = {full.min_x, full.min_y, full.max_x - full.min_x, full.max_y - full.min_y};
    info.bbox_visib = {min_x, min_y, max_x - min_x, max_y - min_y};
  }
  return info;
}

}  // namespace gtforge
