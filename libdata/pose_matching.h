// BOP19 matching of pose estimates to GT and the recall scores built on it (bop_toolkit
// pose_matching.match_poses, eval_calc_scores.py and score.calc_localization_scores with
// n_top = -1 and visib_gt_min = -1, as eval_bop19_pose.py runs them; DESIGN.md §4.5).
#pragma once

#include <map>
#include <vector>

namespace gtforge {

// One image, for one error type: its GT annotations and the estimates whose errors were computed
// (bop19: the inst_count best-scored estimates of each target object, ties in CSV order).
struct PoseMatchImage {
  std::vector<int> gt_obj_ids;
  std::vector<char> gt_valid;  // may be matched and counts as a target
  std::vector<int> est_obj_ids;
  std::vector<double> est_scores;
  // errors[e][g]: the error elements of estimate e against GT g (one element, or two for
  // re/te), already normalised as eval_calc_scores does; empty where g is another object.
  std::vector<std::vector<std::vector<double>>> errors;
};

// Greedy matching: estimates in decreasing score (stable: ties keep their order), each to the
// valid, still unmatched GT of its object whose error elements are all below the current best
// (initially the thresholds; strictly below, so the first GT wins ties). Returns per GT the
// matched estimate or -1.
std::vector<int> MatchPoses(const PoseMatchImage& image, const std::vector<double>& thresholds);

// bop19 targets of one image: the GTs counted (valid) are, per target object, its inst_count
// GTs of highest visib_fract (ties in gt order); every other GT is not valid.
std::vector<char> Bop19ValidGts(const std::vector<int>& gt_obj_ids, const std::vector<double>& visib_fracts,
                                const std::map<int, int>& inst_count_by_obj);

struct RecallCount {
  long long targets = 0, matched = 0;
  double recall() const { return targets ? static_cast<double>(matched) / targets : 0.0; }
};

struct PoseRecall {
  RecallCount all;
  std::map<int, RecallCount> by_object;  // obj_id; every object with a valid GT
};

// Matches every image at `thresholds` and counts valid GTs and those matched.
PoseRecall CountPoseRecall(const std::vector<PoseMatchImage>& images, const std::vector<double>& thresholds);

}  // namespace gtforge
