#include "libdata/scannet_boxes.h"

#include <algorithm>
#include <limits>
#include <stdexcept>

#include "libdata/scannet_det_classes.h"

namespace gtforge {

std::array<double, 3> ScannetAlignPoint(const std::array<double, 16>& a, double x, double y, double z) {
  std::array<double, 3> out;
  for (int r = 0; r < 3; ++r) out[r] = a[r * 4 + 0] * x + a[r * 4 + 1] * y + a[r * 4 + 2] * z + a[r * 4 + 3] * 1.0;
  return out;
}

namespace {

// min/max box of the rows `idx` of an (N,3+) array with stride `stride`, in type T.
template <typename T>
void BoxRow(const T* pts, size_t stride, const std::vector<uint32_t>& idx, double nyu40, double* row) {
  T mn[3], mx[3];
  for (int c = 0; c < 3; ++c) {
    mn[c] = std::numeric_limits<T>::infinity();
    mx[c] = -std::numeric_limits<T>::infinity();
  }
  for (uint32_t i : idx)
    for (int c = 0; c < 3; ++c) {
      const T v = pts[i * stride + c];
      mn[c] = std::min(mn[c], v);
      mx[c] = std::max(mx[c], v);
    }
  for (int c = 0; c < 3; ++c) {
    const T centre = (mn[c] + mx[c]) / static_cast<T>(2);  // in T, as numpy does for T scalars
    const T size = mx[c] - mn[c];
    row[c] = static_cast<double>(centre);
    row[3 + c] = static_cast<double>(size);
  }
  row[6] = nyu40;
}

}  // namespace

ScannetExtraction ExtractScannetBoxes(const std::string& scene, const std::vector<float>& xyzrgb,
                                      const std::vector<int64_t>& seg_indices,
                                      const std::vector<ScannetObjectGroup>& groups,
                                      const std::unordered_map<std::string, int>& label_map,
                                      const std::array<double, 16>& axis_align) {
  const size_t n = xyzrgb.size() / 6;
  if (xyzrgb.size() != n * 6) throw std::runtime_error(scene + ": vertex array is not N x 6");
  if (seg_indices.size() != n)
    throw std::runtime_error(scene + ": segIndices has " + std::to_string(seg_indices.size()) +
                             " entries but the mesh has " + std::to_string(n) + " vertices");
  const size_t k = groups.size();
  auto object_name = [&](size_t gi) {
    return scene + ": object " + std::to_string(groups[gi].object_id) + " (segGroups[" + std::to_string(gi) +
           "], label \"" + groups[gi].label + "\")";
  };

  // objectIds must be exactly 0..K-1 (each once): the references index box rows by objectId.
  std::vector<int> group_of_object(k, -1);
  for (size_t gi = 0; gi < k; ++gi) {
    const int id = groups[gi].object_id;
    if (id < 0 || static_cast<size_t>(id) >= k)
      throw std::runtime_error(object_name(gi) + ": objectId " + std::to_string(id) + " is outside 0.." +
                               std::to_string(static_cast<long long>(k) - 1) +
                               " (objectIds must be 0..K-1 for K = " + std::to_string(k) + " segGroups)");
    if (group_of_object[id] >= 0)
      throw std::runtime_error(object_name(gi) + ": objectId " + std::to_string(id) + " is duplicated (also segGroups[" +
                               std::to_string(group_of_object[id]) + "])");
    group_of_object[id] = static_cast<int>(gi);
  }

  // Labels.
  std::vector<int> nyu(k);
  for (size_t gi = 0; gi < k; ++gi) {
    auto it = label_map.find(groups[gi].label);
    if (it == label_map.end())
      throw std::runtime_error(object_name(gi) + ": raw label \"" + groups[gi].label +
                               "\" is not in the labels tsv (raw_category column)");
    nyu[gi] = it->second;
  }

  // segment id -> vertices (increasing order).
  std::unordered_map<int64_t, std::vector<uint32_t>> seg_to_verts;
  for (size_t i = 0; i < n; ++i) seg_to_verts[seg_indices[i]].push_back(static_cast<uint32_t>(i));
  auto verts_of = [&](size_t gi, int64_t seg) -> const std::vector<uint32_t>& {
    auto it = seg_to_verts.find(seg);
    if (it == seg_to_verts.end())
      throw std::runtime_error(object_name(gi) + ": segment " + std::to_string(seg) +
                               " is not in segIndices (no vertex has it)");
    return it->second;
  };

  ScannetExtraction ex;
  ex.num_vertices = n;
  ex.semantic.assign(n, 0);
  ex.instance.assign(n, 0);

  // Semantic labels: raw labels in order of first appearance, each with all its groups' segments.
  std::vector<std::string> label_order;
  std::unordered_map<std::string, std::vector<size_t>> groups_of_label;
  for (size_t gi = 0; gi < k; ++gi) {
    auto& list = groups_of_label[groups[gi].label];
    if (list.empty()) label_order.push_back(groups[gi].label);
    list.push_back(gi);
  }
  for (const std::string& label : label_order)
    for (size_t gi : groups_of_label[label])
      for (int64_t seg : groups[gi].segments)
        for (uint32_t v : verts_of(gi, seg)) ex.semantic[v] = static_cast<uint32_t>(nyu[gi]);

  // Instance ids, and each object's label from its first segment's first vertex.
  std::vector<long long> object_label(k, -1);
  for (size_t gi = 0; gi < k; ++gi) {
    const uint32_t inst = static_cast<uint32_t>(groups[gi].object_id + 1);
    for (int64_t seg : groups[gi].segments) {
      const std::vector<uint32_t>& verts = verts_of(gi, seg);
      for (uint32_t v : verts) ex.instance[v] = inst;
      if (object_label[gi] < 0 && !verts.empty()) object_label[gi] = ex.semantic[verts[0]];
    }
  }

  // Aligned points.
  ex.aligned_xyzrgb = xyzrgb;
  std::vector<double> aligned64(n * 3);
  for (size_t i = 0; i < n; ++i) {
    const auto p = ScannetAlignPoint(axis_align, xyzrgb[i * 6], xyzrgb[i * 6 + 1], xyzrgb[i * 6 + 2]);
    for (int c = 0; c < 3; ++c) {
      aligned64[i * 3 + c] = p[c];
      ex.aligned_xyzrgb[i * 6 + c] = static_cast<float>(p[c]);
    }
  }

  // Boxes, rows in objectId order.
  std::vector<std::vector<uint32_t>> members(k);
  for (size_t i = 0; i < n; ++i)
    if (ex.instance[i] > 0) members[ex.instance[i] - 1].push_back(static_cast<uint32_t>(i));
  for (size_t id = 0; id < k; ++id) {
    const size_t gi = static_cast<size_t>(group_of_object[id]);
    if (members[id].empty()) {
      ex.skipped.push_back({static_cast<int>(id), groups[gi].label, nyu[gi], "no vertices"});
      continue;
    }
    const long long label = object_label[gi];
    if (ScanNetDetClassFromNyu40(static_cast<int>(label)) < 0) {
      ex.skipped.push_back({static_cast<int>(id), groups[gi].label, static_cast<int>(label), "not a detection class"});
      continue;
    }
    double row[7];
    BoxRow<float>(ex.aligned_xyzrgb.data(), 6, members[id], static_cast<double>(label), row);
    ex.votenet_bbox.insert(ex.votenet_bbox.end(), row, row + 7);
    BoxRow<float>(xyzrgb.data(), 6, members[id], static_cast<double>(label), row);
    ex.unaligned_bbox.insert(ex.unaligned_bbox.end(), row, row + 7);
    BoxRow<double>(aligned64.data(), 3, members[id], static_cast<double>(label), row);
    ex.aligned_bbox.insert(ex.aligned_bbox.end(), row, row + 7);
  }
  return ex;
}

}  // namespace gtforge
