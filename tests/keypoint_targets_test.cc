// Keypoint targets (libdata/keypoint_targets.h) against a direct per-pixel computation over the
// whole image with a 3x4 projection matrix, crops, and the seeded noise model's statistics.
#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <cmath>

#include "libdata/keypoint_targets.h"

namespace gtforge {
namespace {

using Eigen::Vector2d;
using Eigen::Vector3d;

struct Scene {
  Eigen::Matrix3d K;
  Rigid3 pose;
  std::vector<Vector3d> keypoints;
  Image8 mask;
};

Scene MakeScene() {
  Scene s;
  s.K << 320, 0, 79.5, 0, 310, 61.25, 0, 0, 1;
  s.pose = Rigid3(Eigen::AngleAxisd(0.6, Vector3d(1, 2, -1).normalized()).toRotationMatrix(), {0.01, -0.02, 0.5});
  s.keypoints = {{0.03, 0.01, -0.02}, {-0.04, 0.02, 0.01}, {0.0, -0.05, 0.03}, {0.06, 0.06, 0.0}, {0, 0, 0}};
  s.mask = Image8(160, 120, 1, 0);
  for (int y = 0; y < 120; ++y)  // an ellipse with a hole and one pixel of value 255
    for (int x = 0; x < 160; ++x) {
      const double e = std::pow((x - 85) / 40.0, 2) + std::pow((y - 55) / 28.0, 2);
      s.mask.at(x, y) = e < 1 && e > 0.05 ? 1 : 0;
    }
  s.mask.at(3, 4) = 255;
  return s;
}

TEST(KeypointTargets, MatchADirectPerPixelComputation) {
  const Scene s = MakeScene();
  const KeypointTargets t = ComputeKeypointTargets(s.K, s.pose, s.keypoints, s.mask);
  Eigen::Matrix<double, 3, 4> P;
  P << s.pose.rotation, s.pose.translation;
  P = s.K * P;
  ASSERT_EQ(t.keypoints_2d.size(), s.keypoints.size());
  std::vector<Vector2d> kp;
  for (const Vector3d& x : s.keypoints) {
    const Vector3d h = P * x.homogeneous();
    kp.push_back(h.hnormalized());
    EXPECT_NEAR((t.keypoints_2d[kp.size() - 1] - kp.back()).norm(), 0, 1e-9);
  }
  // Walk the whole image; the maps must list exactly the mask pixels, in row-major order.
  size_t p = 0;
  const int n = static_cast<int>(kp.size());
  for (int y = 0; y < 120; ++y)
    for (int x = 0; x < 160; ++x) {
      if (!s.mask.at(x, y)) continue;
      ASSERT_LT(p, t.maps.pixels.size());
      ASSERT_EQ(t.maps.pixels[p], Eigen::Vector2f(x, y));
      for (int k = 0; k < n; ++k) {
        const double dx = kp[k].x() - x, dy = kp[k].y() - y, len = std::hypot(dx, dy);
        EXPECT_NEAR(t.maps.distances[p * n + k], len, 1e-4 * (1 + len));
        EXPECT_NEAR(t.maps.vectors[2 * (p * n + k)], dx / len, 1e-6);
        EXPECT_NEAR(t.maps.vectors[2 * (p * n + k) + 1], dy / len, 1e-6);
      }
      ++p;
    }
  EXPECT_EQ(p, t.maps.pixels.size());
  EXPECT_GT(p, 2000u);
  // The bbox spans x 3..125, y 4..83 (the stray pixel at (3, 4) included).
  int x0 = 1000, x1 = -1, y0 = 1000, y1 = -1;
  for (const auto& q : t.maps.pixels) x0 = std::min<int>(x0, q.x()), x1 = std::max<int>(x1, q.x()), y0 = std::min<int>(y0, q.y()), y1 = std::max<int>(y1, q.y());
  EXPECT_NEAR(t.distance_scale, std::hypot(x1 - x0 + 1, y1 - y0 + 1), 1e-9);
}

TEST(KeypointTargets, CropIsTheFullFrameShifted) {
  const Scene s = MakeScene();
  const KeypointTargets full = ComputeKeypointTargets(s.K, s.pose, s.keypoints, s.mask);
  const CropFrame c = CropKeypointFrame(s.K, s.mask, 50, 30, 64, 48);
  const KeypointTargets crop = ComputeKeypointTargets(c.K, s.pose, s.keypoints, c.mask);
  for (size_t k = 0; k < s.keypoints.size(); ++k)
    EXPECT_NEAR((crop.keypoints_2d[k] - (full.keypoints_2d[k] - Vector2d(50, 30))).norm(), 0, 1e-9);
  int inside = 0;
  const int n = full.maps.keypoints;
  for (size_t p = 0; p < full.maps.pixels.size(); ++p) {
    const Eigen::Vector2f q = full.maps.pixels[p] - Eigen::Vector2f(50, 30);
    if (q.x() < 0 || q.y() < 0 || q.x() >= 64 || q.y() >= 48) continue;
    ASSERT_LT(inside, crop.maps.pixel_count());
    EXPECT_EQ(crop.maps.pixels[inside], q);
    for (int k = 0; k < n; ++k) EXPECT_NEAR(crop.maps.distances[inside * n + k], full.maps.distances[p * n + k], 1e-4);
    ++inside;
  }
  EXPECT_EQ(inside, crop.maps.pixel_count());
  EXPECT_GT(inside, 500);
}

TEST(KeypointTargets, NoiseModelHasTheRequestedStatistics) {
  const Scene s = MakeScene();
  KeypointTargets t = ComputeKeypointTargets(s.K, s.pose, s.keypoints, s.mask);
  const KeypointMaps exact = t.maps;
  const int n = exact.keypoints;
  // Gaussian part alone: distance errors N(0, 3^2) (away from 0, where the clamp acts); the
  // keypoint's perpendicular offset from each pixel's ray is one axis of the 2D noise.
  KeypointMaps g = exact;
  AddMapNoise(g, t.keypoints_2d, {3.0, 0.0, 7});
  double sum = 0, sum2 = 0, perp2 = 0;
  long count = 0, vec_count = 0;
  for (int p = 0; p < exact.pixel_count(); ++p)
    for (int k = 0; k < n; ++k) {
      const size_t i = static_cast<size_t>(p) * n + k;
      const Vector2d v(g.vectors[2 * i], g.vectors[2 * i + 1]);
      EXPECT_NEAR(v.norm(), 1, 1e-6);
      if (exact.distances[i] <= 30) continue;
      const double e = g.distances[i] - exact.distances[i];
      ++count;
      sum += e;
      sum2 += e * e;
      const Vector2d to_k = t.keypoints_2d[k] - exact.pixels[p].cast<double>();
      const double perp = to_k.x() * v.y() - to_k.y() * v.x();  // ~ the noise across the ray
      ++vec_count;
      perp2 += perp * perp;
    }
  const double mean = sum / count;
  EXPECT_NEAR(mean, 0, 0.05);
  EXPECT_NEAR(std::sqrt(sum2 / count - mean * mean), 3.0, 0.05);
  EXPECT_NEAR(std::sqrt(perp2 / vec_count), 3.0, 0.1);
  // Outliers alone: 20 % of the values change, and the distances lie in [0, 2 max].
  KeypointMaps o = exact;
  AddMapNoise(o, t.keypoints_2d, {0.0, 0.2, 7});
  long changed = 0, total = 0;
  for (size_t i = 0; i < exact.distances.size(); ++i) {
    ++total;
    changed += o.distances[i] != exact.distances[i];
    EXPECT_GE(o.distances[i], 0);
    EXPECT_LT(o.distances[i], 2 * 300);
  }
  EXPECT_NEAR(static_cast<double>(changed) / total, 0.2, 0.01);
  EXPECT_GT(total, 10000);
  AddMapNoise(t.maps, t.keypoints_2d, {3.0, 0.2, 7});
  KeypointMaps again = exact;
  AddMapNoise(again, t.keypoints_2d, {3.0, 0.2, 7});
  EXPECT_EQ(again.distances, t.maps.distances);  // seeded
  EXPECT_THROW(AddMapNoise(again, t.keypoints_2d, {-1, 0, 0}), std::invalid_argument);
}

TEST(KeypointTargets, KeypointBehindTheCameraThrows) {
  Scene s = MakeScene();
  s.keypoints.push_back({0, 0, -2});
  EXPECT_THROW(ComputeKeypointTargets(s.K, s.pose, s.keypoints, s.mask), std::invalid_argument);
}

}  // namespace
}  // namespace gtforge
