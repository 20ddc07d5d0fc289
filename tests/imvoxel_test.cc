// libdata/imvoxel.h and libdata/sampler.h against independent computations: get_points and the
// back-projection index against a numpy port of ImVoxelNet's get_points + backproject run by
// Debian's /usr/bin/python3 (tests/imvoxel_reference.py), exact half-way rounding cases (half to
// even), ray first/last voxels against a brute-force scan over every pixel and voxel, and the
// sampler's determinism, sharding (N = 1..7) and multi-view draws.
#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <map>
#include <nlohmann/json.hpp>
#include <set>

#include "formats/atomic_file.h"
#include "libdata/imvoxel.h"
#include "libdata/imvoxel_encoder.h"
#include "libdata/sampler.h"
#include "tests/test_util.h"

namespace gtforge {
namespace {

namespace fs = std::filesystem;
using testing::Q;
using testing::TempDir;

// camera_to_world of a camera at `eye` looking at `target` (OpenCV axes, world +z up).
Eigen::Matrix4d LookAt(const Eigen::Vector3d& eye, const Eigen::Vector3d& target) {
  const Eigen::Vector3d z = (target - eye).normalized();
  const Eigen::Vector3d x = z.cross(Eigen::Vector3d::UnitZ()).normalized();
  const Eigen::Vector3d y = z.cross(x);
  Eigen::Matrix4d m = Eigen::Matrix4d::Identity();
  m.block<3, 1>(0, 0) = x;
  m.block<3, 1>(0, 1) = y;
  m.block<3, 1>(0, 2) = z;
  m.block<3, 1>(0, 3) = eye;
  return m;
}

Eigen::Matrix4d AxisAlign() {  // a yaw and a translation, as ScanNet's axisAlignment
  Eigen::Matrix4d a = Eigen::Matrix4d::Identity();
  a.block<3, 3>(0, 0) = Eigen::AngleAxisd(0.3314, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  a.block<3, 1>(0, 3) = Eigen::Vector3d(-5.38439, -2.87178, -0.06435);
  return a;
}

Eigen::Matrix4d ScanNetIntrinsic() {
  Eigen::Matrix4d k = Eigen::Matrix4d::Identity();
  k(0, 0) = 1169.621094;
  k(1, 1) = 1167.105103;
  k(0, 2) = 646.295044;
  k(1, 2) = 489.927032;
  return k;
}

// `views` cameras on a circle around the grid centre, in the scan frame (inverse axis alignment).
std::vector<Projection> RingProjections(int views, int ori_height, int img_height) {
  const Eigen::Matrix4d a = AxisAlign();
  std::vector<Projection> p;
  for (int i = 0; i < views; ++i) {
    const double t = 2 * M_PI * i / views + 0.1;
    const Eigen::Vector3d eye(3.1 * std::cos(t), 2.7 * std::sin(t), 1.4 + 0.05 * i);
    const Eigen::Matrix4d c2w_aligned = LookAt(eye, Eigen::Vector3d(0.2, -0.1, 0.6));
    const Eigen::Matrix4d c2w_scan = a.inverse() * c2w_aligned;
    p.push_back(ImVoxelProjection(ScanNetIntrinsic(), ImVoxelExtrinsic(a, c2w_scan), ori_height, img_height, 4));
  }
  return p;
}

struct NumpyBackProjection {
  std::vector<float> points;
  std::vector<int32_t> pixel;
};

NumpyBackProjection RunNumpy(const VoxelGridSpec& g, const std::vector<Projection>& proj, int w, int h) {
  TempDir dir;
  nlohmann::json cfg = {{"n", g.n}, {"s", g.voxel_size}, {"o", g.origin}, {"width", w}, {"height", h}};
  nlohmann::json ps = nlohmann::json::array();
  for (const Projection& p : proj) ps.push_back(std::vector<double>(p.begin(), p.end()));  // float -> double: exact
  cfg["projections"] = ps;
  WriteFileAtomic(dir / "in.json", cfg.dump());
  const std::string cmd = "/usr/bin/python3 " + Q(testing::SourceDir() / "tests/imvoxel_reference.py") +
                          " backproject " + Q(dir / "in.json") + " " + Q(dir.path());
  EXPECT_EQ(std::system(cmd.c_str()), 0) << cmd;
  return {testing::NpyValues<float>(dir / "points.npy"), testing::NpyValues<int32_t>(dir / "pixel.npy")};
}

TEST(ImVoxel, GridPointsAndBackProjectionMatchNumpyPortOfImVoxelNet) {
  ASSERT_EQ(std::system("/usr/bin/python3 -c 'import numpy' >/dev/null 2>&1"), 0) << "needs Debian's python3-numpy";
  VoxelGridSpec scannet;  // 40 x 40 x 16 at 0.16 m, origin (0, 0, 0.5)
  VoxelGridSpec odd;
  odd.n = {13, 9, 7};
  odd.voxel_size = {0.3f, 0.21f, 0.17f};
  odd.origin = {0.25f, -0.4f, 0.9f};
  for (const VoxelGridSpec& g : {scannet, odd}) {
    // 968-high images resized to 478 (1296x968 -> 640x478): feature map 160 x 119.
    const std::vector<Projection> proj = RingProjections(20, 968, 478);
    const std::vector<float> points = GridPoints(g);
    const BackProjection bp = BackProject(points, proj, 160, 119);
    const NumpyBackProjection ref = RunNumpy(g, proj, 160, 119);
    ASSERT_EQ(points.size(), ref.points.size());
    EXPECT_EQ(points, ref.points) << "get_points, bit for bit";
    ASSERT_EQ(bp.pixel.size(), ref.pixel.size());
    size_t differ = 0, valid = 0;
    for (size_t i = 0; i < bp.pixel.size(); ++i) differ += bp.pixel[i] != ref.pixel[i], valid += bp.pixel[i] >= 0;
    EXPECT_EQ(differ, 0u) << "back-projection index";
    EXPECT_GT(valid, bp.pixel.size() / 10) << "the cameras see the grid";
    for (size_t v = 0; v < bp.voxels; ++v) {
      int count = 0;
      for (int view = 0; view < bp.views; ++view) count += ref.pixel[view * bp.voxels + v] >= 0;
      ASSERT_EQ(bp.valid_count[v], count) << "valid-view count of voxel " << v;
    }
  }
}

TEST(ImVoxel, HalfwayCasesRoundHalfToEvenAsTorchRound) {
  // Grid points at multiples of 0.5: x = -2.5 .. 4.5 (n = 15, s = 0.5, origin 1.0), y and z fixed.
  VoxelGridSpec g;
  g.n = {15, 1, 1};
  g.voxel_size = {0.5f, 1.0f, 1.0f};
  g.origin = {1.25f, 0.5f, 0.5f};  // x = 1.25 - 3.75 + 0.5 i, y = 0.5 - 0.5 = 0, z = 0
  // u = (x + 3) / 1 (z = 1) and u = (2x + 6) / 2 (z = 2): both exact half-way values.
  const Projection p1 = {1, 0, 0, 3, 0, 1, 0, 0.5f, 0, 0, 0, 1};
  const Projection p2 = {2, 0, 0, 6, 0, 2, 0, 1, 0, 0, 0, 2};
  const std::vector<float> points = GridPoints(g);
  const BackProjection bp = BackProject(points, {p1, p2}, 10, 4);
  const NumpyBackProjection ref = RunNumpy(g, {p1, p2}, 10, 4);
  EXPECT_EQ(bp.pixel, ref.pixel);
  // x + 3 = 0.5, 1, 1.5, ..., 7.5: round half to even -> 0, 1, 2, 2, 2, 3, 4, 4, 4, 5, 6, 6, 6, 7, 8;
  // v = round(0.5) = 0.
  const std::vector<int> expect_u = {0, 1, 2, 2, 2, 3, 4, 4, 4, 5, 6, 6, 6, 7, 8};
  for (int view = 0; view < 2; ++view)
    for (int i = 0; i < 15; ++i) EXPECT_EQ(bp.pixel[view * 15 + i], expect_u[i]) << "view " << view << " x " << points[i];
  EXPECT_EQ(std::nearbyint(2.5f), 2.0f) << "the rounding mode is the default (to nearest, ties to even)";
}

TEST(ImVoxel, InvalidWhereBehindOutsideOrNotFinite) {
  VoxelGridSpec g;
  g.n = {3, 1, 1};
  g.voxel_size = {1, 1, 1};
  g.origin = {1.5f, 0.5f, 0.5f};  // x = 0, 1, 2
  // z = x - 1: -1 (behind), 0 (x / z not finite), 1 (in front, u = x / z = 2)
  const Projection p = {1, 0, 0, 0, 0, 0, 0, 0, 1, 0, 0, -1};
  const BackProjection bp = BackProject(GridPoints(g), {p}, 3, 1);
  EXPECT_EQ(bp.pixel, (std::vector<int32_t>{-1, -1, 2}));
  const BackProjection narrow = BackProject(GridPoints(g), {p}, 2, 1);
  EXPECT_EQ(narrow.pixel[2], -1) << "u = 2 is outside a feature map 2 wide";
}

TEST(ImVoxel, RayFirstAndLastVoxelsMatchBruteForce) {
  VoxelGridSpec g;
  g.n = {14, 12, 9};
  g.voxel_size = {0.35f, 0.35f, 0.3f};
  const int w = 24, h = 18;  // a coarse feature map: many rays meet several voxels
  const std::vector<Projection> proj = RingProjections(4, 968, 4 * h);
  const std::vector<float> points = GridPoints(g);
  const BackProjection bp = BackProject(points, proj, w, h);
  // Brute force: for every view and pixel, every voxel projected on its own (float32, as above).
  struct Ray {
    int count = 0;
    int first = -1, last = -1;
    float zf = 0, zl = 0;
  };
  std::map<std::pair<int, int>, Ray> truth;  // (view, v * w + u) -> ray
  const size_t n = g.count();
  for (int view = 0; view < 4; ++view)
    for (int pix = 0; pix < w * h; ++pix) {
      Ray r;
      for (size_t i = 0; i < n; ++i) {
        const Projection& p = proj[view];
        const float x = points[i], y = points[n + i], z = points[2 * n + i];
        const float px = p[0] * x + p[1] * y + p[2] * z + p[3], py = p[4] * x + p[5] * y + p[6] * z + p[7];
        const float pz = p[8] * x + p[9] * y + p[10] * z + p[11];
        const float u = std::nearbyint(px / pz), v = std::nearbyint(py / pz);
        if (!(pz > 0 && u >= 0 && v >= 0 && u < w && v < h) || static_cast<int>(v) * w + static_cast<int>(u) != pix)
          continue;
        if (r.count++ == 0 || pz < r.zf || (pz == r.zf && static_cast<int>(i) < r.first)) r.first = static_cast<int>(i), r.zf = pz;
        if (r.count == 1 || pz > r.zl || (pz == r.zl && static_cast<int>(i) > r.last)) r.last = static_cast<int>(i), r.zl = pz;
      }
      if (r.count >= 2) truth[{view, pix}] = r;
    }
  ASSERT_GT(truth.size(), 50u);
  Random rng(5);
  const SampledRays all = SampleRays(bp, points, g, truth.size(), rng);
  EXPECT_EQ(all.candidates, truth.size());
  ASSERT_EQ(all.size(), truth.size());
  std::set<std::pair<int, int>> seen;
  for (size_t k = 0; k < all.size(); ++k) {
    const std::pair<int, int> key{all.view[k], all.uv[2 * k + 1] * w + all.uv[2 * k]};
    EXPECT_TRUE(seen.insert(key).second) << "drawn twice although there are enough candidates";
    ASSERT_TRUE(truth.count(key)) << "not a ray meeting >= 2 voxels";
    const Ray& r = truth[key];
    EXPECT_EQ(all.voxels_met[k], r.count);
    EXPECT_EQ(all.voxel[2 * k], r.first);
    EXPECT_EQ(all.voxel[2 * k + 1], r.last);
    EXPECT_NE(r.first, r.last);
    for (int e = 0; e < 2; ++e) {
      const int vox = all.voxel[2 * k + e];
      const int* ijk = &all.ijk[6 * k + 3 * e];
      EXPECT_EQ((ijk[0] * g.n[1] + ijk[1]) * g.n[2] + ijk[2], vox);
      for (int a = 0; a < 3; ++a) EXPECT_EQ(all.xyz[6 * k + 3 * e + a], points[a * n + vox]);
    }
  }
  // More rays than candidates: drawn with replacement; fewer: distinct; same seed: same rays.
  Random r1(9), r2(9);
  const SampledRays many = SampleRays(bp, points, g, 3 * truth.size(), r1);
  EXPECT_EQ(many.size(), 3 * truth.size());
  const SampledRays again = SampleRays(bp, points, g, 3 * truth.size(), r2);
  EXPECT_EQ(many.voxel, again.voxel);
  Random r3(9);
  EXPECT_EQ(SampleRays(bp, points, g, 10, r3).size(), 10u);
}

TEST(ImVoxel, EncoderShapesAndCounts) {
  ImVoxelCameras c;
  c.intrinsic = ScanNetIntrinsic();
  c.axis_align = AxisAlign();
  for (int i = 0; i < 5; ++i)
    c.camera_to_world.push_back(AxisAlign().inverse() *
                                LookAt(Eigen::Vector3d(3 * std::cos(i), 3 * std::sin(i), 1.5), Eigen::Vector3d(0, 0, 0.5)));
  c.ori_height = 968;
  c.img_width = 640;
  c.img_height = 478;
  ImVoxelEncoderOptions o;
  o.rays = 100;
  Random rng(1);
  Batch b;
  EncodeImVoxel(c, o, rng, b);
  EXPECT_EQ(b.Find("pixel")->shape, (std::vector<size_t>{5, 40, 40, 16}));
  EXPECT_EQ(b.Find("projection")->shape, (std::vector<size_t>{5, 3, 4}));
  EXPECT_EQ(b.Find("ray_xyz")->shape, (std::vector<size_t>{100, 2, 3}));
  EXPECT_EQ(b.Get<int32_t>("feature_size"), (std::vector<int32_t>{119, 160}));
  const auto& pixel = b.Get<int32_t>("pixel");
  const auto& count = b.Get<int32_t>("valid_count");
  for (size_t v = 0; v < count.size(); ++v) {
    int k = 0;
    for (int view = 0; view < 5; ++view) k += pixel[view * count.size() + v] >= 0;
    ASSERT_EQ(count[v], k);
  }
  c.img_width = 3;
  EXPECT_NE(testing::ErrorOf([&] { EncodeImVoxel(c, o, rng, b); }).find("smaller than the stride"), std::string::npos);
}

TEST(Sampler, DeterministicShuffledEpochs) {
  const auto a = EpochOrder(1000, 7, 3), b = EpochOrder(1000, 7, 3), c = EpochOrder(1000, 7, 4);
  EXPECT_EQ(a, b);
  EXPECT_NE(a, c);
  EXPECT_NE(a, EpochOrder(1000, 8, 3));
  std::vector<uint32_t> sorted = a;
  std::sort(sorted.begin(), sorted.end());
  for (uint32_t i = 0; i < 1000; ++i) ASSERT_EQ(sorted[i], i);
  const auto plain = EpochOrder(5, 7, 3, false);
  EXPECT_EQ(plain, (std::vector<uint32_t>{0, 1, 2, 3, 4}));
}

TEST(Sampler, ShardsPartitionEveryEpochForAnyWorkerCount) {
  for (size_t n : {0, 1, 5, 97, 100}) {
    for (int shards = 1; shards <= 7; ++shards) {
      std::vector<uint32_t> all;
      size_t smallest = n + 1, largest = 0;
      for (int s = 0; s < shards; ++s) {
        SamplerOptions o;
        o.seed = 11;
        o.shard = s;
        o.shards = shards;
        const auto mine = ShardOfEpoch(n, 2, o);
        EXPECT_EQ(mine, ShardOfEpoch(n, 2, o)) << "deterministic";
        smallest = std::min(smallest, mine.size());
        largest = std::max(largest, mine.size());
        all.insert(all.end(), mine.begin(), mine.end());
      }
      EXPECT_LE(largest - std::min(smallest, largest), 1u);
      std::sort(all.begin(), all.end());
      ASSERT_EQ(all.size(), n) << "n " << n << " shards " << shards;
      for (size_t i = 0; i < n; ++i) ASSERT_EQ(all[i], i) << "each sample once, n " << n << " shards " << shards;
    }
  }
  SamplerOptions bad;
  bad.shard = 3;
  bad.shards = 3;
  EXPECT_NE(testing::ErrorOf([&] { ShardOfEpoch(10, 0, bad); }).find("shard must be in [0, 3)"), std::string::npos);
}

TEST(Sampler, MultiViewDrawsAsMultiViewPipeline) {
  Random rng = SampleRandom(1, 2, 3, kViewStream);
  const auto distinct = DrawViews(50, 20, rng);
  EXPECT_EQ(distinct.size(), 20u);
  EXPECT_EQ(std::set<uint32_t>(distinct.begin(), distinct.end()).size(), 20u) << "without replacement when m >= n";
  const auto all = DrawViews(20, 20, rng);
  EXPECT_EQ(std::set<uint32_t>(all.begin(), all.end()).size(), 20u);
  const auto few = DrawViews(3, 20, rng);
  EXPECT_EQ(few.size(), 20u);
  for (uint32_t v : few) EXPECT_LT(v, 3u);
  EXPECT_EQ(std::set<uint32_t>(few.begin(), few.end()).size(), 3u) << "with replacement when m < n (all 3 drawn here)";
  Random a = SampleRandom(1, 2, 3, kViewStream), b = SampleRandom(1, 2, 3, kViewStream);
  EXPECT_EQ(DrawViews(50, 20, a), DrawViews(50, 20, b));
  EXPECT_NE(testing::ErrorOf([&] { DrawViews(0, 20, rng); }).find("no views"), std::string::npos);
}

}  // namespace
}  // namespace gtforge
