// Keypoint voting decoders: per-pixel maps (libdata/keypoint_targets.h) -> 2D keypoints with a
// confidence and a covariance (issue 17).
//
// Distance voting (seed 002 §4.1, DESIGN.md §4.8), per keypoint:
//   1. `pairs` seeded pixel pairs (distinct, at least 2 px apart); each pair's circles
//      (centre p, radius the predicted distance) meet in 0, 1 or 2 points: the hypotheses;
//   2. hypotheses outside the mask's neighbourhood (its bounding box grown by `neighbourhood`
//      times its larger side on every side) are dropped;
//   3. the circular sliding window: the hypothesis with the most hypotheses within
//      `window_px` (0: max(3, 0.05 * mask bbox diagonal)) is the window's centre; the
//      hypotheses inside it are the candidates (at most `candidates`, evenly spaced);
//   4. each candidate h is scored over the scoring pixels (all mask pixels, or a seeded subset of
//      `score_pixels` when there are more, drawn once per instance for all keypoints): w(h) = #{p : |d_p - |h - p|| < tolerance * max(d_p, 1)}
//      (the paper's Eq. 1 with its relative error);
//   5. the best-scored candidate is refined by Gauss-Newton on sum (|x - p| - d_p)^2 over its
//      inliers among all mask pixels (at most 5 steps, until a step is under 1e-3 px); mean and covariance are the paper's Eq. 2 and 3
//      (candidates weighted by w).
// Vector voting (PVNet, clean-pvnet lib/csrc/ransac_voting: ransac_voting_layer_v3 and
// estimate_voting_distribution_with_mean), per keypoint:
//   rounds of `pairs` hypotheses (intersections of the lines p_i + s v_i, p_j + t v_j), each
//   scored by its inliers among the scoring pixels, cos(angle(h - p, v_p)) > inlier_cos; the best
//   so far wins; stop when 1 - (1 - r^2)^hypotheses > confidence (r = best inlier ratio) or after
//   max_rounds; refine by least squares over the winner's inliers among all mask pixels (the point
//   nearest to their lines); covariance: the hypotheses weighted by their inlier counts about
//   their weighted mean (PVNet's uncertainty estimate).
// Both are deterministic from `seed` (one stream per keypoint, one for the scoring pixels) and
// need >= 2 mask pixels. The loops over pixels run in float (libdata/voting_kernels.cc: AVX2 or
// baseline clones with identical results); maps
// with a non-finite value throw std::invalid_argument naming the pixel and keypoint.
#pragma once

#include <Eigen/Core>
#include <cstdint>
#include <vector>

#include "libdata/keypoint_targets.h"

namespace gtforge {

struct VotingOptions {
  int pairs = 256;            // pixel pairs per keypoint (vector voting: per round)
  int score_pixels = 4096;    // pixels scoring each hypothesis (0: all)
  uint64_t seed = 0;
  // Distance voting.
  double tolerance = 0.1;     // relative distance agreement of an inlier pixel
  double neighbourhood = 0.5; // grow the mask bbox by this times its larger side
  double window_px = 0;       // sliding-window radius; 0: automatic
  int candidates = 64;        // candidates scored from the densest window
  // Vector voting.
  double inlier_cos = 0.99;   // PVNet's inlier threshold on the cosine
  int max_rounds = 20;
  double confidence = 0.99;

  void Check() const;  // throws std::invalid_argument naming the bad field
};

struct VotedKeypoint {
  Eigen::Vector2d point = Eigen::Vector2d::Zero();       // the keypoint (px)
  Eigen::Vector2d mean = Eigen::Vector2d::Zero();        // weighted mean of the hypotheses
  Eigen::Matrix2d covariance = Eigen::Matrix2d::Zero();  // weighted covariance (px^2)
  double confidence = 0;  // inlier share of the mask pixels at `point`
  int inliers = 0;        // mask pixels agreeing with `point`
  int hypotheses = 0;     // hypotheses generated (after the neighbourhood filter)
};

std::vector<VotedKeypoint> VoteKeypointsByDistance(const KeypointMaps& maps, const VotingOptions& options);
std::vector<VotedKeypoint> VoteKeypointsByVector(const KeypointMaps& maps, const VotingOptions& options);

// Throws std::invalid_argument for fewer than 2 pixels, no keypoints, map sizes that do not match
// the pixel and keypoint counts, or a non-finite value (`distances` / `vectors`: which to check).
void CheckKeypointMaps(const KeypointMaps& maps, bool distances, bool vectors);

}  // namespace gtforge
