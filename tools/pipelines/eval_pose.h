// `gtforge eval pose`: BOP19 pose errors and scores of a results CSV against a BOP dataset
// (DESIGN.md §4.5, docs/eval_pose.md), written as scores.json, errors.csv and plots/ (recall vs
// threshold per error type, ADD(-S) histogram per object) through StagedParts: checked first,
// published when everything is computed.
#pragma once

#include <string>
#include <vector>

#include "tools/pipelines/eval_pose_scores.h"
#include "tools/pipelines/progress.h"

namespace gtforge {

struct EvalPoseOptions {
  std::string dataset;          // BOP dataset folder
  std::string split = "test";   // its split folder holding the scenes
  std::string pred;             // BOP19 results CSV
  std::string targets;          // optional: targets JSON (default DATASET/test_targets_bop19.json)
  std::string output;           // folder for scores.json, errors.csv, plots/
  bool vsd = true;              // render for VSD (and so AR)
  double vsd_delta_mm = 15;     // bop19: 15 (ITODD 5)
  int threads = 1;
  bool overwrite = false;
};

struct EvalPoseReport {
  PoseEvalInputs inputs;   // counts, targets source, images
  PoseEvalScores scores;
  std::vector<int> obj_ids;  // objects with targets
  size_t plots = 0;
  double error_seconds = 0;  // wall time of the error computation
};

EvalPoseReport RunEvalPose(const EvalPoseOptions& options, ProgressReporter& progress);

// The files' text, for tests and the bench: scores.json and errors.csv.
std::string PoseScoresJson(const EvalPoseReport& report, const EvalPoseOptions& options);
std::string PoseErrorsCsv(const PoseEvalInputs& in, const std::vector<std::vector<std::vector<PosePairErrors>>>& errors);

}  // namespace gtforge
