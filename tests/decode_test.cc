// Keypoints -> pose: PnP on synthetic keypoints, then the whole decoder (voting, PnP, ICP) on a
// small rendered BOP set from GT maps with noise (ADD accuracy vs noise, ICP's gain), the npy
// maps input with its bad cases, and the CLI with `gtforge eval pose` reading its CSV.
#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <cmath>
#include <cstdio>
#include <fstream>

#include "annotate/keypoint_pose.h"
#include "formats/bop_io.h"
#include "formats/npy.h"
#include "libdata/icp.h"
#include "libdata/random.h"
#include "tests/test_util.h"
#include "tools/pipelines/decode.h"
#include "tools/pipelines/decode_inputs.h"

namespace gtforge {
namespace {

namespace fs = std::filesystem;
using Eigen::Vector2d;
using Eigen::Vector3d;
using testing::Q;
using testing::RunGtforge;

Eigen::Matrix3d TestK() {
  Eigen::Matrix3d k;
  k << 600, 0, 319.5, 0, 600, 239.5, 0, 0, 1;
  return k;
}

TEST(KeypointPnp, RecoversThePoseFromExactAndNoisyKeypoints) {
  Random rng(2);
  std::vector<Vector3d> model;
  for (int i = 0; i < 9; ++i) model.emplace_back(rng.Uniform(-0.05, 0.05), rng.Uniform(-0.05, 0.05), rng.Uniform(-0.05, 0.05));
  const Rigid3 gt(Eigen::AngleAxisd(1.1, Vector3d(0.3, -1, 0.5).normalized()).toRotationMatrix(), {0.02, -0.03, 0.6});
  std::vector<Vector2d> exact;
  for (const Vector3d& x : model) exact.push_back((TestK() * (gt * x)).hnormalized());
  for (PnpMethod m : {PnpMethod::kEpnp, PnpMethod::kSqpnp}) {
    const KeypointPose p = SolveKeypointPose(model, exact, TestK(), m);
    EXPECT_LT((p.refined.cam_from_model.translation - gt.translation).norm(), 1e-7);
    EXPECT_LT((p.refined.cam_from_model.rotation - gt.rotation).norm(), 1e-7);
    EXPECT_LT(p.refined.rms_px, 1e-6);
  }
  // One keypoint 15 px off: with its covariance saying so, the weighted refinement discounts it.
  std::vector<Vector2d> noisy = exact;
  noisy[3] += Vector2d(15, -10);
  std::vector<Eigen::Matrix2d> cov(9, 0.01 * Eigen::Matrix2d::Identity());
  cov[3] = 400 * Eigen::Matrix2d::Identity();
  const double plain = (SolveKeypointPose(model, noisy, TestK(), PnpMethod::kEpnp).refined.cam_from_model.translation -
                        gt.translation).norm();
  const double weighted = (SolveKeypointPose(model, noisy, TestK(), PnpMethod::kEpnp, cov, 0.1)
                               .refined.cam_from_model.translation - gt.translation).norm();
  std::printf("[ pnp ] one keypoint 18 px off: translation error %.2f mm unweighted, %.2f mm weighted\n", 1e3 * plain,
              1e3 * weighted);
  EXPECT_LT(weighted, plain / 3);
  EXPECT_THROW(SolveKeypointPose({model.begin(), model.begin() + 3}, {exact.begin(), exact.begin() + 3}, TestK(),
                                 PnpMethod::kEpnp),
               std::invalid_argument);
}

// ICP against the analytic depth of a sphere (r = 5 cm, 0.5 m away), starting 8 cm too far along
// the ray (more than the 5 cm first pair threshold): the depth alignment brings every pair back
// in reach; without it no pair is found and the pose stays where it started.
TEST(Icp, DepthAlignmentRecoversADepthErrorBeyondThePairThreshold) {
  const Eigen::Matrix3d k = TestK();
  const Vector3d centre(0.01, -0.005, 0.5);
  const double radius = 0.05;
  ImageF depth(640, 480, 1, 0.f);
  Image8 mask(640, 480, 1, 0);
  for (int y = 0; y < 480; ++y)
    for (int x = 0; x < 640; ++x) {  // ray (x, y) meets the sphere: |s d - c|^2 = r^2, nearest root
      const Vector3d d((x - k(0, 2)) / k(0, 0), (y - k(1, 2)) / k(1, 1), 1);
      const double a = d.squaredNorm(), b = -2 * d.dot(centre), c = centre.squaredNorm() - radius * radius;
      const double disc = b * b - 4 * a * c;
      if (disc <= 0) continue;
      depth.at(x, y) = static_cast<float>((-b - std::sqrt(disc)) / (2 * a));  // z = s (d.z = 1)
      mask.at(x, y) = 1;
    }
  const DepthCloud target = BackProjectDepth(depth, mask, k);
  std::vector<Vector3d> model;  // the camera-facing half, model frame at the centre
  Random rng(3);
  while (model.size() < 2000) {
    const Vector3d n = Vector3d(rng.Normal(), rng.Normal(), rng.Normal()).normalized();
    if (n.dot(-centre) > 0) model.push_back(radius * n);
  }
  const Rigid3 truth(Eigen::Matrix3d::Identity(), centre);
  const Rigid3 start(Eigen::Matrix3d::Identity(), centre + 0.08 * centre / centre.z());
  IcpOptions o;
  const IcpResult aligned = PointToPlaneIcp(model, start, target, k, o);
  EXPECT_GT(aligned.pairs, 500);
  EXPECT_NEAR(aligned.depth_shift, -0.08, 0.01);
  EXPECT_LT((aligned.cam_from_model.translation - truth.translation).norm(), 1e-3);
  o.align_depth = false;
  const IcpResult plain = PointToPlaneIcp(model, start, target, k, o);
  EXPECT_EQ(plain.pairs, 0);
  EXPECT_LT((plain.cam_from_model.translation - start.translation).norm(), 1e-12);
}

// One rendered dataset for the suite: 320x240 (f = 500 px: objects of 40-90 px), 2 scenes x 3
// frames, 4 objects each.
class Decode : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    dir_ = new testing::TempDir;
    nlohmann::json spec = testing::SmallSpec();
    spec["camera"] = nlohmann::json::parse(R"({"K": [500, 0, 159.5, 0, 500, 119.5, 0, 0, 1], "width": 320, "height": 240})");
    std::ofstream(*dir_ / "spec.json") << spec.dump();
    const testing::CommandResult r = RunGtforge("render " + Q(*dir_ / "spec.json") + " -o " + Q(Dataset()) + " -q -j 2");
    ASSERT_EQ(r.exit_code, 0) << r.output;
  }
  static void TearDownTestSuite() { delete dir_; }
  static fs::path Dataset() { return *dir_ / "ds"; }
  static DecodeOptions FromGt(const std::string& decoder, double sigma, double outliers, const fs::path& out) {
    DecodeOptions o;
    o.dataset = Dataset();
    o.from_gt = true;
    o.decoder = decoder;
    o.noise = {sigma, outliers, 5};
    o.output = out;
    o.threads = 2;
    o.overwrite = true;
    return o;
  }
  static testing::TempDir* dir_;
};
testing::TempDir* Decode::dir_ = nullptr;

