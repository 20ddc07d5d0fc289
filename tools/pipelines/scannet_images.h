// `gtforge scannet images`: ScanNet `.sens` streams -> the posed-image layout of mmdet3d's
// data/scannet/extract_posed_images.py (read by ImVoxelNet), with a reproducible frame choice,
// invalid poses dropped, optional depth PNGs and a JSON index per scene (DESIGN.md §3.3):
//   OUT/{scene}/{i:05d}.jpg, {i:05d}.txt (camera_to_world), intrinsic.txt, {i:05d}.png (depth),
//   index.json
// Every .sens is read once for its poses before anything is written (a truncated file fails
// first); scene folders are staged and published together (StagedParts).
#pragma once

#include <cstdint>
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include "formats/scannet_io.h"
#include "tools/pipelines/progress.h"
#include "tools/pipelines/shards.h"

namespace gtforge {

// Which valid frames to export: every `every`-th .sens frame index when every > 0, else a seeded
// subset of `frames` of them, drawn from (seed, scene) (all when frames == 0 or there are fewer).
struct ScannetFrameRule {
  size_t frames = 300;
  uint64_t seed = 0;
  size_t every = 0;
};

struct ScannetImagesOptions {
  std::vector<ScannetScanFolder> scans;
  std::filesystem::path output;
  ScannetFrameRule rule;
  bool depth = false;  // also {i:05d}.png, uint16 in depth_shift units
  // Decode every exported JPEG fully (any libjpeg warning an error); by default each JPEG's
  // marker structure is walked through to EOI, which catches truncation but not damaged pixels.
  bool decode_jpeg = false;
  int threads = 1;
  bool overwrite = false;
  std::optional<Shard> shard;
  std::string rerun_command;  // with a shard: the command that re-runs one, without -o and --shard
};

struct ScannetImagesScene {
  std::string scene;
  uint64_t sens_frames = 0, invalid_poses = 0;
  size_t images = 0;            // written
  std::string axis_align_note;  // empty when {scene}.txt has an axisAlignment
};

std::vector<ScannetImagesScene> RunScannetImages(const ScannetImagesOptions& options,
                                                 ProgressReporter& progress = SilentProgress());

}  // namespace gtforge
