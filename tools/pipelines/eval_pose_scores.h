// `gtforge eval pose`, step 3: the scores from the errors: BOP19 AR_VSD, AR_MSSD, AR_MSPD and
// their mean AR (eval_bop19_pose.py's thresholds and matching), and the PVNet / seed 002
// accuracies ADD(-S) < 0.1 d, 2D projection < 5 px and 5 cm 5 deg, all through the same
// matching (libdata/pose_matching.h), per object and overall.
#pragma once

#include <map>
#include <string>
#include <vector>

#include "libdata/pose_matching.h"
#include "tools/pipelines/eval_pose_errors.h"

namespace gtforge {

struct PoseMetricScores {
  std::string name;                 // "vsd", "mssd", "mspd", "add_s", "proj", "5cm5deg"
  std::vector<double> thresholds;   // correctness thresholds (VSD: theta), in the metric's units
  std::vector<double> taus;         // VSD only: the tau of each row of `recalls`
  // recalls[t * thresholds.size() + k]: at tau t (one row for other metrics), threshold k.
  std::vector<PoseRecall> recalls;
  double average_recall = 0;                   // mean over all entries of `recalls`
  std::map<int, double> object_average_recall;  // the same mean of each object's recall
};

struct PoseEvalScores {
  std::vector<PoseMetricScores> metrics;  // vsd (when computed), mssd, mspd, add_s, proj, 5cm5deg
  double bop19_ar = 0;                    // mean of AR_VSD, AR_MSSD, AR_MSPD (NaN without VSD)
  const PoseMetricScores* Find(const std::string& name) const;
};

PoseEvalScores ScorePoseErrors(const PoseEvalInputs& in, const PoseEvalModels& models,
                               const std::vector<std::vector<std::vector<PosePairErrors>>>& errors, bool has_vsd);

}  // namespace gtforge
