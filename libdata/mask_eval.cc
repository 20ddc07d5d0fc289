#include "libdata/mask_eval.h"

#include <algorithm>
#include <cmath>
#include <numeric>
#include <stdexcept>

namespace gtforge {

double LinearQuantile(const std::vector<double>& v, double q) {
  if (v.empty()) throw std::invalid_argument("LinearQuantile: no values");
  const double h = (static_cast<double>(v.size()) - 1) * q;
  const size_t lo = static_cast<size_t>(std::floor(h));
  if (lo + 1 >= v.size()) return v.back();
  return v[lo] + (h - static_cast<double>(lo)) * (v[lo + 1] - v[lo]);
}

IouSummary SummarizeIous(const std::vector<double>& ious) {
  IouSummary s;
  s.count = static_cast<long long>(ious.size());
  if (ious.empty()) return s;
  std::vector<double> v = ious;
  std::sort(v.begin(), v.end());
  s.mean = std::accumulate(v.begin(), v.end(), 0.0) / static_cast<double>(v.size());
  s.min = v.front();
  s.max = v.back();
  s.q10 = LinearQuantile(v, 0.1);
  s.q25 = LinearQuantile(v, 0.25);
  s.median = LinearQuantile(v, 0.5);
  s.q75 = LinearQuantile(v, 0.75);
  s.q90 = LinearQuantile(v, 0.9);
  long long above70 = 0, above50 = 0;
  for (double x : v) {
    above70 += x > 0.7;
    above50 += x >= 0.5;
  }
  s.ap70 = static_cast<double>(above70) / static_cast<double>(v.size());
  s.share_50 = static_cast<double>(above50) / static_cast<double>(v.size());
  return s;
}

std::vector<int> AssignDetectionsToGts(const std::vector<std::vector<double>>& ious, const std::vector<double>& scores,
                                       size_t G) {
  if (ious.size() != scores.size()) throw std::invalid_argument("AssignDetectionsToGts: sizes differ");
  for (const std::vector<double>& row : ious)
    if (row.size() != G) throw std::invalid_argument("AssignDetectionsToGts: a row does not cover every GT");
  std::vector<int> order(scores.size());
  std::iota(order.begin(), order.end(), 0);
  std::stable_sort(order.begin(), order.end(), [&](int a, int b) { return scores[a] > scores[b]; });
  std::vector<int> assigned(G, -1);
  for (int d : order) {
    int best = -1;
    for (size_t g = 0; g < G; ++g)
      if (assigned[g] < 0 && ious[d][g] > 0 && (best < 0 || ious[d][g] > ious[d][best])) best = static_cast<int>(g);
    if (best >= 0) assigned[best] = d;
  }
  return assigned;
}

}  // namespace gtforge