struct Accuracy {
  int n = 0, correct = 0, correct_pnp = 0;
  double median_te_pnp = 0, median_te = 0, median_kp = 0;
};

Accuracy AddAccuracy(const DecodeSummary& s) {
  Accuracy a;
  std::vector<double> te_pnp, te, kp;
  for (const DecodedInstance& r : s.instances) {
    if (r.visib_fract < 0.5) continue;
    EXPECT_EQ(r.skipped, "") << "scene " << r.scene_id << " im " << r.im_id << " gt " << r.gt_id;
    if (!r.skipped.empty()) continue;
    ++a.n;
    a.correct += r.add < 0.1 * r.diameter;
    a.correct_pnp += r.add_pnp < 0.1 * r.diameter;
    te_pnp.push_back(r.te_pnp_mm), te.push_back(r.te_mm), kp.push_back(r.keypoint_error_px);
  }
  for (auto* v : {&te_pnp, &te, &kp}) std::sort(v->begin(), v->end());
  a.median_te_pnp = te_pnp[te_pnp.size() / 2];
  a.median_te = te[te.size() / 2];
  a.median_kp = kp[kp.size() / 2];
  return a;
}

TEST_F(Decode, AddAccuracyAgainstNoiseAndTheGainOfIcp) {
  testing::TempDir t;
  for (const std::string decoder : {"distance", "vector"}) {
    for (double sigma : {0.0, 2.0, 5.0, 10.0}) {
      const double outliers = sigma > 0 ? 0.2 : 0.0;
      const DecodeSummary s = RunDecode(FromGt(decoder, sigma, outliers, t / (decoder + ".csv")), SilentProgress());
      const Accuracy a = AddAccuracy(s);
      std::printf("[ decode %s ] sigma %2.0f px, %2.0f%% outliers: ADD < 0.1d %d/%d after PnP, %d/%d after ICP "
                  "(visib >= 0.5); median kp error %.3f px; median te %.2f mm after PnP, %.2f mm after ICP\n",
                  decoder.c_str(), sigma, 100 * outliers, a.correct_pnp, a.n, a.correct, a.n, a.median_kp,
                  a.median_te_pnp, a.median_te);
      ASSERT_GE(a.n, 16);
      // The issue's bar (ADD < 0.1 d for >= 99 % at visib >= 0.5, with ICP) at every noise level
      // of the curve for both decoders (ICP's depth alignment reaches PnP's depth errors). PnP
      // alone: vector voting's errors lie along the pixels' rays, which for keypoints off the
      // visible part is the radial direction: the object's apparent size and so its depth suffer.
      const bool distance = decoder == "distance";
      EXPECT_GE(a.correct, 0.99 * a.n) << decoder << " sigma " << sigma;
      if (sigma <= 2) {
        EXPECT_GE(a.correct_pnp, (distance ? 0.99 : 0.9) * a.n) << decoder << " sigma " << sigma;
      }
      if (sigma > 0) {
        EXPECT_LT(a.median_te, 0.2 * a.median_te_pnp) << "ICP with depth should reduce the translation error";
      }
    }
  }
}

