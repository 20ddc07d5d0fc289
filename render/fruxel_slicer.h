// Fruxel volumes by all-hits ray casting (DESIGN.md §3.2): per fruxel column, the inside
// intervals of every object along the column's ray(s) from the camera centre are cut into slices.
//
// The scene must be in the camera frame (world = camera: instances at cam_from_model, camera at
// the origin looking down +z), so the ray parameter is camera depth.
//
// XY rules:
// - kCenter: one ray through the column centre (libdata/fruxel_grid.h).
// - kSupersample: S x S rays per column at the centres of an S x S split of the column's pixel
//   block, u = f i - 0.5 + (a + 0.5) f / S. A cell is occupied when at least half of the rays
//   occupy it (it then takes the most frequent non-zero label, ties to the smaller label), or,
//   with store_fraction, holds round(255 * occupied rays / S^2) (kind kFraction).
// Z tests, for one ray and one inside interval (t_in, t_out) with t_out > t_in:
// - kOverlap (default, the rule): slice k is marked when the interval overlaps its depth
//   range [z_n + k s_z, z_n + (k + 1) s_z).
// - kMidpoint: slice k is marked when its centre depth z_n + (k + 0.5) s_z lies in [t_in, t_out):
//   exactly a point-in-mesh test at the cell centres along the ray.
// Where intervals of several instances share a cell, the lowest instance index wins.
// Zero-length intervals (rays touching an edge or vertex) mark nothing.
#pragma once

#include <cstdint>
#include <vector>

#include "libdata/fruxel_grid.h"
#include "render/all_hits.h"

namespace gtforge {

struct FruxelOptions {
  enum class Rule { kCenter, kSupersample } rule = Rule::kCenter;
  enum class ZTest { kOverlap, kMidpoint } z_test = ZTest::kOverlap;
  int samples = 2;              // S for kSupersample
  bool store_fraction = false;  // kSupersample: fractions (kind kFraction) instead of labels
  FruxelLabels labels = FruxelLabels::kOccupancy;  // kOccupancy, kInstance or kClass
  // Label per RayScene instance for kInstance / kClass; 0 leaves the instance out. Empty:
  // instance index + 1 for kInstance (required for kClass).
  std::vector<uint16_t> instance_labels;
  // Instances whose mesh bounds no volume (sliced with --open-mesh drop): unclosed crossings are
  // dropped at both ends, the origin is never taken to be inside them (AllHitsScene::Query).
  std::vector<bool> open_instances;
  int threads = 1;
};

struct FruxelStats {
  int64_t rays = 0;
  int64_t raw_hits = 0;                    // as Embree reported them, before merging
  std::vector<int64_t> unbalanced_rays;    // per instance: rays whose crossings did not balance
};

// Slices `scene` (camera frame) into `grid`; deterministic for any thread count. Throws
// std::invalid_argument for a bad grid or options.
FruxelVolume SliceFruxels(const AllHitsScene& scene, const FruxelGrid& grid, const FruxelOptions& options,
                          FruxelStats* stats = nullptr);

}  // namespace gtforge
