// EvaluateDetections (DESIGN.md §4.4): hand-computed AP cases, the edge cases the references
// leave to NaN or to chance, a randomized comparison against a brute-force implementation in this
// file, and (when /usr/bin/python3 has numpy) bit-exact agreement with a numpy reimplementation.
#include "libdata/detection_eval.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <random>
#include <sstream>

#include "formats/json_reader.h"
#include "test_util.h"

namespace gtforge {
namespace {

AxisBox3 Box(double cx, double cy, double cz, double dx, double dy, double dz) {
  AxisBox3 b;
  b.centre = {cx, cy, cz};
  b.size = {dx, dy, dz};
  return b;
}
AxisBox3 Cube(double x, double s = 1) { return Box(x, 0.5, 0.5, s, 1, 1); }  // x-shifted unit box

const ClassDetResult& Class(const ThresholdDetResult& r, int label) {
  for (const ClassDetResult& c : r.classes)
    if (c.label == label) return c;
  throw std::runtime_error("no class " + std::to_string(label));
}

std::vector<ThresholdDetResult> Eval(const std::vector<DetEvalScene>& s, std::vector<double> t = {0.25, 0.5}) {
  DetEvalOptions o;
  o.iou_thresholds = std::move(t);
  return EvaluateDetections(s, o);
}

TEST(Box3dTest, IoU) {
  const AxisBox3 a = Box(0.5, 0.5, 0.5, 1, 1, 1);
  EXPECT_DOUBLE_EQ(IoU3D(a, a), 1.0);
  EXPECT_DOUBLE_EQ(IoU3D(a, Box(1.0, 0.5, 0.5, 1, 1, 1)), 0.5 / 1.5);
  EXPECT_EQ(IoU3D(a, Box(1.5, 0.5, 0.5, 1, 1, 1)), 0.0);  // touching
  EXPECT_EQ(IoU3D(a, Box(9, 9, 9, 1, 1, 1)), 0.0);
  EXPECT_EQ(IoU3D(a, Box(1, 0.5, 0.5, 2, 1, 1)), 0.5);  // exactly representable
  EXPECT_DOUBLE_EQ(IoU3D(a, Box(0.5, 0.5, 0.5, 2, 2, 2)), 1.0 / 8);  // contained
  EXPECT_EQ(IoU3D(Box(0, 0, 0, 0, 1, 1), Box(0, 0, 0, 0, 1, 1)), 0.0);  // zero volume: 0, not NaN
}

TEST(DetectionEvalTest, VocApOfAHandComputedCurve) {
  // rec [.5 .5 1], prec [1 .5 2/3]: envelope 1 on (0, .5], 2/3 on (.5, 1] -> .5 + 1/3.
  EXPECT_DOUBLE_EQ(VocAllPointAp({0.5, 0.5, 1.0}, {1.0, 0.5, 2.0 / 3}), 0.5 + 1.0 / 3);
  EXPECT_DOUBLE_EQ(VocAllPointAp({0.0, 1.0}, {0.0, 0.5}), 0.5);
  EXPECT_EQ(VocAllPointAp({0.0, 0.0}, {0.0, 0.0}), 0.0);
}

TEST(DetectionEvalTest, NumpySumIsPairwise) {
  std::vector<double> v(300);
  for (size_t i = 0; i < v.size(); ++i) v[i] = 1.0 / (i + 1) * (i % 3 ? 1 : -1e-3);
  double seq = 0;
  for (double x : v) seq += x;
  EXPECT_NEAR(NumpySum(v.data(), v.size()), seq, 1e-13);
  EXPECT_EQ(NumpySum(v.data(), 5), (((v[0] + v[1]) + v[2]) + v[3]) + v[4]);
  EXPECT_EQ(NumpySum(nullptr, 0), 0.0);
}

TEST(DetectionEvalTest, HandComputedTpFpSequence) {
  // GT A, B; predictions .9 on A (TP), .8 nowhere (FP), .7 on B (TP): AP = .5 + .5 * 2/3.
  DetEvalScene s{"s", {{Cube(0.5), 0}, {Cube(5.5), 0}}, {{Cube(0.5), 0, 0.9}, {Cube(20), 0, 0.8}, {Cube(5.5), 0, 0.7}}};
  // Input order must not matter when scores differ.
  std::swap(s.pred[0], s.pred[2]);
  const auto r = Eval({s});
  for (const ThresholdDetResult& t : r) {
    const ClassDetResult& c = Class(t, 0);
    EXPECT_DOUBLE_EQ(c.ap, 0.5 + 1.0 / 3) << t.iou;
    EXPECT_EQ(c.recall, 1.0);
    EXPECT_EQ(c.tp, 2);
    EXPECT_EQ(c.fp, 1);
    EXPECT_EQ(c.recall_curve, (std::vector<double>{0.5, 0.5, 1.0}));
    EXPECT_EQ(c.precision_curve, (std::vector<double>{1.0, 0.5, 2.0 / 3}));
    EXPECT_DOUBLE_EQ(t.map, 0.5 + 1.0 / 3);
  }
}

TEST(DetectionEvalTest, TiedScoresKeepInputOrder) {
  // Equal scores: a FP listed first then the TP gives rec [0 1] prec [0 .5] -> AP .5; listed the
  // other way round, rec [1 1] prec [1 .5] -> AP 1.
  const DetEvalScene fp_first{"s", {{Cube(0.5), 0}}, {{Cube(9), 0, 0.5}, {Cube(0.5), 0, 0.5}}};
  const DetEvalScene tp_first{"s", {{Cube(0.5), 0}}, {{Cube(0.5), 0, 0.5}, {Cube(9), 0, 0.5}}};
  EXPECT_DOUBLE_EQ(Class(Eval({fp_first})[0], 0).ap, 0.5);
  EXPECT_DOUBLE_EQ(Class(Eval({tp_first})[0], 0).ap, 1.0);
  // Across scenes, input order is scene order.
  const DetEvalScene a{"a", {{Cube(0.5), 0}}, {{Cube(9), 0, 0.5}}};
  const DetEvalScene b{"b", {{Cube(0.5), 0}}, {{Cube(0.5), 0, 0.5}}};
  // a's FP, then b's TP: rec [0 .5] prec [0 .5] -> .25; b first: rec [.5 .5] prec [1 .5] -> .5.
  EXPECT_DOUBLE_EQ(Class(Eval({a, b})[0], 0).ap, 0.25);
  EXPECT_DOUBLE_EQ(Class(Eval({b, a})[0], 0).ap, 0.5);
}

TEST(DetectionEvalTest, DuplicatesAreFalsePositivesAndMatchOnlyTheirMaxIoUGt) {
  // GT A = x[0,1], B = x[1,2]. .9 and .8 both exactly A: TP then FP. .7 spans x[.3,1.6]: IoU .4375
  // with A (already taken) and .353 with B: still FP at 0.25 (greedy: only its max-IoU GT counts).
  const DetEvalScene s{"s",
                       {{Cube(0.5), 0}, {Cube(1.5), 0}},
                       {{Cube(0.5), 0, 0.9}, {Cube(0.5), 0, 0.8}, {Box(0.95, 0.5, 0.5, 1.3, 1, 1), 0, 0.7}}};
  for (const ThresholdDetResult& t : Eval({s})) {
    const ClassDetResult& c = Class(t, 0);
    EXPECT_EQ(c.tp, 1) << t.iou;
    EXPECT_EQ(c.fp, 2) << t.iou;
    EXPECT_DOUBLE_EQ(c.ap, 0.5) << t.iou;  // rec [.5 .5 .5], prec [1 .5 1/3]
    EXPECT_DOUBLE_EQ(c.recall, 0.5) << t.iou;
  }
  // Alone, the wide box takes A (its max-IoU GT) at 0.25 and nothing at 0.5 (.4375 < .5).
  const DetEvalScene only_wide{"s", {{Cube(0.5), 0}, {Cube(1.5), 0}}, {{Box(0.95, 0.5, 0.5, 1.3, 1, 1), 0, 0.7}}};
  EXPECT_EQ(Class(Eval({only_wide})[0], 0).tp, 1);
  EXPECT_EQ(Class(Eval({only_wide})[1], 0).tp, 0);
}

TEST(DetectionEvalTest, IoUExactlyAtTheThresholdIsNotAMatch) {
  const DetEvalScene half{"s", {{Cube(0.5), 0}}, {{Box(1, 0.5, 0.5, 2, 1, 1), 0, 0.9}}};      // IoU 0.5
  const DetEvalScene quarter{"s", {{Cube(0.5), 0}}, {{Box(2, 0.5, 0.5, 4, 1, 1), 0, 0.9}}};  // IoU 0.25
  ASSERT_EQ(IoU3D(half.pred[0].box, half.gt[0].box), 0.5);
  ASSERT_EQ(IoU3D(quarter.pred[0].box, quarter.gt[0].box), 0.25);
  const auto rh = Eval({half}), rq = Eval({quarter});
  EXPECT_EQ(Class(rh[0], 0).ap, 1.0);  // 0.5 > 0.25
  EXPECT_EQ(Class(rh[1], 0).ap, 0.0);  // 0.5 is not > 0.5
  EXPECT_EQ(Class(rh[1], 0).fp, 1);
  EXPECT_EQ(Class(rq[0], 0).ap, 0.0);  // 0.25 is not > 0.25
  EXPECT_EQ(Class(rq[0], 0).recall, 0.0);
}

TEST(DetectionEvalTest, ClassWithGtAndNoPredictionsCountsAsZero) {
  const DetEvalScene s{"s", {{Cube(0.5), 0}, {Cube(5), 3}}, {{Cube(0.5), 0, 0.9}}};
  const auto r = Eval({s});
  const ClassDetResult& c = Class(r[0], 3);
  EXPECT_TRUE(c.has_gt);
  EXPECT_EQ(c.num_pred, 0);
  EXPECT_EQ(c.ap, 0.0);
  EXPECT_EQ(c.recall, 0.0);
  EXPECT_EQ(r[0].classes_in_mean, 2);
  EXPECT_DOUBLE_EQ(r[0].map, 0.5);
  EXPECT_DOUBLE_EQ(r[0].ar, 0.5);
}

TEST(DetectionEvalTest, ClassWithPredictionsAndNoGtIsReportedButNotAveraged) {
  const DetEvalScene s{"s", {{Cube(0.5), 0}}, {{Cube(0.5), 0, 0.9}, {Cube(0.5), 7, 0.95}, {Cube(3), 7, 0.1}}};
  const auto r = Eval({s});
  const ClassDetResult& c = Class(r[0], 7);
  EXPECT_FALSE(c.has_gt);
  EXPECT_EQ(c.num_pred, 2);
  EXPECT_EQ(c.fp, 2);
  EXPECT_TRUE(std::isnan(c.ap));
  EXPECT_TRUE(std::isnan(c.recall));
  EXPECT_EQ(r[0].classes_in_mean, 1);
  EXPECT_EQ(r[0].map, 1.0);
  EXPECT_EQ(r[0].ar, 1.0);
  // Only such classes: mAP is NaN (nothing to average).
  EXPECT_TRUE(std::isnan(Eval({{"s", {}, {{Cube(0.5), 7, 0.9}}}})[0].map));
}

TEST(DetectionEvalTest, PredictionInASceneWithoutGtOfItsClassIsFalsePositive) {
  // Scene b has no class-0 GT (only class 1 at the same place); its class-0 box is a FP, ranked
  // above a's TP: rec [0 1] prec [0 .5] -> AP .5. Class 1 has GT and no predictions: AP 0.
  const DetEvalScene a{"a", {{Cube(0.5), 0}}, {{Cube(0.5), 0, 0.5}}};
  const DetEvalScene b{"b", {{Cube(0.5), 1}}, {{Cube(0.5), 0, 0.9}}};
  const DetEvalScene c{"c", {}, {}};
  const auto r = Eval({a, b, c});
  EXPECT_DOUBLE_EQ(Class(r[0], 0).ap, 0.5);
  EXPECT_EQ(Class(r[0], 0).fp, 1);
  EXPECT_EQ(Class(r[0], 1).ap, 0.0);
  EXPECT_DOUBLE_EQ(r[0].map, 0.25);
}

TEST(DetectionEvalTest, EachThresholdMatchesIndependently) {
  // .9 overlaps A with IoU 1/3: TP at 0.25, FP at 0.5; .8 is exact on A: FP at 0.25 (taken), TP at 0.5.
  const DetEvalScene s{"s", {{Cube(0.5), 0}}, {{Cube(1.0), 0, 0.9}, {Cube(0.5), 0, 0.8}}};
  const auto r = Eval({s});
  EXPECT_DOUBLE_EQ(Class(r[0], 0).ap, 1.0);
  EXPECT_DOUBLE_EQ(Class(r[1], 0).ap, 0.5);
}

TEST(DetectionEvalTest, RejectsBadInput) {
  EXPECT_THROW(Eval({{"s", {}, {{Cube(0), 0, std::nan("")}}}}), std::invalid_argument);
  EXPECT_THROW(Eval({{"s", {{Cube(0), -1}}, {}}}), std::invalid_argument);
  EXPECT_THROW(Eval({}, {1.0}), std::invalid_argument);
  EXPECT_THROW(Eval({}, {-0.1}), std::invalid_argument);
}

// ---- Randomized comparison against a brute-force implementation --------------------------------

std::vector<DetEvalScene> RandomScenes(std::mt19937& rng, int n_scenes, int classes, bool distinct_scores) {
  std::uniform_real_distribution<double> pos(0, 3), size(0.3, 1.5), u(0, 1);
  auto box = [&] { return Box(pos(rng), pos(rng), pos(rng) / 3, size(rng), size(rng), size(rng)); };
  std::vector<DetEvalScene> scenes(n_scenes);
  int next_score = 0;
  for (int s = 0; s < n_scenes; ++s) {
    scenes[s].name = "scene" + std::to_string(s);
    const int ng = rng() % 7, np = rng() % 16;
    for (int g = 0; g < ng; ++g) scenes[s].gt.push_back({box(), static_cast<int>(rng() % classes)});
    for (int p = 0; p < np; ++p) {
      ScoredBox3 d;
      if (ng && u(rng) < 0.6) {  // near a GT box
        const LabeledBox3& g = scenes[s].gt[rng() % ng];
        d.box = g.box;
        for (int k = 0; k < 3; ++k) d.box.centre[k] += 0.3 * (u(rng) - 0.5), d.box.size[k] *= 0.7 + 0.6 * u(rng);
        d.label = u(rng) < 0.9 ? g.label : static_cast<int>(rng() % classes);
      } else {
        d.box = box();
        d.label = rng() % classes;
      }
      d.score = distinct_scores ? u(rng) + 1e-9 * next_score++ : std::floor(u(rng) * 4) / 4;
      scenes[s].pred.push_back(d);
    }
  }
  return scenes;
}

// Corner-based IoU (a different code path from IoU3D).
double BruteIoU(const AxisBox3& a, const AxisBox3& b) {
  double lo_a[3], hi_a[3], lo_b[3], hi_b[3], inter = 1, va = 1, vb = 1;
  for (int k = 0; k < 3; ++k) {
    lo_a[k] = a.centre[k] - a.size[k] / 2, hi_a[k] = a.centre[k] + a.size[k] / 2;
    lo_b[k] = b.centre[k] - b.size[k] / 2, hi_b[k] = b.centre[k] + b.size[k] / 2;
    inter *= std::max(0.0, std::min(hi_a[k], hi_b[k]) - std::max(lo_a[k], lo_b[k]));
    va *= hi_a[k] - lo_a[k], vb *= hi_b[k] - lo_b[k];
  }
  return inter / (va + vb - inter);
}

struct Brute {
  double ap = 0, recall = 0;
  int npos = 0;
};

// Per class: sort by (score desc, global input index asc); greedy matching; AP as the sum over TPs
// of (1/npos) * max precision at this rank or later (interpolated precision at that recall).
Brute BruteClass(const std::vector<DetEvalScene>& scenes, int label, double thr) {
  struct D { double score; int order, scene; AxisBox3 box; };
  std::vector<D> d;
  Brute out;
  std::vector<std::vector<std::pair<AxisBox3, bool>>> gt(scenes.size());
  int order = 0;
  for (size_t s = 0; s < scenes.size(); ++s) {
    for (const auto& g : scenes[s].gt)
      if (g.label == label) gt[s].push_back({g.box, false}), ++out.npos;
    for (const auto& p : scenes[s].pred)
      if (p.label == label) d.push_back({p.score, order++, static_cast<int>(s), p.box});
  }
  std::sort(d.begin(), d.end(), [](const D& a, const D& b) {
    return a.score != b.score ? a.score > b.score : a.order < b.order;
  });
  std::vector<bool> tp(d.size());
  for (size_t i = 0; i < d.size(); ++i) {
    int best = -1;
    double best_iou = 0;
    for (size_t j = 0; j < gt[d[i].scene].size(); ++j) {
      const double iou = BruteIoU(d[i].box, gt[d[i].scene][j].first);
      if (best < 0 || iou > best_iou) best = static_cast<int>(j), best_iou = iou;
    }
    if (best >= 0 && best_iou > thr && !gt[d[i].scene][best].second) gt[d[i].scene][best].second = true, tp[i] = true;
  }
  if (out.npos == 0) return out;
  std::vector<double> prec(d.size());
  int ntp = 0;
  for (size_t i = 0; i < d.size(); ++i) ntp += tp[i], prec[i] = static_cast<double>(ntp) / (i + 1);
  for (size_t i = 0; i < d.size(); ++i) {
    if (!tp[i]) continue;
    double best = 0;
    for (size_t j = i; j < d.size(); ++j) best = std::max(best, prec[j]);
    out.ap += best / out.npos;
  }
  out.recall = static_cast<double>(ntp) / out.npos;
  return out;
}

void CompareWithBrute(const std::vector<DetEvalScene>& scenes, int classes) {
  DetEvalOptions o;
  o.iou_thresholds = {0.1, 0.25, 0.5};
  o.threads = 3;
  const auto r = EvaluateDetections(scenes, o);
  o.threads = 1;
  const auto r1 = EvaluateDetections(scenes, o);
  for (size_t t = 0; t < r.size(); ++t) {
    double sum = 0;
    int n = 0;
    for (int c = 0; c < classes; ++c) {
      const Brute b = BruteClass(scenes, c, o.iou_thresholds[t]);
      const auto it = std::find_if(r[t].classes.begin(), r[t].classes.end(), [&](const auto& x) { return x.label == c; });
      if (it == r[t].classes.end()) {
        EXPECT_EQ(b.npos, 0);
        continue;
      }
      if (b.npos == 0) {
        EXPECT_FALSE(it->has_gt);
        continue;
      }
      EXPECT_NEAR(it->ap, b.ap, 1e-12) << "class " << c << " thr " << o.iou_thresholds[t];
      EXPECT_NEAR(it->recall, b.recall, 1e-15);
      sum += b.ap, ++n;
    }
    EXPECT_NEAR(r[t].map, sum / n, 1e-12);
    EXPECT_EQ(r[t].map, r1[t].map) << "thread count changed the result";
    EXPECT_EQ(r[t].ar, r1[t].ar);
  }
}

TEST(DetectionEvalTest, RandomizedMatchesBruteForceDistinctScores) {
  std::mt19937 rng(12345);
  for (int round = 0; round < 4; ++round) CompareWithBrute(RandomScenes(rng, 300, 6, true), 6);
}

TEST(DetectionEvalTest, RandomizedMatchesBruteForceTiedScoresStable) {
  std::mt19937 rng(777);
  for (int round = 0; round < 3; ++round) CompareWithBrute(RandomScenes(rng, 200, 4, false), 4);
}

// ---- numpy reference (optional) ------------------------------------------------------------------

const char* kNumpyScript = R"PY(
import json, sys
import numpy as np
data = json.load(open(sys.argv[1]))
out = {}
for thr in data["thresholds"]:
    res = {}
    for c in range(data["classes"]):
        gt = {}; npos = 0
        for s, sc in enumerate(data["scenes"]):
            b = [g[:6] for g in sc["gt"] if g[6] == c]
            gt[s] = {"bbox": np.array(b), "det": [False] * len(b)}; npos += len(b)
        ids, conf, bb = [], [], []
        for s, sc in enumerate(data["scenes"]):
            for p in sc["pred"]:
                if p[6] == c: ids.append(s); conf.append(p[7]); bb.append(p[:6])
        if npos == 0: continue
        if not ids: res[str(c)] = [0.0.hex(), 0.0.hex()]; continue
        order = np.argsort(-np.array(conf), kind="stable")
        tp = np.zeros(len(ids)); fp = np.zeros(len(ids))
        for d, k in enumerate(order):
            R = gt[ids[k]]; b = np.array(bb[k]); ovmax = -np.inf
            for j in range(R["bbox"].shape[0]):
                g = R["bbox"][j]
                lo = np.maximum(b[:3] - b[3:] / 2, g[:3] - g[3:] / 2)
                hi = np.minimum(b[:3] + b[3:] / 2, g[:3] + g[3:] / 2)
                inter = np.prod(np.maximum(hi - lo, 0.0))
                iou = inter / (np.prod(b[3:]) + np.prod(g[3:]) - inter)
                if iou > ovmax: ovmax = iou; jmax = j
            if ovmax > thr and not R["det"][jmax]: tp[d] = 1.; R["det"][jmax] = 1
            else: fp[d] = 1.
        fp = np.cumsum(fp); tp = np.cumsum(tp)
        rec = tp / float(npos)
        prec = tp / np.maximum(tp + fp, np.finfo(np.float64).eps)
        mrec = np.concatenate(([0.], rec, [1.])); mpre = np.concatenate(([0.], prec, [0.]))
        for i in range(mpre.size - 1, 0, -1): mpre[i - 1] = np.maximum(mpre[i - 1], mpre[i])
        i = np.where(mrec[1:] != mrec[:-1])[0]
        ap = np.sum((mrec[i + 1] - mrec[i]) * mpre[i + 1])
        res[str(c)] = [float(ap).hex(), float(rec[-1]).hex()]
    out[str(thr)] = res
json.dump(out, open(sys.argv[2], "w"))
)PY";

TEST(DetectionEvalTest, BitIdenticalToNumpyReimplementation) {
  ASSERT_EQ(std::system("/usr/bin/python3 -c 'import numpy' >/dev/null 2>&1"), 0) << "Debian's python3-numpy (scripts/install-deps.sh)";
  testing::TempDir dir;
  std::mt19937 rng(4242);
  // Larger scenes so that classes have > 128 predictions (numpy's pairwise blocks).
  std::vector<DetEvalScene> scenes = RandomScenes(rng, 150, 3, true);
  nlohmann::json j;
  j["classes"] = 3;
  j["thresholds"] = {0.25, 0.5};
  for (const DetEvalScene& s : scenes) {
    nlohmann::json js;
    js["gt"] = nlohmann::json::array();
    js["pred"] = nlohmann::json::array();
    for (const auto& g : s.gt)
      js["gt"].push_back({g.box.centre[0], g.box.centre[1], g.box.centre[2], g.box.size[0], g.box.size[1], g.box.size[2], g.label});
    for (const auto& p : s.pred)
      js["pred"].push_back({p.box.centre[0], p.box.centre[1], p.box.centre[2], p.box.size[0], p.box.size[1], p.box.size[2], p.label, p.score});
    j["scenes"].push_back(js);
  }
  std::ofstream(dir / "in.json") << j.dump();
  std::ofstream(dir / "ref.py") << kNumpyScript;
  const std::string cmd = "/usr/bin/python3 '" + (dir / "ref.py").string() + "' '" + (dir / "in.json").string() +
                          "' '" + (dir / "out.json").string() + "'";
  ASSERT_EQ(std::system(cmd.c_str()), 0);
  const nlohmann::json ref = ParseJsonFile(dir / "out.json");
  const auto r = Eval(scenes);
  int compared = 0;
  for (const ThresholdDetResult& t : r) {
    const nlohmann::json& rt = ref.at(FormatDouble(t.iou));  // Python's str(0.25), str(0.5)
    for (const ClassDetResult& c : t.classes) {
      if (!c.has_gt) continue;
      const auto& pair = rt.at(std::to_string(c.label));
      EXPECT_EQ(c.ap, std::strtod(pair[0].get<std::string>().c_str(), nullptr)) << "class " << c.label << " thr " << t.iou;
      EXPECT_EQ(c.recall, std::strtod(pair[1].get<std::string>().c_str(), nullptr));
      EXPECT_GT(c.num_pred, 128);
      ++compared;
    }
  }
  EXPECT_EQ(compared, 6);
}

}  // namespace
}  // namespace gtforge
