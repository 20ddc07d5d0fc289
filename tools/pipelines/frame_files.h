// The image files of one rendered frame of `gtforge render` (BOP or SIXD layout): where each
// goes and how its bytes are made, so the writer, the pipelined frame loop and `bench render`
// share one list (and the bench can time every encoder on its own).
#pragma once

#include <filesystem>
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "formats/dataset_paths.h"
#include "libdata/scene_spec.h"
#include "tools/pipelines/dataset_generator.h"

namespace gtforge {

struct FrameFile {
  const char* kind;                     // "rgb", "depth", "depth_exr", "normal", "mask", "mask_visib"
  std::filesystem::path path;
  std::function<std::string()> encode;  // the file's bytes
};

// rgb, depth, the spec's extras (depth_exr, normal) and per gt entry mask then mask_visib, in
// that order. The encoders share ownership of `frame`.
std::vector<FrameFile> FrameImageFiles(const DatasetPaths& paths, const std::filesystem::path& scene_dir,
                                       int im_id, std::shared_ptr<const RenderedFrame> frame,
                                       RgbFormat rgb_format, const RenderSpec& render, double depth_scale);

// Encodes and writes every file (each atomically) on `threads` threads.
void WriteFrameFiles(const std::vector<FrameFile>& files, int threads);

}  // namespace gtforge
