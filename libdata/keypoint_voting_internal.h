// Pieces shared by the two voting decoders (libdata/distance_voting.cc, vector_voting.cc).
#pragma once

#include <Eigen/Core>
#include <algorithm>
#include <vector>

#include "libdata/keypoint_voting.h"
#include "libdata/random.h"

namespace gtforge::voting_internal {

// The mask's bounding box (pixel centres).
struct PixelBox {
  Eigen::Vector2f lo, hi;
  float Side() const { return std::max(hi.x() - lo.x(), hi.y() - lo.y()) + 1.f; }
  float Diagonal() const { return (hi - lo + Eigen::Vector2f::Ones()).norm(); }
};
PixelBox BoxOf(const std::vector<Eigen::Vector2f>& pixels);

// The scoring pixels: all, or a seeded subset of options.score_pixels (sorted, so memory order),
// drawn once per instance (the same for every keypoint) from its own stream of options.seed.
std::vector<int> ScoringPixels(int pixel_count, const VotingOptions& options);

// Both decoders' entry: vote_one(maps, k, options, box, scoring) for every keypoint k, on the
// mask's box and one scoring subset per instance.
template <typename VoteOne>
std::vector<VotedKeypoint> VoteEveryKeypoint(const KeypointMaps& maps, const VotingOptions& options,
                                             VoteOne vote_one) {
  const PixelBox box = BoxOf(maps.pixels);
  const std::vector<int> scoring = ScoringPixels(maps.pixel_count(), options);
  std::vector<VotedKeypoint> out;
  for (int k = 0; k < maps.keypoints; ++k) out.push_back(vote_one(maps, k, options, box, scoring));
  return out;
}

// Two distinct pixel indices, at least `min_px` apart when the draw allows it (4 tries).
void DrawPair(const std::vector<Eigen::Vector2f>& pixels, float min_px, Random& rng, int& a, int& b);

// Weighted mean of `points` (weights `w`) and their weighted covariance about it (0 when sum w = 0).
void WeightedSpread(const std::vector<Eigen::Vector2d>& points, const std::vector<double>& w,
                    Eigen::Vector2d& mean, Eigen::Matrix2d& covariance);

// Distance voting's pixels as float arrays: position, predicted distance and the squared bounds
// of its agreement band, |r - d| < tolerance * max(d, 1)  <=>  lo2 < r^2 < hi2 (lo2 = -1 when
// the band reaches 0), so the loops need no square root.
struct DistanceBand {
  std::vector<float> u, v, d, lo2, hi2;
  explicit DistanceBand(size_t reserve);
  void Add(const Eigen::Vector2f& p, float dist, float tolerance);
  int size() const { return static_cast<int>(u.size()); }
};
// How many pixels agree with the point (hx, hy) (voting_kernels.cc, vectorised).
int CountInBand(const DistanceBand& b, float hx, float hy);
// The Gauss-Newton normal equations of sum (|x - p| - d_p)^2 over the agreeing pixels at x:
// sums = {J^T J xx, xy, yy, J^T r x, y}.
void BandNormalEquations(const DistanceBand& b, float hx, float hy, double sums[5]);

// How many of the n points (x, y) lie within sqrt(r2) of (hx, hy) (the sliding window's density).
int CountWithin(const double* x, const double* y, int n, double hx, double hy, double r2);

// Vector voting's pixels as float arrays: position and predicted unit vector.
struct VectorPixels {
  std::vector<float> u, v, vx, vy;
  explicit VectorPixels(size_t reserve);
  void Add(const Eigen::Vector2f& p, float dx, float dy);
  int size() const { return static_cast<int>(u.size()); }
};
// How many pixels' vectors point at (hx, hy) within the cosine threshold (PVNet's inlier test;
// voting_kernels.cc, vectorised).
int CountPointingAt(const VectorPixels& p, float hx, float hy, float cos_threshold);
// The normal equations of the point nearest to the lines of the pixels pointing at (hx, hy):
// sums = {sum n n^T xx, xy, yy, sum n (n.(p - h)) x, y} (n: the line's unit normal, h = (hx,
// hy); the nearest point is h + solution); returns their count.
int PointingLineSums(const VectorPixels& p, float hx, float hy, float cos_threshold, double sums[5]);

}  // namespace gtforge::voting_internal