TEST_F(Decode, CliWritesACsvThatEvalPoseScores) {
  testing::TempDir t;
  const testing::CommandResult r = RunGtforge("decode " + Q(Dataset()) + " --from-gt --noise-px 2 --outliers 0.2 -o " +
                                              Q(t / "est.csv") + " --show " + Q(t / "show") + " -q -j 2");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  EXPECT_NE(r.output.find("ADD < 0.1 d"), std::string::npos) << r.output;
  const std::vector<BopPoseResult> rows = ReadBopResults(t / "est.csv");
  EXPECT_GT(rows.size(), 10u);
  EXPECT_TRUE(fs::exists(t / "est_diagnostics.csv"));
  EXPECT_EQ(testing::CountFiles(t / "show"), 6 + 1);  // 6 images + the manifest
  const testing::CommandResult e = RunGtforge("eval pose --dataset " + Q(Dataset()) + " --split train_pbr --pred " +
                                              Q(t / "est.csv") + " -o " + Q(t / "eval") + " -q -j 2 --no-vsd");
  ASSERT_EQ(e.exit_code, 0) << e.output;
  const nlohmann::json s = nlohmann::json::parse(std::ifstream(t / "eval" / "scores.json"));
  EXPECT_GT(s["add_s_accuracy"].get<double>(), 0.85) << s.dump(1);
  // A second run without --overwrite refuses; both --maps and --from-gt is a usage error.
  EXPECT_EQ(RunGtforge("decode " + Q(Dataset()) + " --from-gt -o " + Q(t / "est.csv") + " -q").exit_code, 1);
  EXPECT_EQ(RunGtforge("decode " + Q(Dataset()) + " --from-gt --maps " + Q(t.path()) + " -o " + Q(t / "x.csv")).exit_code, 2);
}

// Writes exact distance maps (H, W, 1 + N) of every instance of scene 0 as the network would.
void WriteGtMaps(const fs::path& dataset, const fs::path& maps) {
  const DecodeDataset d = ReadDecodeDataset(dataset, "train_pbr", "", SilentProgress());
  const int w = d.camera.camera.width, h = d.camera.camera.height;
  for (const DecodeFrame& f : d.frames) {
    if (f.scene_id != 0) continue;
    for (size_t g = 0; g < f.gt.size(); ++g) {
      const DecodeModel& m = d.models.at(f.gt[g].obj_id);
      const size_t c = 1 + m.keypoints.size();
      std::vector<float> v(static_cast<size_t>(w) * h * c, 0.f);
      const Image8 mask = ReadVisibleMask(f, static_cast<int>(g));
      for (int y = 0; y < h; ++y)
        for (int x = 0; x < w; ++x) {
          float* px = &v[(static_cast<size_t>(y) * w + x) * c];
          px[0] = mask.at(x, y) ? 0.9f : 0.1f;
          for (size_t k = 0; k < m.keypoints.size(); ++k)
            px[1 + k] = static_cast<float>(((f.camera.K * (f.gt[g].cam_from_model * m.keypoints[k])).hnormalized() -
                                            Vector2d(x, y)).norm());
        }
      fs::create_directories(InstanceMapsPath(maps, f.scene_id, f.im_id, 0).parent_path());
      WriteNpy(InstanceMapsPath(maps, f.scene_id, f.im_id, static_cast<int>(g)), NpyDtype::kF4,
               {static_cast<size_t>(h), static_cast<size_t>(w), c}, v.data(), v.size() * sizeof(float));
    }
  }
}

