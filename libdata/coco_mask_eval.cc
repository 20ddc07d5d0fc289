#include "libdata/coco_mask_eval.h"

#include <algorithm>
#include <limits>
#include <map>
#include <numeric>
#include <stdexcept>

#include "libdata/parallel.h"

namespace gtforge {

namespace {

// numpy's np.spacing(1): the precision denominators' epsilon in accumulate().
constexpr double kSpacingOne = std::numeric_limits<double>::epsilon();

// Indices of `scores` in decreasing order, ties in input order (np.argsort(-s, kind='mergesort')).
std::vector<int> StableDescending(const std::vector<double>& scores) {
  std::vector<int> order(scores.size());
  std::iota(order.begin(), order.end(), 0);
  std::stable_sort(order.begin(), order.end(), [&](int a, int b) { return scores[a] > scores[b]; });
  return order;
}

// evaluateImg's result for one cell: the kept detections' scores (sorted) and, per area range
// and IoU threshold, whether each was matched and whether it is ignored.
struct CellMatches {
  int image = 0;
  std::vector<double> scores;
  struct Area {
    long long num_gt = 0;                    // GTs in the range
    std::vector<std::vector<char>> matched;  // [t][d]
    std::vector<std::vector<char>> ignored;  // [t][d]
  };
  std::vector<Area> areas;  // per params.area_ranges
};

bool Outside(long long area, const std::pair<double, double>& range) {
  return static_cast<double>(area) < range.first || static_cast<double>(area) > range.second;
}

// evaluateImg for one area range, on the detections' IoUs with the GTs (input GT order).
CellMatches::Area MatchInRange(const std::vector<CocoMaskRef>& dts, const std::vector<CocoMaskRef>& gts,
                               const std::vector<std::vector<double>>& ious, const std::pair<double, double>& range,
                               const CocoEvalParams& p) {
  CellMatches::Area a;
  const size_t G = gts.size(), D = dts.size();
  std::vector<char> gt_ignored(G);
  std::vector<int> gt_order;  // kept GTs first, then the ignored ones (np.argsort, mergesort)
  for (size_t g = 0; g < G; ++g) {
    gt_ignored[g] = Outside(gts[g].area, range);
    if (!gt_ignored[g]) gt_order.push_back(static_cast<int>(g)), ++a.num_gt;
  }
  for (size_t g = 0; g < G; ++g)
    if (gt_ignored[g]) gt_order.push_back(static_cast<int>(g));
  for (double t : p.iou_thresholds) {
    std::vector<char> gt_taken(G, 0), dt_matched(D, 0), dt_ignored(D, 0);
    for (size_t d = 0; d < D && G > 0; ++d) {
      double best = std::min(t, 1 - 1e-10);
      int match = -1;
      for (int g : gt_order) {
        if (gt_taken[g]) continue;
        if (match > -1 && !gt_ignored[match] && gt_ignored[g]) break;
        if (ious[d][g] < best) continue;
        best = ious[d][g];
        match = g;
      }
      if (match < 0) continue;
      gt_taken[match] = 1;
      dt_matched[d] = 1;
      dt_ignored[d] = gt_ignored[match];
    }
    for (size_t d = 0; d < D; ++d)
      if (!dt_matched[d] && Outside(dts[d].area, range)) dt_ignored[d] = 1;
    a.matched.push_back(std::move(dt_matched));
    a.ignored.push_back(std::move(dt_ignored));
  }
  return a;
}

CellMatches EvaluateCell(const CocoEvalCell& c, const CocoEvalParams& p) {
  if (c.dts.size() != c.dt_scores.size()) throw std::invalid_argument("EvaluateCocoMasks: dts and dt_scores differ in size");
  CellMatches m;
  m.image = c.image;
  std::vector<int> order = StableDescending(c.dt_scores);
  if (order.size() > static_cast<size_t>(p.max_dets.back())) order.resize(p.max_dets.back());
  std::vector<CocoMaskRef> dts;
  for (int d : order) {
    dts.push_back(c.dts[d]);
    m.scores.push_back(c.dt_scores[d]);
  }
  const std::vector<std::vector<double>> ious = CocoIouMatrix(dts, c.gts);
  for (const auto& range : p.area_ranges) m.areas.push_back(MatchInRange(dts, c.gts, ious, range, p));
  return m;
}

// accumulate() for one category, area range and maxDet: fills precision[t][r] (when `precision`
// is given) and recall[t]. `cells` hold at least one GT or detection each, in image order.
void Accumulate(const std::vector<const CellMatches*>& cells, size_t area, int max_det, const CocoEvalParams& p,
                std::vector<std::vector<double>>* precision, std::vector<double>& recall) {
  std::vector<double> scores;
  std::vector<std::pair<const CellMatches*, int>> source;  // (cell, detection index)
  long long npig = 0;
  for (const CellMatches* c : cells) {
    const int n = std::min<int>(max_det, static_cast<int>(c->scores.size()));
    for (int d = 0; d < n; ++d) {
      scores.push_back(c->scores[d]);
      source.push_back({c, d});
    }
    npig += c->areas[area].num_gt;
  }
  if (cells.empty() || npig == 0) return;  // stays -1
  const std::vector<int> order = StableDescending(scores);
  const size_t T = p.iou_thresholds.size(), R = p.rec_thresholds.size(), nd = order.size();
  for (size_t t = 0; t < T; ++t) {
    std::vector<double> rc(nd), pr(nd);
    double tp = 0, fp = 0;
    for (size_t i = 0; i < nd; ++i) {
      const auto [cell, d] = source[order[i]];
      const CellMatches::Area& a = cell->areas[area];
      if (!a.ignored[t][d]) (a.matched[t][d] ? tp : fp) += 1;  // an ignored one repeats the last point
      rc[i] = tp / static_cast<double>(npig);
      pr[i] = tp / (fp + tp + kSpacingOne);
    }
    recall[t] = nd ? rc.back() : 0;
    if (!precision) continue;
    for (size_t i = nd - (nd > 0); i > 0; --i)
      if (pr[i] > pr[i - 1]) pr[i - 1] = pr[i];
    std::vector<double>& q = (*precision)[t];
    q.assign(R, 0.0);
    for (size_t r = 0; r < R; ++r) {
      const size_t i = std::lower_bound(rc.begin(), rc.end(), p.rec_thresholds[r]) - rc.begin();
      if (i >= nd) break;  // pycocotools' IndexError: this and every higher recall stay 0
      q[r] = pr[i];
    }
  }
}

// Mean of the entries > -1 of `values`, -1 when there are none (summarize()'s rule).
double MeanOfValid(const std::vector<double>& values) {
  double sum = 0;
  long long n = 0;
  for (double v : values)
    if (v > -1) {
      sum += v;
      ++n;
    }
  return n ? sum / static_cast<double>(n) : -1;
}

}  // namespace

std::vector<double> NumpyLinspace(double start, double stop, int num) {
  std::vector<double> y(num);
  const double step = (stop - start) / (num - 1);
  for (int i = 0; i < num; ++i) y[i] = i * step + start;
  if (num > 1) y[num - 1] = stop;
  return y;
}

CocoEvalParams DefaultCocoEvalParams() {
  CocoEvalParams p;
  p.iou_thresholds = NumpyLinspace(0.5, 0.95, 10);
  p.rec_thresholds = NumpyLinspace(0.0, 1.0, 101);
  return p;
}

std::vector<std::vector<double>> CocoIouMatrix(const std::vector<CocoMaskRef>& dts, const std::vector<CocoMaskRef>& gts) {
  std::vector<std::vector<double>> ious(dts.size(), std::vector<double>(gts.size(), 0.0));
  for (size_t d = 0; d < dts.size(); ++d)
    for (size_t g = 0; g < gts.size(); ++g) ious[d][g] = RleIou(*dts[d].rle, dts[d].area, *gts[g].rle, gts[g].area);
  return ious;
}

double CategoryApAt(const CocoCategoryScores& c, size_t t) { return MeanOfValid(c.precision.at(t)); }

double CategoryAr(const CocoCategoryScores& c) { return c.recall.empty() ? -1 : MeanOfValid(c.recall.back()); }

CocoMaskScores EvaluateCocoMasks(const std::vector<CocoEvalCell>& cells, const std::vector<int>& categories,
                                 const CocoEvalParams& p, int threads) {
  if (p.max_dets.empty() || p.iou_thresholds.empty() || p.area_ranges.empty())
    throw std::invalid_argument("EvaluateCocoMasks: empty parameters");
  CocoMaskScores s;
  s.params = p;
  std::vector<const CocoEvalCell*> scored;
  for (const CocoEvalCell& c : cells) {
    if (c.gts.empty() && c.dts.empty()) continue;  // evaluateImg returns None
    if (std::find(categories.begin(), categories.end(), c.category) == categories.end()) continue;
    scored.push_back(&c);
  }
  std::vector<CellMatches> matches(scored.size());
  ParallelFor(static_cast<int>(scored.size()), threads, [&](int i) { matches[i] = EvaluateCell(*scored[i], p); });
  std::map<int, std::vector<const CellMatches*>> by_category;
  for (size_t i = 0; i < scored.size(); ++i) by_category[scored[i]->category].push_back(&matches[i]);
  const size_t T = p.iou_thresholds.size(), R = p.rec_thresholds.size(), M = p.max_dets.size(), A = p.area_ranges.size();
  std::vector<std::vector<double>> area_precision(A), area_recall(A);  // maxDets[-1], every category
  std::vector<std::vector<double>> all_recall(M);                       // area 'all', per maxDets
  for (int k : categories) {
    CocoCategoryScores cs;
    cs.category = k;
    std::vector<const CellMatches*>& ptrs = by_category[k];
    std::stable_sort(ptrs.begin(), ptrs.end(), [](const CellMatches* a, const CellMatches* b) { return a->image < b->image; });
    for (const CellMatches* m : ptrs) {
      cs.num_gt += m->areas[0].num_gt;
      cs.num_dt += static_cast<long long>(m->scores.size());
    }
    for (size_t a = 0; a < A; ++a) {
      std::vector<std::vector<double>> precision(T, std::vector<double>(R, -1.0));
      std::vector<std::vector<double>> recall(M, std::vector<double>(T, -1.0));
      for (size_t m = 0; m < M; ++m) {
        if (a > 0 && m + 1 < M) continue;  // other areas: summarize() reads maxDets[-1] only
        Accumulate(ptrs, a, p.max_dets[m], p, m + 1 == M ? &precision : nullptr, recall[m]);
      }
      for (const std::vector<double>& row : precision) area_precision[a].insert(area_precision[a].end(), row.begin(), row.end());
      area_recall[a].insert(area_recall[a].end(), recall.back().begin(), recall.back().end());
      if (a > 0) continue;
      for (size_t m = 0; m < M; ++m) all_recall[m].insert(all_recall[m].end(), recall[m].begin(), recall[m].end());
      cs.precision = std::move(precision);
      cs.recall = std::move(recall);
    }
    std::vector<double> flat;
    for (const std::vector<double>& row : cs.precision) flat.insert(flat.end(), row.begin(), row.end());
    cs.ap = MeanOfValid(flat);
    s.categories.push_back(std::move(cs));
  }
  s.ap = MeanOfValid(area_precision[0]);
  // AP at one IoU threshold: the thresholds equal to it (np.where(iouThr == p.iouThrs)).
  auto ap_at = [&](double iou) {
    std::vector<double> v;
    for (const CocoCategoryScores& c : s.categories)
      for (size_t t = 0; t < T; ++t)
        if (p.iou_thresholds[t] == iou) v.insert(v.end(), c.precision[t].begin(), c.precision[t].end());
    return MeanOfValid(v);
  };
  s.ap50 = ap_at(0.5);
  s.ap75 = ap_at(0.75);
  for (size_t m = 0; m < M; ++m) s.ar.push_back(MeanOfValid(all_recall[m]));
  for (size_t a = 0; a < A; ++a) {
    s.ap_by_area.push_back(MeanOfValid(area_precision[a]));
    s.ar_by_area.push_back(MeanOfValid(area_recall[a]));
  }
  return s;
}

}  // namespace gtforge
