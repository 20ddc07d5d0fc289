#include "libdata/pose_matching.h"

#include <algorithm>
#include <numeric>
#include <stdexcept>

namespace gtforge {

namespace {

// The indices 0..n-1 sorted by `key` descending; equal keys keep their order (Python's sorted
// with reverse=True is stable in the same way).
std::vector<int> StableOrderDescending(const std::vector<double>& key) {
  std::vector<int> order(key.size());
  std::iota(order.begin(), order.end(), 0);
  std::stable_sort(order.begin(), order.end(), [&](int a, int b) { return key[a] > key[b]; });
  return order;
}

}  // namespace

std::vector<int> MatchPoses(const PoseMatchImage& im, const std::vector<double>& thresholds) {
  const size_t n_gt = im.gt_obj_ids.size();
  if (im.gt_valid.size() != n_gt || im.est_scores.size() != im.est_obj_ids.size() ||
      im.errors.size() != im.est_obj_ids.size())
    throw std::invalid_argument("MatchPoses: inconsistent array sizes");
  std::vector<int> match(n_gt, -1);
  for (int e : StableOrderDescending(im.est_scores)) {
    if (im.errors[e].size() != n_gt) throw std::invalid_argument("MatchPoses: an estimate's errors do not cover every GT");
    int best_gt = -1;
    std::vector<double> best = thresholds;
    for (size_t g = 0; g < n_gt; ++g) {
      const std::vector<double>& err = im.errors[e][g];
      if (err.empty() || im.gt_obj_ids[g] != im.est_obj_ids[e] || !im.gt_valid[g] || match[g] >= 0) continue;
      if (err.size() != thresholds.size()) throw std::invalid_argument("MatchPoses: error and threshold sizes differ");
      bool below = true;
      for (size_t k = 0; k < err.size(); ++k) below = below && err[k] < best[k];
      if (below) {
        best_gt = static_cast<int>(g);
        best = err;
      }
    }
    if (best_gt >= 0) match[best_gt] = e;
  }
  return match;
}

std::vector<char> Bop19ValidGts(const std::vector<int>& gt_obj_ids, const std::vector<double>& visib_fracts,
                                const std::map<int, int>& inst_count_by_obj) {
  if (visib_fracts.size() != gt_obj_ids.size()) throw std::invalid_argument("Bop19ValidGts: sizes differ");
  std::map<int, int> to_add = inst_count_by_obj;
  std::vector<char> valid(gt_obj_ids.size(), 0);
  for (int g : StableOrderDescending(visib_fracts)) {
    auto it = to_add.find(gt_obj_ids[g]);
    if (it != to_add.end() && it->second > 0) {
      valid[g] = 1;
      --it->second;
    }
  }
  return valid;
}

PoseRecall CountPoseRecall(const std::vector<PoseMatchImage>& images, const std::vector<double>& thresholds) {
  PoseRecall r;
  for (const PoseMatchImage& im : images) {
    const std::vector<int> match = MatchPoses(im, thresholds);
    for (size_t g = 0; g < match.size(); ++g) {
      if (!im.gt_valid[g]) continue;
      RecallCount& obj = r.by_object[im.gt_obj_ids[g]];
      ++obj.targets;
      ++r.all.targets;
      if (match[g] >= 0) {
        ++obj.matched;
        ++r.all.matched;
      }
    }
  }
  return r;
}

}  // namespace gtforge
