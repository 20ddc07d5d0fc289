// test_targets_bop19.json entries of one image (DESIGN.md §3.1): per obj_id, the number of its
// instances with visib_fract >= 0.1 (BOP19's visibility threshold), objects with none left out;
// in obj_id order.
#pragma once

#include <vector>

#include "libdata/bop.h"

namespace gtforge {

inline constexpr double kTestTargetMinVisibFract = 0.1;

// `gt` and `gt_info` are the image's scene_gt and scene_gt_info lists (same order and length).
std::vector<TestTarget> TestTargetsOfImage(int scene_id, int im_id, const std::vector<GtPose>& gt,
                                           const std::vector<GtInfo>& gt_info);

}  // namespace gtforge
