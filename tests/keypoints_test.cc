// FPS keypoints (PVNet init-centre variant) against a brute-force O(N*K^2) reference, exact
// ties, thread independence, bbox corners, surface samples, keypoint files and the CLI.
#include <gtest/gtest.h>

#include <cstdio>

#include "annotate/keypoints.h"
#include "formats/atomic_file.h"
#include "formats/keypoints_io.h"
#include "formats/ply_writer.h"
#include "libdata/random.h"
#include "tests/test_util.h"

namespace gtforge {
namespace {

namespace fs = std::filesystem;
using testing::RunGtforge;
using testing::TempDir;

float D2(const Eigen::Vector3f& a, const Eigen::Vector3f& b) {
  const float x = a.x() - b.x(), y = a.y() - b.y(), z = a.z() - b.z();
  return x * x + y * y + z * z;
}

// Brute force: at every step each unchosen point's distance to the set {bbox centre} U chosen is
// recomputed from scratch; the largest wins, the lowest index on ties.
std::vector<int> ReferenceFps(const std::vector<Eigen::Vector3f>& p, int k) {
  Eigen::Vector3f lo = p[0], hi = p[0];
  for (const auto& q : p) lo = lo.cwiseMin(q), hi = hi.cwiseMax(q);
  const Eigen::Vector3f c = (hi + lo) / 2.f;
  std::vector<int> chosen;
  for (int s = 0; s < k; ++s) {
    int arg = -1;
    float best = -1;
    for (int i = 0; i < static_cast<int>(p.size()); ++i) {
      if (std::find(chosen.begin(), chosen.end(), i) != chosen.end()) continue;
      float m = D2(p[i], c);
      for (int j : chosen) m = std::min(m, D2(p[i], p[j]));
      if (m > best) best = m, arg = i;
    }
    chosen.push_back(arg);
  }
  return chosen;
}

std::vector<Eigen::Vector3f> RandomPoints(int n, uint64_t seed) {
  Random rng(seed);
  std::vector<Eigen::Vector3f> p;
  for (int i = 0; i < n; ++i)
    p.emplace_back(rng.Uniform(-0.1, 0.3), 0.5 * rng.Normal(), rng.Uniform(0, 0.05));
  return p;
}

TEST(Keypoints, FpsEqualsBruteForceOnRandomPoints) {
  const auto p = RandomPoints(3000, 5);
  for (int k : {1, 4, 8, 12}) {
    const auto ref = ReferenceFps(p, k);
    EXPECT_EQ(FarthestPointSampling(p, k, 1), ref) << "K = " << k;
    EXPECT_EQ(FarthestPointSampling(p, k, 2), ref) << "K = " << k;
  }
}

TEST(Keypoints, FpsIsThreadIndependentAcrossChunks) {
  const auto p = RandomPoints(100000, 9);  // several 32768-point chunks
  const auto ref = ReferenceFps(p, 8);
  for (int threads : {1, 2, 3, 8}) EXPECT_EQ(FarthestPointSampling(p, 8, threads), ref) << threads << " threads";
}

TEST(Keypoints, CubeVertexTiesGoToTheLowestIndex) {
  // All 8 corners are sqrt(3) from the centre, and the centre stays in the set, so every step is
  // an exact 8-way (then 7-, 6-...) tie: the answer is the index order, whatever the positions.
  std::vector<Eigen::Vector3f> cube;
  for (int i : {5, 2, 7, 0, 3, 6, 1, 4})
    cube.emplace_back((i & 4) ? 1.f : -1.f, (i & 2) ? 1.f : -1.f, (i & 1) ? 1.f : -1.f);
  for (int t : {1, 2}) EXPECT_EQ(FarthestPointSampling(cube, 8, t), (std::vector<int>{0, 1, 2, 3, 4, 5, 6, 7}));
  EXPECT_EQ(ReferenceFps(cube, 8), (std::vector<int>{0, 1, 2, 3, 4, 5, 6, 7}));
}

TEST(Keypoints, LineByHand) {
  // x = 10, 9, ..., 0 at indices 0..10; centre x = 5. Step 1: x = 10 and x = 0 tie at 25 ->
  // index 0 (x = 10). Step 2: x = 0 (index 10; min(25, 100)). Step 3: x = 8, 7, 3, 2 tie at
  // min distance 4 -> the lowest index, x = 8 (index 2). Step 4: x = 7 is now 1 from x = 8, so
  // x = 3 (index 7) and x = 2 (index 8) tie at 4 -> index 7.
  std::vector<Eigen::Vector3f> line;
  for (int x = 10; x >= 0; --x) line.emplace_back(static_cast<float>(x), 0.f, 0.f);
  EXPECT_EQ(FarthestPointSampling(line, 4, 1), (std::vector<int>{0, 10, 2, 7}));
  EXPECT_EQ(ReferenceFps(line, 4), (std::vector<int>{0, 10, 2, 7}));
}

TEST(Keypoints, RejectsKOutOfRange) {
  const auto p = RandomPoints(5, 1);
  EXPECT_THROW(FarthestPointSampling(p, 0), std::invalid_argument);
  EXPECT_THROW(FarthestPointSampling(p, 6), std::invalid_argument);
  EXPECT_EQ(FarthestPointSampling(p, 5).size(), 5u);
}

TEST(Keypoints, BoxCornersCentreAndVertexKeypoints) {
  TriangleMesh box = MakeSubdividedBox(Eigen::Vector3f(0.2f, 0.4f, 0.6f), 16);
  box.Translate(Eigen::Vector3f(1.f, 2.f, 3.f));
  KeypointOptions o;
  o.k = 8;
  o.source = KeypointSource::kAuto;  // > 1000 vertices: vertices
  const ModelKeypoints kp = ComputeKeypoints(box, o);
  ASSERT_GE(box.vertices.size(), 1000u);
  EXPECT_EQ(kp.source, KeypointSource::kVertices);
  EXPECT_EQ(kp.point_count, static_cast<int>(box.vertices.size()));
  EXPECT_EQ(kp.fps_indices, ReferenceFps(box.vertices, 8));
  ASSERT_EQ(kp.fps.size(), 8u);
  for (int i = 0; i < 8; ++i) EXPECT_EQ(kp.fps[i], box.vertices[kp.fps_indices[i]]);
  EXPECT_NEAR((kp.centre - Eigen::Vector3f(1.f, 2.f, 3.f)).norm(), 0, 1e-6);
  // clean-pvnet get_model_corners order: x slowest, z fastest.
  const float x0 = 0.9f, x1 = 1.1f, y0 = 1.8f, y1 = 2.2f, z0 = 2.7f, z1 = 3.3f;
  const Eigen::Vector3f expected[8] = {{x0, y0, z0}, {x0, y0, z1}, {x0, y1, z0}, {x0, y1, z1},
                                       {x1, y0, z0}, {x1, y0, z1}, {x1, y1, z0}, {x1, y1, z1}};
  for (int i = 0; i < 8; ++i) EXPECT_NEAR((kp.corners[i] - expected[i]).norm(), 0, 1e-6) << "corner " << i;
}

TEST(Keypoints, SurfaceSamplesAreOnTheSurfaceAreaWeightedAndDeterministic) {
  const Eigen::Vector3f size(1.f, 1.f, 0.1f);  // big faces +-z: 2 of total area 2.4
  const TriangleMesh box = MakeBox(size);
  const auto a = SampleSurface(box, 20000, 7);
  EXPECT_EQ(a, SampleSurface(box, 20000, 7));
  EXPECT_NE(a, SampleSurface(box, 20000, 8));
  int on_z = 0;
  for (const auto& p : a) {
    const Eigen::Vector3f r = p.cwiseAbs().cwiseQuotient(size / 2);
    EXPECT_NEAR(r.maxCoeff(), 1.f, 1e-5f);  // on a face
    EXPECT_LE(r.maxCoeff(), 1.f + 1e-5f);
    on_z += std::abs(r.z() - 1.f) < 1e-5f;
  }
  EXPECT_NEAR(on_z / 20000.0, 2.0 / 2.4, 0.01);

  KeypointOptions o;  // kAuto: a 24-vertex box is coarse -> surface samples
  o.surface_samples = 5000;
  const ModelKeypoints kp = ComputeKeypoints(box, o);
  EXPECT_EQ(kp.source, KeypointSource::kSurface);
  EXPECT_EQ(kp.point_count, 5000);
  EXPECT_EQ(kp.fps_indices, ReferenceFps(SampleSurface(box, 5000, 0), 8));
}

TEST(Keypoints, JsonRoundTripAndPvnetText) {
  TempDir dir;
  const TriangleMesh mesh = MakeUvSphere(0.05f, 10, 20);
  KeypointOptions o;
  o.source = KeypointSource::kVertices;
  std::map<int, ModelKeypoints> models{{2, ComputeKeypoints(mesh, o)}, {10, ComputeKeypoints(mesh, o)}};
  WriteKeypointsJson(dir / "keypoints.json", models);
  const std::string text = ReadFileBytes(dir / "keypoints.json");
  EXPECT_LT(text.find("\"2\""), text.find("\"10\"")) << "numeric obj_id order";
  const auto back = ReadKeypointsJson(dir / "keypoints.json");
  ASSERT_EQ(back.size(), 2u);
  const ModelKeypoints& m = back.at(10);
  EXPECT_EQ(m.fps_indices, models[10].fps_indices);
  for (size_t i = 0; i < m.fps.size(); ++i) EXPECT_NEAR((m.fps[i] - models[10].fps[i]).norm(), 0, 1e-9);
  EXPECT_NEAR(m.corners[7].x(), 0.05f, 1e-7);
  // np.savetxt(path, array) default format.
  EXPECT_EQ(PointsText({Eigen::Vector3f(1.f, -0.5f, 0.f)}),
            "1.000000000000000000e+00 -5.000000000000000000e-01 0.000000000000000000e+00\n");
}

TEST(KeypointsCli, MeshFileAndBadModels) {
  TempDir dir;
  TriangleMesh box = MakeSubdividedBox(Eigen::Vector3f(0.1f, 0.2f, 0.3f), 12);
  WritePly(dir / "box.ply", box, 1000.0);  // mm
  const auto r = RunGtforge("keypoints '" + (dir / "box.ply").string() + "' --units mm -k 4 -o '" +
                            (dir / "kp").string() + "'");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  const auto kp = ReadKeypointsJson(dir / "kp" / "keypoints.json").at(1);
  EXPECT_EQ(kp.fps.size(), 4u);
  EXPECT_NEAR(kp.corners[7].z(), 0.15f, 1e-6);  // metres in memory, mm in the file
  std::FILE* f = std::fopen((dir / "kp" / "fps.txt").c_str(), "r");
  ASSERT_NE(f, nullptr);
  int lines = 0;
  for (int c; (c = std::fgetc(f)) != EOF;) lines += c == '\n';
  std::fclose(f);
  EXPECT_EQ(lines, 4);
  // A second run does not overwrite without --overwrite.
  EXPECT_EQ(RunGtforge("keypoints '" + (dir / "box.ply").string() + "' -o '" + (dir / "kp").string() + "'").exit_code, 1);

  // A model that does not load: exit 1, its path in the message, nothing written.
  WriteFileAtomic(dir / "ds" / "models" / "obj_000001.ply", ReadFileBytes(dir / "box.ply"));
  WriteFileAtomic(dir / "ds" / "models" / "obj_000002.ply", "ply\nformat ascii 1.0\nelement vertex 3\n");
  const auto bad = RunGtforge("keypoints '" + (dir / "ds").string() + "'");
  EXPECT_EQ(bad.exit_code, 1) << bad.output;
  EXPECT_NE(bad.output.find("obj_000002.ply"), std::string::npos) << bad.output;
  EXPECT_FALSE(fs::exists(dir / "ds" / "models" / "keypoints.json"));
  EXPECT_FALSE(fs::exists(dir / "ds" / "models" / "obj_000001_fps.txt"));
  const auto missing = RunGtforge("keypoints '" + (dir / "nope.ply").string() + "' -o '" + (dir / "x").string() + "'");
  EXPECT_EQ(missing.exit_code, 1) << missing.output;
  EXPECT_FALSE(fs::exists(dir / "x"));
  // The good model alone: dataset mode writes models/keypoints.json and per-object text files.
  fs::remove(dir / "ds" / "models" / "obj_000002.ply");
  const auto good = RunGtforge("keypoints '" + (dir / "ds").string() + "'");
  ASSERT_EQ(good.exit_code, 0) << good.output;
  EXPECT_TRUE(fs::exists(dir / "ds" / "models" / "obj_000001_fps.txt"));
  EXPECT_TRUE(fs::exists(dir / "ds" / "models" / "obj_000001_corners.txt"));
  EXPECT_EQ(ReadKeypointsJson(dir / "ds" / "models" / "keypoints.json").at(1).fps.size(), 8u);
}

}  // namespace
}  // namespace gtforge
