#include "libdata/detection_eval.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>

#include "libdata/parallel.h"

namespace gtforge {

namespace {

// numpy's DOUBLE_pairwise_sum (loops_utils.h.src), PW_BLOCKSIZE 128.
double PairwiseSum(const double* a, size_t n) {
  if (n < 8) {
    double res = 0.;
    for (size_t i = 0; i < n; ++i) res += a[i];
    return res;
  }
  if (n <= 128) {
    double r[8];
    for (int j = 0; j < 8; ++j) r[j] = a[j];
    size_t i = 8;
    for (; i < n - (n % 8); i += 8)
      for (int j = 0; j < 8; ++j) r[j] += a[i + j];
    double res = ((r[0] + r[1]) + (r[2] + r[3])) + ((r[4] + r[5]) + (r[6] + r[7]));
    for (; i < n; ++i) res += a[i];
    return res;
  }
  size_t n2 = n / 2;
  n2 -= n2 % 8;
  return PairwiseSum(a, n2) + PairwiseSum(a + n2, n - n2);
}

struct ClassDet {
  int scene;
  int index;  // into scenes[scene].pred
  double score;
};

// One class's inputs: its GT boxes per scene and its predictions in input order.
struct ClassInput {
  std::vector<std::vector<const AxisBox3*>> gt;  // per scene
  int npos = 0;
  std::vector<ClassDet> dets;
};

// Evaluates one class at every threshold (sorts `in.dets`).
std::vector<ClassDetResult> EvaluateClass(const std::vector<DetEvalScene>& scenes, int label, ClassInput& in,
                                          const DetEvalOptions& options) {
  const size_t nt = options.iou_thresholds.size();
  const std::vector<std::vector<const AxisBox3*>>& gt = in.gt;
  const int npos = in.npos;
  std::vector<ClassDet>& dets = in.dets;
  std::stable_sort(dets.begin(), dets.end(),
                   [](const ClassDet& a, const ClassDet& b) { return a.score > b.score; });

  // matched[t][s][j]: GT j of scene s already taken at threshold t.
  std::vector<std::vector<std::vector<char>>> matched(nt, std::vector<std::vector<char>>(scenes.size()));
  for (size_t t = 0; t < nt; ++t)
    for (size_t s = 0; s < scenes.size(); ++s) matched[t][s].assign(gt[s].size(), 0);

  std::vector<std::vector<char>> is_tp(nt, std::vector<char>(dets.size(), 0));
  for (size_t d = 0; d < dets.size(); ++d) {
    const AxisBox3& box = scenes[dets[d].scene].pred[dets[d].index].box;
    const std::vector<const AxisBox3*>& g = gt[dets[d].scene];
    double ovmax = -std::numeric_limits<double>::infinity();
    size_t jmax = 0;
    for (size_t j = 0; j < g.size(); ++j) {
      const double iou = IoU3D(box, *g[j]);
      if (iou > ovmax) ovmax = iou, jmax = j;  // first maximum wins, as `if iou > ovmax`
    }
    for (size_t t = 0; t < nt; ++t) {
      if (ovmax > options.iou_thresholds[t] && !matched[t][dets[d].scene][jmax]) {
        matched[t][dets[d].scene][jmax] = 1;
        is_tp[t][d] = 1;
      }
    }
  }

  std::vector<ClassDetResult> out(nt);
  const double nan = std::numeric_limits<double>::quiet_NaN();
  const double eps = std::numeric_limits<double>::epsilon();  // np.finfo(np.float64).eps
  for (size_t t = 0; t < nt; ++t) {
    ClassDetResult& r = out[t];
    r.label = label;
    r.num_gt = npos;
    r.num_pred = static_cast<int>(dets.size());
    r.has_gt = npos > 0;
    std::vector<double> rec(dets.size()), prec(dets.size());
    double tp = 0, fp = 0;
    for (size_t d = 0; d < dets.size(); ++d) {
      (is_tp[t][d] ? tp : fp) += 1.0;
      rec[d] = r.has_gt ? tp / npos : nan;
      prec[d] = tp / std::max(tp + fp, eps);
    }
    r.tp = static_cast<int>(tp);
    r.fp = static_cast<int>(fp);
    if (!r.has_gt) {
      r.ap = r.recall = nan;
    } else if (dets.empty()) {
      r.ap = r.recall = 0;  // VoteNet's multiprocessing path and mmdet3d
    } else {
      r.ap = VocAllPointAp(rec, prec);
      r.recall = rec.back();
    }
    if (options.keep_curves) r.recall_curve = std::move(rec), r.precision_curve = std::move(prec);
  }
  return out;
}

}  // namespace

double NumpySum(const double* values, size_t n) { return 0.0 + PairwiseSum(values, n); }

double VocAllPointAp(const std::vector<double>& recall, const std::vector<double>& precision) {
  const size_t n = recall.size() + 2;
  std::vector<double> mrec(n), mpre(n);
  mrec[0] = 0, mpre[0] = 0;
  mrec[n - 1] = 1, mpre[n - 1] = 0;
  for (size_t i = 0; i < recall.size(); ++i) mrec[i + 1] = recall[i], mpre[i + 1] = precision[i];
  for (size_t i = n - 1; i > 0; --i) mpre[i - 1] = std::fmax(mpre[i - 1], mpre[i]);
  std::vector<double> terms;
  for (size_t i = 0; i + 1 < n; ++i)
    if (mrec[i + 1] != mrec[i]) terms.push_back((mrec[i + 1] - mrec[i]) * mpre[i + 1]);
  return NumpySum(terms.data(), terms.size());
}

std::vector<ThresholdDetResult> EvaluateDetections(const std::vector<DetEvalScene>& scenes,
                                                   const DetEvalOptions& options) {
  for (double t : options.iou_thresholds)
    if (!(t >= 0 && t < 1)) throw std::invalid_argument("IoU threshold " + std::to_string(t) + " is not in [0, 1)");
  std::vector<int> labels;
  for (const DetEvalScene& s : scenes) {
    for (const LabeledBox3& g : s.gt) {
      if (g.label < 0) throw std::invalid_argument("scene " + s.name + ": negative GT label");
      labels.push_back(g.label);
    }
    for (size_t i = 0; i < s.pred.size(); ++i) {
      if (s.pred[i].label < 0)
        throw std::invalid_argument("scene " + s.name + ": prediction " + std::to_string(i) + " has a negative label");
      if (std::isnan(s.pred[i].score))
        throw std::invalid_argument("scene " + s.name + ": prediction " + std::to_string(i) + " has a NaN score");
      labels.push_back(s.pred[i].label);
    }
  }
  std::sort(labels.begin(), labels.end());
  labels.erase(std::unique(labels.begin(), labels.end()), labels.end());

  // One pass over the input buckets GT and predictions by class (labels[] is sorted).
  std::vector<ClassInput> inputs(labels.size());
  auto slot = [&](int label) {
    return static_cast<size_t>(std::lower_bound(labels.begin(), labels.end(), label) - labels.begin());
  };
  for (ClassInput& in : inputs) in.gt.resize(scenes.size());
  for (size_t s = 0; s < scenes.size(); ++s) {
    for (const LabeledBox3& g : scenes[s].gt) {
      ClassInput& in = inputs[slot(g.label)];
      in.gt[s].push_back(&g.box);
      ++in.npos;
    }
    for (size_t i = 0; i < scenes[s].pred.size(); ++i) {
      const ScoredBox3& p = scenes[s].pred[i];
      inputs[slot(p.label)].dets.push_back(
          {static_cast<int>(s), static_cast<int>(i), p.score});
    }
  }
  std::vector<std::vector<ClassDetResult>> per_class(labels.size());
  ParallelFor(static_cast<int>(labels.size()), options.threads,
              [&](int c) { per_class[c] = EvaluateClass(scenes, labels[c], inputs[c], options); });

  std::vector<ThresholdDetResult> results(options.iou_thresholds.size());
  for (size_t t = 0; t < results.size(); ++t) {
    ThresholdDetResult& r = results[t];
    r.iou = options.iou_thresholds[t];
    double ap_sum = 0, rec_sum = 0;
    for (auto& c : per_class) {
      r.classes.push_back(std::move(c[t]));
      const ClassDetResult& cr = r.classes.back();
      if (!cr.has_gt) continue;
      ap_sum += cr.ap;
      rec_sum += cr.recall;
      ++r.classes_in_mean;
    }
    const double nan = std::numeric_limits<double>::quiet_NaN();
    r.map = r.classes_in_mean ? ap_sum / r.classes_in_mean : nan;
    r.ar = r.classes_in_mean ? rec_sum / r.classes_in_mean : nan;
  }
  return results;
}

}  // namespace gtforge
