// The plots of `gtforge eval pose` (internal to tools/pipelines/eval_pose*.cc).
#pragma once

#include <string>
#include <utility>
#include <vector>

#include "tools/pipelines/eval_pose.h"

namespace gtforge {

// (file name, PNG bytes): recall_{vsd,mssd,mspd}.png and add_hist_obj_{id:06d}.png.
std::vector<std::pair<std::string, std::string>> PosePlots(
    const EvalPoseReport& report, const PoseEvalModels& models,
    const std::vector<std::vector<std::vector<PosePairErrors>>>& errors);

}  // namespace gtforge
