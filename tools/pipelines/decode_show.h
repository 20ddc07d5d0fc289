// `gtforge decode --show DIR`: one PNG per image with decoded instances,
// {scene_id:06d}_{im_id:06d}.png: the colour image (grey when there is none) with, per instance,
// the model's vertices projected at the decoded pose (blue dots), the voting spread of each
// keypoint (the 2-sigma ellipse of its covariance, yellow), the GT keypoint projections (green
// crosses) and the decoded keypoints (red circles).
#pragma once

#include <filesystem>
#include <vector>

#include "tools/pipelines/decode.h"
#include "tools/pipelines/decode_inputs.h"

namespace gtforge {

void WriteDecodeOverlays(const std::filesystem::path& dir, const DecodeDataset& dataset,
                         const std::vector<DecodedInstance>& instances, int threads);

}  // namespace gtforge
