// In-memory checks of ScanNet exports and posed images (DESIGN.md §3.3) for `gtforge validate`:
// the matrices return an empty string when sound, else one short sentence saying what is wrong;
// RecomputeScannetBoxes re-derives a scene's box rows from its stored points and labels with
// libdata/scannet_boxes.h (VoteNet's rules), so the check and the exporter share one definition.
#pragma once

#include <Eigen/Core>
#include <array>
#include <cstdint>
#include <string>
#include <vector>

namespace gtforge {

// ScanNet's axisAlignment: a rotation about z plus a translation, i.e. [c -s 0 tx; s c 0 ty;
// 0 0 1 tz; 0 0 0 1] within `tolerance` (the meta files carry about 6 significant digits).
std::string AxisAlignProblem(const Eigen::Matrix4d& a, double tolerance = 1e-4);

// A rigid 4x4 (camera_to_world): finite, last row (0, 0, 0, 1), rotation orthonormal with det +1
// within `tolerance`, translation within 1 km of the origin.
std::string RigidPoseProblem(const Eigen::Matrix4d& m, double tolerance = 1e-4);

// Box rows of a scene recomputed from what an export stores: points (N x 6 xyzrgb, float32),
// semantic and instance labels (N). Instance k's label is the semantic label of its first
// vertex; rows in instance order, only the 18 detection classes, as scannet_boxes.h.
struct RecomputedScannetBoxes {
  std::vector<double> from_points;   // M*7, the points as stored (VoteNet _bbox, mmdet3d _unaligned_bbox)
  std::vector<double> aligned;       // M*7, A [p; 1] in float64 (mmdet3d _aligned_bbox)
  std::vector<uint32_t> instance;    // M, the instance id of each row
  std::vector<uint32_t> mixed_label_instances;  // instances whose vertices carry more than one semantic label
  size_t rows() const { return instance.size(); }
};
// Throws std::invalid_argument when the sizes disagree or an instance id exceeds max_instance.
RecomputedScannetBoxes RecomputeScannetBoxes(const std::vector<float>& xyzrgb, const std::vector<uint32_t>& semantic,
                                             const std::vector<uint32_t>& instance,
                                             const std::array<double, 16>& axis_align, uint32_t max_instance = 100000);

// How a stored box row [cx cy cz dx dy dz label] relates to a recomputed one (metres): `outside`
// is how far the recomputed min/max corners reach beyond the stored box (> 0: points outside it),
// `slack` how far the stored box reaches beyond them (> 0: the stored box is larger).
struct BoxRowComparison {
  double outside = 0, slack = 0;
  bool same_label = true;
};
BoxRowComparison CompareBoxRows(const double* stored, const double* recomputed);

// Pairs stored box rows with recomputed ones (both M*7, in instance order). Equal counts: row by
// row. Otherwise each stored row takes the first following recomputed row of its label whose
// points it contains (within `tolerance` m); recomputed rows skipped over have no stored box, and
// a stored row without a partner has no points in the file (its instance fell out of a subset).
struct BoxRowPairing {
  std::vector<long> recomputed_of_stored;  // per stored row: index of its recomputed row, -1 none
  std::vector<size_t> unpaired_recomputed;
};
BoxRowPairing PairBoxRows(const std::vector<double>& stored, const std::vector<double>& recomputed, double tolerance);

}  // namespace gtforge
