// `gtforge render --layout scannet`: every generated scene as a raw ScanNet V2 scan (DESIGN.md
// §3.3), so the ScanNet tools (scannet export, scannet images, boxes) and ScanNet training code
// run on synthetic data unchanged:
//   OUT/scans/scene{first+i:04d}_00/
//     {scene}_vh_clean_2.ply                 every object, distractor and the support plane, in
//                                            the scan (raw) frame; vertex colours; binary
//     {scene}_vh_clean_2.0.010000.segs.json  one segment per mesh instance (its index in the scene)
//     {scene}.aggregation.json               one segGroup per annotated object, objectId 0..K-1
//                                            in placement order, label = its model's scannet_label
//                                            (distractors and the support plane are unannotated)
//     {scene}.txt                            axisAlignment A (axisAlignment · p_raw = p_world; a
//                                            yaw uniform in [0, 2pi) and a translation uniform in
//                                            [-2, 2] x [-2, 2] x [-0.5, 0.5] m, drawn from
//                                            (seed, scene)), image sizes and intrinsics
//     {scene}.sens                           the rendered frames: JPEG colour (quality 95), uint16
//                                            depth in mm (depthShift 1000), camera_to_world in the
//                                            raw frame (A^-1 · world_from_cam), colour and depth
//                                            sharing the spec camera's size and K
//   OUT/scannetv2_train.txt                  the scene names
//   OUT/scannetv2-labels.combined.tsv        a copy of the labels tsv the labels were checked with
#pragma once

#include <array>
#include <filesystem>
#include <string>

#include "tools/pipelines/dataset_generator.h"

namespace gtforge {

struct ScannetRenderOptions {
  std::filesystem::path output;
  std::filesystem::path labels_tsv;  // every model's scannet_label must be a raw_category in it
  int first_scene = 0;               // scene names start at scene{first_scene:04d}_00
  int threads = 1;
  bool overwrite = false;            // replace existing scans of the same names
};

// "scene0012_00" for 12.
std::string ScannetSceneName(int index);

// The axisAlignment (row-major 4x4) of a generated scene: deterministic in (seed, scene_id).
std::array<double, 16> SyntheticAxisAlignment(uint64_t seed, int scene_id);

// Checks the models' labels against the tsv, plans every scene, then writes all scans into a
// staging folder under OUT and moves them into place only when all succeeded (StagedParts:
// --overwrite replaces only scans and files gtforge wrote). Throws naming the
// spec field or file on bad input (nothing is written then).
GenerationSummary RenderScannetScans(const DatasetGenerator& generator, const ScannetRenderOptions& options,
                                     ProgressReporter& progress = SilentProgress());

}  // namespace gtforge
