#include "tools/pipelines/eval_pose_scores.h"

#include <cmath>
#include <functional>
#include <limits>

#include "libdata/vsd.h"

namespace gtforge {

namespace {

// The error elements a metric compares with its thresholds, normalised as eval_calc_scores does.
using ErrorOf = std::function<std::vector<double>(const PosePairErrors&, int obj_id)>;

std::vector<PoseMatchImage> MatchImages(const PoseEvalInputs& in,
                                        const std::vector<std::vector<std::vector<PosePairErrors>>>& errors,
                                        const ErrorOf& error_of) {
  std::vector<PoseMatchImage> out(in.images.size());
  for (size_t i = 0; i < in.images.size(); ++i) {
    const PoseEvalImage& im = in.images[i];
    PoseMatchImage& m = out[i];
    for (const GtPose& g : im.gt) m.gt_obj_ids.push_back(g.obj_id);
    m.gt_valid = Bop19ValidGts(m.gt_obj_ids, im.visib_fract, im.inst_count);
    for (size_t e = 0; e < im.estimates.size(); ++e) {
      m.est_obj_ids.push_back(im.estimates[e].obj_id);
      m.est_scores.push_back(im.estimates[e].score);
      m.errors.emplace_back(im.gt.size());
      for (const PosePairErrors& p : errors[i][e]) m.errors.back()[p.gt_id] = error_of(p, im.estimates[e].obj_id);
    }
  }
  return out;
}

void Average(PoseMetricScores& s) {
  double sum = 0;
  std::map<int, double> obj_sum;
  for (const PoseRecall& r : s.recalls) {
    sum += r.all.recall();
    for (const auto& [obj, c] : r.by_object) obj_sum[obj] += c.recall();
  }
  s.average_recall = s.recalls.empty() ? 0 : sum / s.recalls.size();
  for (const auto& [obj, v] : obj_sum) s.object_average_recall[obj] = v / s.recalls.size();
}

PoseMetricScores Score(const std::string& name, const std::vector<double>& thresholds, const PoseEvalInputs& in,
                       const std::vector<std::vector<std::vector<PosePairErrors>>>& errors, const ErrorOf& error_of) {
  PoseMetricScores s;
  s.name = name;
  s.thresholds = thresholds;
  const std::vector<PoseMatchImage> images = MatchImages(in, errors, error_of);
  for (double th : thresholds) s.recalls.push_back(CountPoseRecall(images, {th}));
  Average(s);
  return s;
}

// 0.05 + i * 0.05, i = 0..9: np.arange(0.05, 0.51, 0.05) of eval_bop19_pose.py.
std::vector<double> Steps(double first, double step) {
  std::vector<double> v;
  for (int i = 0; i < 10; ++i) v.push_back(first + i * step);
  return v;
}

}  // namespace

const PoseMetricScores* PoseEvalScores::Find(const std::string& name) const {
  for (const PoseMetricScores& m : metrics)
    if (m.name == name) return &m;
  return nullptr;
}

PoseEvalScores ScorePoseErrors(const PoseEvalInputs& in, const PoseEvalModels& models,
                               const std::vector<std::vector<std::vector<PosePairErrors>>>& errors, bool has_vsd) {
  PoseEvalScores out;
  auto diameter = [&](int obj) { return in.models_info.at(obj).diameter; };
  const std::vector<double> fractions = Steps(0.05, 0.05);
  if (has_vsd) {
    PoseMetricScores vsd;
    vsd.name = "vsd";
    vsd.thresholds = fractions;
    vsd.taus = Bop19VsdTaus();
    for (size_t t = 0; t < vsd.taus.size(); ++t) {
      const std::vector<PoseMatchImage> images =
          MatchImages(in, errors, [t](const PosePairErrors& p, int) { return std::vector<double>{p.vsd.at(t)}; });
      for (double th : vsd.thresholds) vsd.recalls.push_back(CountPoseRecall(images, {th}));
    }
    Average(vsd);
    out.metrics.push_back(std::move(vsd));
  }
  out.metrics.push_back(Score("mssd", fractions, in, errors,
                              [&](const PosePairErrors& p, int obj) { return std::vector<double>{p.mssd / diameter(obj)}; }));
  const double width_factor = 640.0 / in.width;
  out.metrics.push_back(Score("mspd", Steps(5, 5), in, errors,
                              [&](const PosePairErrors& p, int) { return std::vector<double>{width_factor * p.mspd}; }));
  out.metrics.push_back(Score("add_s", {0.1}, in, errors, [&](const PosePairErrors& p, int obj) {
    return std::vector<double>{(models.symmetric.at(obj) ? p.adi : p.add) / diameter(obj)};
  }));
  out.metrics.push_back(Score("proj", {5.0}, in, errors, [](const PosePairErrors& p, int) { return std::vector<double>{p.proj}; }));
  // 5 cm 5 deg: re < 5 deg and te < 5 cm, both elements below (match_poses with two thresholds).
  {
    PoseMetricScores s;
    s.name = "5cm5deg";
    s.thresholds = {5.0};
    const std::vector<PoseMatchImage> images =
        MatchImages(in, errors, [](const PosePairErrors& p, int) { return std::vector<double>{p.re, p.te}; });
    s.recalls.push_back(CountPoseRecall(images, {5.0, 0.05}));
    Average(s);
    out.metrics.push_back(std::move(s));
  }
  const PoseMetricScores* v = out.Find("vsd");
  out.bop19_ar = v ? (v->average_recall + out.Find("mssd")->average_recall + out.Find("mspd")->average_recall) / 3
                              : std::numeric_limits<double>::quiet_NaN();
  return out;
}

}  // namespace gtforge
