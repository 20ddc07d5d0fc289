// The voting decoders (libdata/keypoint_voting.h): exact maps give the keypoints to < 0.5 px;
// with Gaussian noise (sigma 2, 5 px) and 20 % outlier pixels the errors are printed and bounded;
// bad maps throw. Instances: ellipses of ~3000-6000 px with 9 keypoints, some outside the mask
// (as a truncated or occluded object's keypoints are).
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <functional>

#include "libdata/keypoint_voting.h"
#include "libdata/random.h"

namespace gtforge {
namespace {

using Eigen::Vector2d;
using Voter = std::function<std::vector<VotedKeypoint>(const KeypointMaps&, const VotingOptions&)>;

struct Instance {
  std::vector<Vector2d> keypoints;
  std::vector<Eigen::Vector2f> pixels;
};

Instance MakeInstance(uint64_t seed) {
  Random rng(seed);
  const double cx = rng.Uniform(150, 490), cy = rng.Uniform(120, 360), a = rng.Uniform(30, 50), b = rng.Uniform(25, 40);
  Instance in;
  for (int y = 0; y < 480; ++y)
    for (int x = 0; x < 640; ++x)
      if (std::pow((x - cx) / a, 2) + std::pow((y - cy) / b, 2) < 1) in.pixels.emplace_back(x, y);
  for (int k = 0; k < 9; ++k) {  // within 1.3 radii of the centre: some outside the mask
    const double r = rng.Uniform(0, 1.3), t = rng.Uniform(0, 2 * M_PI);
    in.keypoints.emplace_back(cx + r * a * std::cos(t), cy + r * b * std::sin(t));
  }
  return in;
}

struct Stats {
  double mean = 0, median = 0, p95 = 0, max = 0;
};

Stats ErrorsOf(const Voter& vote, bool distances, double sigma, double outliers, int instances) {
  std::vector<double> e;
  for (int i = 0; i < instances; ++i) {
    const Instance in = MakeInstance(100 + i);
    KeypointMaps maps = KeypointMapsFor(in.pixels, in.keypoints, distances, !distances);
    if (sigma > 0 || outliers > 0) AddMapNoise(maps, in.keypoints, {sigma, outliers, 9u + i});
    VotingOptions o;
    o.seed = i;
    const std::vector<VotedKeypoint> kp = vote(maps, o);
    for (size_t k = 0; k < kp.size(); ++k) e.push_back((kp[k].point - in.keypoints[k]).norm());
  }
  std::sort(e.begin(), e.end());
  Stats s;
  for (double v : e) s.mean += v / e.size();
  s.median = e[e.size() / 2];
  s.p95 = e[static_cast<size_t>(0.95 * (e.size() - 1))];
  s.max = e.back();
  return s;
}

void Report(const char* what, double sigma, const Stats& s) {
  std::printf("[ %s ] sigma %.0f px + %s: error mean %.3f median %.3f p95 %.3f max %.3f px\n", what, sigma,
              sigma > 0 ? "20% outliers" : "no outliers", s.mean, s.median, s.p95, s.max);
}

class Voting : public ::testing::TestWithParam<bool> {  // true: distance voting
 protected:
  Voter Vote() const { return GetParam() ? Voter(VoteKeypointsByDistance) : Voter(VoteKeypointsByVector); }
  const char* Name() const { return GetParam() ? "distance voting" : "vector voting"; }
};

TEST_P(Voting, ExactMapsGiveTheKeypoints) {
  const Stats s = ErrorsOf(Vote(), GetParam(), 0, 0, 6);
  Report(Name(), 0, s);
  EXPECT_LT(s.max, 0.5);
  EXPECT_LT(s.mean, 0.05);
}

TEST_P(Voting, NoiseAndOutliers) {
  const Stats s2 = ErrorsOf(Vote(), GetParam(), 2, 0.2, 8), s5 = ErrorsOf(Vote(), GetParam(), 5, 0.2, 8);
  Report(Name(), 2, s2);
  Report(Name(), 5, s5);
  // Thousands of pixels average the per-pixel noise: well under a pixel at sigma 2, about
  // one at 5 (keypoints outside the mask see circles from one side only: the worst ones).
  EXPECT_LT(s2.median, 0.5);
  EXPECT_LT(s2.max, 2.0);
  EXPECT_LT(s5.median, 1.5);
  EXPECT_LT(s5.max, 4.0);
  EXPECT_LT(s2.mean, s5.mean);
}

TEST_P(Voting, ReportsConfidenceAndSpread) {
  const Instance in = MakeInstance(3);
  KeypointMaps maps = KeypointMapsFor(in.pixels, in.keypoints, GetParam(), !GetParam());
  AddMapNoise(maps, in.keypoints, {2, 0.2, 1});
  const std::vector<VotedKeypoint> kp = Vote()(maps, VotingOptions());
  ASSERT_EQ(kp.size(), 9u);
  for (const VotedKeypoint& k : kp) {
    EXPECT_GT(k.confidence, 0.3);  // 80 % of the pixels are inliers, most within the tolerance
    EXPECT_LE(k.confidence, 1.0);
    EXPECT_GT(k.hypotheses, 100);
    EXPECT_GT(k.covariance.trace(), 0);
    EXPECT_LT((k.mean - k.point).norm(), 10);
  }
  // Deterministic from the seed.
  const std::vector<VotedKeypoint> again = Vote()(maps, VotingOptions());
  for (size_t k = 0; k < kp.size(); ++k) EXPECT_EQ(kp[k].point, again[k].point);
}

TEST_P(Voting, BadMapsThrow) {
  const Instance in = MakeInstance(4);
  KeypointMaps maps = KeypointMapsFor(in.pixels, in.keypoints, true, true);
  KeypointMaps nan = maps;
  (GetParam() ? nan.distances[9 * 7 + 2] : nan.vectors[2 * (9 * 7 + 2)]) = NAN;
  try {
    Vote()(nan, VotingOptions());
    ADD_FAILURE() << "NaN accepted";
  } catch (const std::invalid_argument& err) {
    const std::string m = err.what();
    EXPECT_NE(m.find("keypoint 2"), std::string::npos) << m;
    EXPECT_NE(m.find("not finite"), std::string::npos) << m;
  }
  KeypointMaps one = maps;
  one.pixels.resize(1);
  EXPECT_THROW(Vote()(one, VotingOptions()), std::invalid_argument);  // empty / 1-pixel mask
  KeypointMaps short_maps = maps;
  short_maps.distances.pop_back();
  short_maps.vectors.pop_back();
  EXPECT_THROW(Vote()(short_maps, VotingOptions()), std::invalid_argument);
  KeypointMaps none = maps;
  none.keypoints = 0;
  EXPECT_THROW(Vote()(none, VotingOptions()), std::invalid_argument);
  VotingOptions bad;
  bad.pairs = 0;
  EXPECT_THROW(Vote()(maps, bad), std::invalid_argument);
}

INSTANTIATE_TEST_SUITE_P(Decoders, Voting, ::testing::Values(true, false),
                         [](const auto& info) { return info.param ? "Distance" : "Vector"; });

}  // namespace
}  // namespace gtforge
