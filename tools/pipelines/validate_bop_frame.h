// validate, BOP: what the per-frame checks share (validate_bop_frames.cc: the re-render and
// gt_info; validate_bop_images.cc: the frame's images and masks read and checked). Internal to
// those two files.
#pragma once

#include <optional>
#include <string>
#include <vector>

#include "tools/pipelines/validate_bop.h"

namespace gtforge {

std::string Printf(const char* fmt, ...) __attribute__((format(printf, 1, 2)));

struct FrameContext {
  const BopOnDisk& d;
  const BopSceneOnDisk& s;
  int im_id;
  FindingSink& sink;
  Finding Make(const std::string& check, const std::filesystem::path& file, const std::string& message, int gt = -1,
               Severity severity = Severity::kError) const {
    Finding f = MakeFinding(check, RelPath(d, file), message, severity);
    f.scene_id = s.scene_id, f.im_id = im_id, f.gt_id = gt;
    if (gt >= 0 && gt < static_cast<int>(s.gt.at(im_id).size())) f.obj_id = s.gt.at(im_id)[gt].obj_id;
    return f;
  }
  std::string Where(int gt = -1) const {
    return "scene " + std::to_string(s.scene_id) + " im " + std::to_string(im_id) + (gt >= 0 ? " gt " + std::to_string(gt) : "");
  }
};

// The frame's rgb (8-bit, camera size), depth in metres (value * depth_scale mm) and one mask as
// 0/1, each after its checks (complete file, size, bit depth, mask values 0/255); nullopt when
// absent (the ids check reports that) or failing.
std::optional<Image8> ReadRgb(const FrameContext& c, int W, int H);
std::optional<ImageF> ReadDepth(const FrameContext& c, int W, int H, double depth_scale);
std::optional<Image8> ReadMask(const FrameContext& c, const std::filesystem::path& path, int W, int H, int gt);

// mask_visib inside mask, and the mask_visib of one image disjoint.
void CheckMaskRelations(const FrameContext& c, const std::vector<std::optional<Image8>>& mask,
                        const std::vector<std::optional<Image8>>& visib);

}  // namespace gtforge
