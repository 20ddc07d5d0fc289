#include "libdata/scannet_checks.h"

#include <Eigen/LU>
#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <unordered_map>

#include "libdata/bop_checks.h"
#include "libdata/check_message.h"
#include "libdata/scannet_boxes.h"

namespace gtforge {

std::string AxisAlignProblem(const Eigen::Matrix4d& a, double tolerance) {
  if (!a.allFinite()) return "has a non-finite entry";
  const double last_row = (a.row(3) - Eigen::RowVector4d(0, 0, 0, 1)).cwiseAbs().maxCoeff();
  if (last_row > tolerance) return "last row is not (0, 0, 0, 1)";
  const double z_mix = std::max({std::abs(a(0, 2)), std::abs(a(1, 2)), std::abs(a(2, 0)), std::abs(a(2, 1)),
                                 std::abs(a(2, 2) - 1)});
  if (z_mix > tolerance)
    return CheckMessage("is not a rotation about z: entries (0,2) (1,2) (2,0) (2,1) (2,2)-1 reach %.3g (tolerance %.3g)", z_mix,
                  tolerance);
  const std::string r = RotationProblem(a.topLeftCorner<3, 3>(), tolerance);
  return r.empty() ? "" : "rotation: " + r;
}

std::string RigidPoseProblem(const Eigen::Matrix4d& m, double tolerance) {
  if (!m.allFinite()) return "has a non-finite entry (ScanNet marks invalid poses with -inf)";
  if ((m.row(3) - Eigen::RowVector4d(0, 0, 0, 1)).cwiseAbs().maxCoeff() > tolerance) return "last row is not (0, 0, 0, 1)";
  const std::string r = RotationProblem(m.topLeftCorner<3, 3>(), tolerance);
  if (!r.empty()) return "rotation: " + r;
  const double t = m.topRightCorner<3, 1>().norm();
  if (t > 1000) return CheckMessage("translation is %.4g m from the origin (expected metres, < 1 km)", t);
  return "";
}

RecomputedScannetBoxes RecomputeScannetBoxes(const std::vector<float>& xyzrgb, const std::vector<uint32_t>& semantic,
                                             const std::vector<uint32_t>& instance,
                                             const std::array<double, 16>& axis_align, uint32_t max_instance) {
  const size_t n = semantic.size();
  if (instance.size() != n || xyzrgb.size() != n * 6)
    throw std::invalid_argument("points, semantic and instance labels differ in length");
  uint32_t k = 0;
  for (uint32_t id : instance) k = std::max(k, id);
  if (k > max_instance)
    throw std::invalid_argument("instance id " + std::to_string(k) + " exceeds " + std::to_string(max_instance));
  // One segment per instance (segment id = instance id), one group per objectId 0..K-1 labelled
  // with its first vertex's semantic label: ExtractScannetBoxes then boxes exactly the stored
  // instances (objects without vertices are skipped as "no vertices").
  std::vector<int64_t> seg(n);
  std::vector<long long> first_label(k + 1, -1);
  RecomputedScannetBoxes out;
  std::vector<bool> mixed(k + 1, false);
  for (size_t i = 0; i < n; ++i) {
    seg[i] = instance[i];
    if (instance[i] == 0) continue;
    long long& l = first_label[instance[i]];
    if (l < 0) l = semantic[i];
    else if (l != semantic[i]) mixed[instance[i]] = true;
  }
  std::vector<ScannetObjectGroup> groups(k);
  std::unordered_map<std::string, int> label_map;
  for (uint32_t id = 1; id <= k; ++id) {
    ScannetObjectGroup& g = groups[id - 1];
    g.object_id = static_cast<int>(id - 1);
    g.label = std::to_string(std::max(0LL, first_label[id]));
    label_map[g.label] = static_cast<int>(std::max(0LL, first_label[id]));
    if (first_label[id] >= 0) g.segments = {static_cast<int64_t>(id)};
    if (mixed[id]) out.mixed_label_instances.push_back(id);
  }
  const ScannetExtraction ex = ExtractScannetBoxes("recomputed", xyzrgb, seg, groups, label_map, axis_align);
  std::vector<bool> skipped(k, false);
  for (const ScannetSkippedObject& s : ex.skipped) skipped[static_cast<size_t>(s.object_id)] = true;
  for (uint32_t id = 1; id <= k; ++id)
    if (!skipped[id - 1]) out.instance.push_back(id);
  out.from_points = ex.unaligned_bbox;
  out.aligned = ex.aligned_bbox;
  return out;
}

BoxRowComparison CompareBoxRows(const double* s, const double* r) {
  BoxRowComparison c;
  c.same_label = s[6] == r[6];
  c.outside = c.slack = -INFINITY;
  for (int a = 0; a < 3; ++a) {
    const double s_min = s[a] - s[3 + a] / 2, s_max = s[a] + s[3 + a] / 2;
    const double r_min = r[a] - r[3 + a] / 2, r_max = r[a] + r[3 + a] / 2;
    c.outside = std::max({c.outside, s_min - r_min, r_max - s_max});
    c.slack = std::max({c.slack, r_min - s_min, s_max - r_max});
  }
  c.outside = std::max(0.0, c.outside);
  c.slack = std::max(0.0, c.slack);
  return c;
}

BoxRowPairing PairBoxRows(const std::vector<double>& stored, const std::vector<double>& recomputed, double tolerance) {
  const size_t m = stored.size() / 7, r = recomputed.size() / 7;
  BoxRowPairing p;
  p.recomputed_of_stored.assign(m, -1);
  if (m == r) {
    for (size_t i = 0; i < m; ++i) p.recomputed_of_stored[i] = static_cast<long>(i);
    return p;
  }
  auto fits = [&](size_t i, size_t j) {
    const BoxRowComparison c = CompareBoxRows(&stored[i * 7], &recomputed[j * 7]);
    return c.same_label && c.outside <= tolerance;
  };
  size_t next = 0;
  for (size_t i = 0; i < m; ++i) {
    size_t j = next;
    while (j < r && !fits(i, j)) ++j;
    if (j == r) continue;
    for (size_t k = next; k < j; ++k) p.unpaired_recomputed.push_back(k);
    p.recomputed_of_stored[i] = static_cast<long>(j);
    next = j + 1;
  }
  for (size_t k = next; k < r; ++k) p.unpaired_recomputed.push_back(k);
  return p;
}

}  // namespace gtforge
