// Vector voting (PVNet's RANSAC voting); the steps are listed in libdata/keypoint_voting.h.
#include <algorithm>
#include <cmath>
#include <numeric>

#include "libdata/keypoint_voting.h"
#include "libdata/keypoint_voting_internal.h"

namespace gtforge {

using namespace voting_internal;

namespace {

// The intersection of the lines a + s va and b + t vb; false when they are (nearly) parallel.
bool LineIntersection(const Eigen::Vector2d& a, const Eigen::Vector2d& va, const Eigen::Vector2d& b,
                      const Eigen::Vector2d& vb, Eigen::Vector2d& x) {
  const double det = va.y() * vb.x() - va.x() * vb.y();  // of [va, -vb]
  if (std::abs(det) < 1e-6) return false;
  const Eigen::Vector2d ab = b - a;
  const double s = (ab.y() * vb.x() - ab.x() * vb.y()) / det;
  x = a + s * va;
  return std::isfinite(x.x()) && std::isfinite(x.y());
}

// The point nearest (in squared distance) to the lines of the pixels pointing at x; false when
// their lines are (nearly) parallel.
bool NearestToLines(const VectorPixels& all, float cos_t, Eigen::Vector2d& x) {
  double s[5];
  PointingLineSums(all, static_cast<float>(x.x()), static_cast<float>(x.y()), cos_t, s);
  Eigen::Matrix2d a;
  a << s[0], s[1], s[1], s[2];
  if (!(a.determinant() > 1e-9 * (1 + a.trace() * a.trace()))) return false;
  x = x.cast<float>().cast<double>() + a.ldlt().solve(Eigen::Vector2d(s[3], s[4]));
  return true;
}

VotedKeypoint VoteOne(const KeypointMaps& maps, int k, const VotingOptions& o, const PixelBox& box,
                      const std::vector<int>& scoring_pixels) {
  const int n_pix = maps.pixel_count();
  Random rng = Random::For({o.seed, static_cast<uint64_t>(k)});
  VectorPixels all(n_pix);
  for (int p = 0; p < n_pix; ++p) {
    const size_t i = 2 * (static_cast<size_t>(p) * maps.keypoints + k);
    all.Add(maps.pixels[p], maps.vectors[i], maps.vectors[i + 1]);
  }
  VectorPixels scoring(scoring_pixels.size());
  for (int p : scoring_pixels) scoring.Add(maps.pixels[p], all.vx[p], all.vy[p]);
  const float cos_t = static_cast<float>(o.inlier_cos);

  std::vector<Eigen::Vector2d> hyps;
  std::vector<double> counts;
  int best = -1;
  for (int round = 0; round < o.max_rounds; ++round) {
    for (int i = 0; i < o.pairs; ++i) {
      int a = 0, b = 0;
      DrawPair(maps.pixels, 2.f, rng, a, b);
      Eigen::Vector2d h;
      if (!LineIntersection(maps.pixels[a].cast<double>(), {all.vx[a], all.vy[a]}, maps.pixels[b].cast<double>(),
                            {all.vx[b], all.vy[b]}, h))
        continue;
      hyps.push_back(h);
      counts.push_back(CountPointingAt(scoring, static_cast<float>(h.x()), static_cast<float>(h.y()), cos_t));
      if (best < 0 || counts.back() > counts[best]) best = static_cast<int>(hyps.size()) - 1;
    }
    if (best < 0) continue;
    const double ratio = counts[best] / scoring.u.size();
    if (1 - std::pow(1 - ratio * ratio, static_cast<double>(hyps.size())) > o.confidence) break;
  }
  VotedKeypoint out;
  out.hypotheses = static_cast<int>(hyps.size());
  if (best < 0) {  // every pair was parallel
    out.point = out.mean = ((box.lo + box.hi) / 2).cast<double>();
    return out;
  }
  // Least squares over the winner's inliers among all pixels, twice (inliers re-chosen).
  Eigen::Vector2d x = hyps[best];
  for (int step = 0; step < 2; ++step)
    if (!NearestToLines(all, cos_t, x)) break;
  out.point = x;
  out.inliers = CountPointingAt(all, static_cast<float>(x.x()), static_cast<float>(x.y()), cos_t);
  out.confidence = static_cast<double>(out.inliers) / n_pix;
  // PVNet's uncertainty: the best-supported hypotheses weighted by their inlier counts.
  std::vector<int> order(hyps.size());
  std::iota(order.begin(), order.end(), 0);
  const size_t top = std::min<size_t>(order.size(), o.candidates);
  std::partial_sort(order.begin(), order.begin() + top, order.end(),
                    [&](int a, int b) { return counts[a] > counts[b] || (counts[a] == counts[b] && a < b); });
  std::vector<Eigen::Vector2d> top_h;
  std::vector<double> top_w;
  for (size_t i = 0; i < top; ++i) top_h.push_back(hyps[order[i]]), top_w.push_back(counts[order[i]]);
  WeightedSpread(top_h, top_w, out.mean, out.covariance);
  return out;
}

}  // namespace

std::vector<VotedKeypoint> VoteKeypointsByVector(const KeypointMaps& maps, const VotingOptions& options) {
  options.Check();
  CheckKeypointMaps(maps, false, true);
  return VoteEveryKeypoint(maps, options, VoteOne);
}

}  // namespace gtforge
