// Distance voting (seed 002 §4.1); the steps are listed in libdata/keypoint_voting.h.
#include <algorithm>
#include <cmath>

#include "libdata/keypoint_voting.h"
#include "libdata/keypoint_voting_internal.h"

namespace gtforge {

using namespace voting_internal;

namespace {

// Circle-circle intersections of (pa, ra) and (pb, rb): 0, 1 or 2 points appended to `out`.
void CircleIntersections(const Eigen::Vector2d& pa, double ra, const Eigen::Vector2d& pb, double rb,
                         std::vector<Eigen::Vector2d>& out) {
  const Eigen::Vector2d ab = pb - pa;
  const double dist = ab.norm();
  if (!(dist > 0)) return;
  const double a = (ra * ra - rb * rb + dist * dist) / (2 * dist);
  const double h2 = ra * ra - a * a;
  if (h2 < 0) return;  // disjoint or one inside the other: ignored, as the paper does
  const Eigen::Vector2d dir = ab / dist, mid = pa + a * dir, perp(-dir.y(), dir.x());
  const double h = std::sqrt(h2);
  out.push_back(mid + h * perp);
  if (h > 0) out.push_back(mid - h * perp);
}

// Gauss-Newton on sum (|x - p| - d_p)^2 over the pixels agreeing with x (re-chosen each step).
Eigen::Vector2d Refine(const DistanceBand& all, Eigen::Vector2d x) {
  for (int step = 0; step < 5; ++step) {
    double s[5];  // J^T J = [a b; b c], J^T r = [ra rb]
    BandNormalEquations(all, static_cast<float>(x.x()), static_cast<float>(x.y()), s);
    const double a = s[0], b = s[1], c = s[2], ra = s[3], rb = s[4];
    const double det = a * c - b * b, trace = a + c;
    if (!(det > 1e-9 * (1 + trace * trace))) break;
    const Eigen::Vector2d delta((c * ra - b * rb) / det, (a * rb - b * ra) / det);
    x -= delta;
    if (delta.squaredNorm() < 1e-6) break;  // 1e-3 px: the float sums' resolution
  }
  return x;
}

VotedKeypoint VoteOne(const KeypointMaps& maps, int k, const VotingOptions& o, const PixelBox& box,
                      const std::vector<int>& scoring_pixels) {
  const int n_pix = maps.pixel_count();
  Random rng = Random::For({o.seed, static_cast<uint64_t>(k)});
  std::vector<float> d(n_pix);
  DistanceBand all(n_pix);
  for (int p = 0; p < n_pix; ++p) {
    d[p] = maps.distances[static_cast<size_t>(p) * maps.keypoints + k];
    all.Add(maps.pixels[p], d[p], static_cast<float>(o.tolerance));
  }

  // 1-2: hypotheses from circle pairs, inside the mask's neighbourhood.
  const double grow = o.neighbourhood * box.Side();
  const Eigen::Vector2d lo = box.lo.cast<double>().array() - grow, hi = box.hi.cast<double>().array() + grow;
  std::vector<Eigen::Vector2d> hyps, found;
  for (int i = 0; i < o.pairs; ++i) {
    int a = 0, b = 0;
    DrawPair(maps.pixels, 2.f, rng, a, b);
    found.clear();
    CircleIntersections(maps.pixels[a].cast<double>(), d[a], maps.pixels[b].cast<double>(), d[b], found);
    for (const Eigen::Vector2d& h : found)
      if ((h.array() >= lo.array()).all() && (h.array() <= hi.array()).all()) hyps.push_back(h);
  }
  VotedKeypoint out;
  out.hypotheses = static_cast<int>(hyps.size());
  if (hyps.empty()) {  // no pair of circles met: report the mask centre with no support
    out.point = out.mean = ((box.lo + box.hi) / 2).cast<double>();
    return out;
  }
  // 3: the densest circular window.
  const double window = o.window_px > 0 ? o.window_px : std::max(3.0, 0.05 * box.Diagonal());
  const double w2 = window * window;
  // Hypotheses binned in cells at least the window's size: a window meets only the 3 x 3 cells
  // around its centre's (the counts are those of the all-pairs search).
  const double cell = std::max(window, (hi - lo).maxCoeff() / 512);  // at most 513 x 513 cells
  auto cell_of = [&](const Eigen::Vector2d& h) {
    return Eigen::Vector2i(static_cast<int>((h.x() - lo.x()) / cell), static_cast<int>((h.y() - lo.y()) / cell));
  };
  const Eigen::Vector2i cells = cell_of(hi) + Eigen::Vector2i(1, 1);
  // The grid as one array sorted by cell (row-major): a row's 3 cells are one contiguous run.
  std::vector<int> cell_id(hyps.size()), start(static_cast<size_t>(cells.x()) * cells.y() + 1, 0);
  for (size_t i = 0; i < hyps.size(); ++i) {
    const Eigen::Vector2i c = cell_of(hyps[i]);
    cell_id[i] = c.y() * cells.x() + c.x();
    ++start[cell_id[i] + 1];
  }
  for (size_t c = 1; c < start.size(); ++c) start[c] += start[c - 1];
  std::vector<double> gx(hyps.size()), gy(hyps.size());
  {
    std::vector<int> fill(start.begin(), start.end() - 1);
    for (size_t i = 0; i < hyps.size(); ++i) {
      const int at = fill[cell_id[i]]++;
      gx[at] = hyps[i].x(), gy[at] = hyps[i].y();
    }
  }
  int best_density = -1;
  size_t centre = 0;
  for (size_t i = 0; i < hyps.size(); ++i) {
    const int cx = cell_id[i] % cells.x(), cy = cell_id[i] / cells.x();
    const int x0 = std::max(0, cx - 1), x1 = std::min(cells.x() - 1, cx + 1);
    int density = 0;
    for (int y = std::max(0, cy - 1); y <= std::min(cells.y() - 1, cy + 1); ++y) {
      const int first = start[y * cells.x() + x0], last = start[y * cells.x() + x1 + 1];
      density += CountWithin(gx.data() + first, gy.data() + first, last - first, hyps[i].x(), hyps[i].y(), w2);
    }
    if (density > best_density) best_density = density, centre = i;
  }
  std::vector<Eigen::Vector2d> in_window;
  for (const Eigen::Vector2d& h : hyps)
    if ((h - hyps[centre]).squaredNorm() <= w2) in_window.push_back(h);
  std::vector<Eigen::Vector2d> candidates;
  const size_t n_cand = std::min<size_t>(in_window.size(), o.candidates);
  for (size_t i = 0; i < n_cand; ++i) candidates.push_back(in_window[i * in_window.size() / n_cand]);

  // 4: score each candidate by the scoring pixels' agreement (Eq. 1).
  DistanceBand scoring(scoring_pixels.size());
  for (int p : scoring_pixels) scoring.Add(maps.pixels[p], d[p], static_cast<float>(o.tolerance));
  std::vector<double> scores(candidates.size());
  size_t best = 0;
  for (size_t c = 0; c < candidates.size(); ++c) {
    scores[c] = CountInBand(scoring, static_cast<float>(candidates[c].x()), static_cast<float>(candidates[c].y()));
    if (scores[c] > scores[best]) best = c;
  }
  // 5: refine the best, then the paper's mean and covariance (Eq. 2, 3).
  out.point = Refine(all, candidates[best]);
  out.inliers = CountInBand(all, static_cast<float>(out.point.x()), static_cast<float>(out.point.y()));
  out.confidence = static_cast<double>(out.inliers) / n_pix;
  WeightedSpread(candidates, scores, out.mean, out.covariance);
  return out;
}

}  // namespace

std::vector<VotedKeypoint> VoteKeypointsByDistance(const KeypointMaps& maps, const VotingOptions& options) {
  options.Check();
  CheckKeypointMaps(maps, true, false);
  return VoteEveryKeypoint(maps, options, VoteOne);
}

}  // namespace gtforge