TEST_F(Decode, NpyMapsAndTheirBadCases) {
  testing::TempDir t;
  WriteGtMaps(Dataset(), t / "maps");
  DecodeOptions o = FromGt("distance", 0, 0, t / "est.csv");
  o.from_gt = false;
  o.maps_dir = t / "maps";
  {
    const DecodeSummary s = RunDecode(o, SilentProgress());
    int decoded_scene0 = 0;
    for (const DecodedInstance& r : s.instances)
      if (r.scene_id == 0 && r.skipped.empty()) {
        ++decoded_scene0;
        EXPECT_LT(r.keypoint_error_px, 0.5);
        EXPECT_LT(r.add, 0.1 * r.diameter);
      } else if (r.scene_id == 1) {
        EXPECT_EQ(r.skipped, "no maps file");
      }
    EXPECT_GE(decoded_scene0, 8);
  }
  // A NaN inside the mask, an empty mask: counted skips. The wrong shape: an error naming the file.
  const fs::path f0 = InstanceMapsPath(t / "maps", 0, 0, 0), f1 = InstanceMapsPath(t / "maps", 0, 0, 1);
  NpyArray a = ReadNpy(f0);
  std::vector<float> v = testing::NpyValues<float>(f0);
  const size_t c = a.shape[2];
  size_t first = 0;
  while (!(v[first * c] > 0.5f)) ++first;
  v[first * c + 3] = NAN;
  WriteNpy(f0, NpyDtype::kF4, a.shape, v.data(), v.size() * 4);
  std::vector<float> empty = testing::NpyValues<float>(f1);
  for (size_t i = 0; i < empty.size(); i += c) empty[i] = 0;
  WriteNpy(f1, NpyDtype::kF4, a.shape, empty.data(), empty.size() * 4);
  o.overwrite = true;
  {
    const DecodeSummary s = RunDecode(o, SilentProgress());
    EXPECT_EQ(s.skipped.at("non-finite value in the maps"), 1);
    EXPECT_EQ(s.skipped.at("empty mask"), 1);
  }
  WriteNpy(f0, NpyDtype::kF4, {a.shape[0], a.shape[1], c - 1}, v.data(), (v.size() - a.shape[0] * a.shape[1]) * 4);
  const std::string err = testing::ErrorOf([&] { RunDecode(o, SilentProgress()); });
  EXPECT_NE(err.find(f0.string()), std::string::npos) << err;
  EXPECT_NE(err.find("expected (240, 320, 10)"), std::string::npos) << err;
  // The CLI: exit 1 and the old results left as they were.
  const std::string before = testing::Snapshot(t.path()).at("est.csv");
  const testing::CommandResult r =
      RunGtforge("decode " + Q(Dataset()) + " --maps " + Q(t / "maps") + " -o " + Q(t / "est.csv") + " --overwrite -q");
  EXPECT_EQ(r.exit_code, 1) << r.output;
  EXPECT_EQ(testing::Snapshot(t.path()).at("est.csv"), before);
}

TEST_F(Decode, ObjectsWithoutKeypointsAreCountedSkips) {
  testing::TempDir t;
  // keypoints.json with obj 1 only.
  const testing::CommandResult k = RunGtforge("keypoints " + Q(Dataset() / "models" / "obj_000001.ply") + " -o " +
                                              Q(t / "kp") + " --units mm --obj-id 1");
  ASSERT_EQ(k.exit_code, 0) << k.output;
  DecodeOptions o = FromGt("vector", 1, 0.1, t / "est.csv");
  o.keypoints_path = t / "kp" / "keypoints.json";
  const DecodeSummary s = RunDecode(o, SilentProgress());
  EXPECT_GT(s.skipped.at("no keypoints for the object"), 5);
  for (const DecodedInstance& r : s.instances) EXPECT_EQ(r.skipped.empty(), r.obj_id == 1 && r.mask_pixels >= 30);
}

}  // namespace
}  // namespace gtforge
