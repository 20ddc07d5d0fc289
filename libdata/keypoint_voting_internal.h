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

// The scoring pixels: all, or a seeded subset of options.score_pixels (sorted, so memory order).
std::vector<int> ScoringPixels(int pixel_count, int score_pixels, Random& rng);

// Two distinct pixel indices, at least `min_px` apart when the draw allows it (4 tries).
void DrawPair(const std::vector<Eigen::Vector2f>& pixels, float min_px, Random& rng, int& a, int& b);

// Weighted mean of `points` (weights `w`) and their weighted covariance about it (0 when sum w = 0).
void WeightedSpread(const std::vector<Eigen::Vector2d>& points, const std::vector<double>& w,
                    Eigen::Vector2d& mean, Eigen::Matrix2d& covariance);

}  // namespace gtforge::voting_internal
