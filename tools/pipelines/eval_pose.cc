#include "tools/pipelines/eval_pose.h"

#include <chrono>
#include <set>

#include "formats/atomic_file.h"
#include "formats/output_folder.h"
#include "tools/pipelines/eval_pose_report.h"
#include "tools/pipelines/usage_error.h"

namespace gtforge {

EvalPoseReport RunEvalPose(const EvalPoseOptions& o, ProgressReporter& progress) {
  if (!(o.vsd_delta_mm > 0)) throw UsageError("--vsd-delta: expected a tolerance > 0 mm");
  StagedParts staged(o.output, {"scores.json", "errors.csv", "plots"}, o.overwrite);  // checked before any work
  EvalPoseReport r;
  r.inputs = ReadPoseEvalInputs(o.dataset, o.split, o.pred, o.targets);
  std::set<int> objs;
  for (const PoseEvalImage& im : r.inputs.images)
    for (const auto& [obj, n] : im.inst_count) objs.insert(obj);
  r.obj_ids.assign(objs.begin(), objs.end());
  const PoseEvalModels models = LoadPoseEvalModels(r.inputs, o.vsd);
  PoseErrorOptions eo;
  eo.vsd = o.vsd;
  eo.vsd_delta = o.vsd_delta_mm * 1e-3;
  eo.threads = o.threads;
  const auto start = std::chrono::steady_clock::now();
  const auto errors = ComputePoseErrors(r.inputs, models, eo, progress);
  r.error_seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  r.scores = ScorePoseErrors(r.inputs, models, errors, o.vsd);

  WriteFileAtomic(staged.path("scores.json"), PoseScoresJson(r, o));
  WriteFileAtomic(staged.path("errors.csv"), PoseErrorsCsv(r.inputs, errors));
  std::filesystem::create_directories(staged.path("plots"));
  for (const auto& [name, png] : PosePlots(r, models, errors)) {
    WriteFileAtomic(staged.path("plots") / name, png);
    ++r.plots;
  }
  staged.Commit();
  return r;
}

}  // namespace gtforge
