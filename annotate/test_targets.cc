#include "annotate/test_targets.h"

#include <map>

namespace gtforge {

std::vector<TestTarget> TestTargetsOfImage(int scene_id, int im_id, const std::vector<GtPose>& gt,
                                           const std::vector<GtInfo>& gt_info) {
  std::map<int, int> visible_per_obj;
  for (size_t g = 0; g < gt.size() && g < gt_info.size(); ++g)
    if (gt_info[g].visib_fract >= kTestTargetMinVisibFract) ++visible_per_obj[gt[g].obj_id];
  std::vector<TestTarget> out;
  for (const auto& [obj_id, count] : visible_per_obj) out.push_back({scene_id, im_id, obj_id, count});
  return out;
}

}  // namespace gtforge
