// Labels, alignment and per-instance boxes of a ScanNet scan, exactly as VoteNet's
// scannet/load_scannet_data.py + batch_load_scannet_data.py and mmdet3d's copies of them compute
// them (DESIGN.md §3.3). No file I/O: formats/scannet_io.h reads the inputs.
//
// - semantic label per vertex: for each raw label in order of first appearance in segGroups, every
//   vertex of its groups' segments gets nyu40id(label) (later labels overwrite earlier ones);
//   0 = unannotated. uint32.
// - instance id per vertex: objectId + 1, groups in file order (later overwrite earlier); 0 =
//   unannotated. uint32.
// - an object's nyu40 id: the semantic label of the first (lowest-index) vertex of its first segment.
// - aligned points: p' = A [p; 1] computed in float64. VoteNet stores them back as float32 and takes
//   its boxes from those float32 points; mmdet3d keeps them float64 for its aligned boxes.
// - box of object k (row objectId, i.e. rows in objectId order): min/max over the vertices whose
//   instance id is k+1; [(min+max)/2, max-min, nyu40id], computed in the points' precision
//   (float32 for VoteNet and mmdet3d's unaligned boxes, float64 for mmdet3d's aligned ones), stored
//   as float64. Rows whose nyu40 id is not one of the 18 detection classes are dropped, and so are
//   objects left without vertices (the references' all-zero rows, label 0).
#pragma once

#include <array>
#include <cstdint>
#include <string>
#include <unordered_map>
#include <vector>

namespace gtforge {

struct ScannetObjectGroup {
  int object_id = 0;              // 0-based
  std::string label;              // raw category
  std::vector<int64_t> segments;
};

struct ScannetSkippedObject {
  int object_id = 0;
  std::string label;
  int nyu40_id = 0;
  std::string reason;  // "not a detection class" or "no vertices"
};

struct ScannetExtraction {
  size_t num_vertices = 0;
  std::vector<float> aligned_xyzrgb;    // N*6 float32 (VoteNet _vert.npy)
  std::vector<uint32_t> semantic;       // N
  std::vector<uint32_t> instance;       // N
  std::vector<double> votenet_bbox;     // M*7 (VoteNet _bbox.npy, from float32 aligned points)
  std::vector<double> unaligned_bbox;   // M*7 (mmdet3d)
  std::vector<double> aligned_bbox;     // M*7 (mmdet3d, from float64 aligned points)
  std::vector<ScannetSkippedObject> skipped;
  size_t num_boxes() const { return votenet_bbox.size() / 7; }
};

// Throws std::runtime_error naming `scene` (and the object) when: a raw label is not in
// `label_map`; objectIds are not exactly 0..K-1 (a duplicate or a gap); an object names a segment
// that no vertex has; seg_indices.size() != num_vertices.
// xyzrgb: num_vertices*6 float32 (x y z r g b); axis_align: row-major 4x4.
ScannetExtraction ExtractScannetBoxes(const std::string& scene, const std::vector<float>& xyzrgb,
                                      const std::vector<int64_t>& seg_indices,
                                      const std::vector<ScannetObjectGroup>& groups,
                                      const std::unordered_map<std::string, int>& label_map,
                                      const std::array<double, 16>& axis_align);

// p' = A [p; 1] in float64 (the first three rows; summed in the order a0 x + a1 y + a2 z + a3).
std::array<double, 3> ScannetAlignPoint(const std::array<double, 16>& a, double x, double y, double z);

}  // namespace gtforge
