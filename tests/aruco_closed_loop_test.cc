// Closed loop (issue 5): gtforge renders a synthetic board capture with known poses (`aruco
// simulate`: the board texture on a plane, three objects resting on it, 640x480, an orbit at
// 0.4-0.8 m, blur and noise, two frames with the board mostly hidden), then `aruco track` and
// `aruco label` must recover it: camera pose errors below 1 mm and 0.1 degree on average, masks
// with IoU > 0.95 against the masks rendered from the true poses, hidden frames rejected.
#include <gtest/gtest.h>

#include <cmath>
#include <nlohmann/json.hpp>

#include "formats/aruco_io.h"
#include "formats/atomic_file.h"
#include "formats/bop_io.h"
#include "formats/dataset_paths.h"
#include "formats/image_io.h"
#include "test_util.h"

namespace gtforge {
namespace {

using testing::RunGtforge;
using testing::SourceDir;
using testing::TempDir;
namespace fs = std::filesystem;

double RotationDeg(const Eigen::Matrix3d& a, const Eigen::Matrix3d& b) {
  return std::abs(Eigen::AngleAxisd(a.transpose() * b).angle()) * 180 / M_PI;
}

double Iou(const Image8& a, const Image8& b) {
  long inter = 0, uni = 0;
  for (size_t i = 0; i < a.data.size(); ++i) {
    inter += a.data[i] && b.data[i];
    uni += a.data[i] || b.data[i];
  }
  return uni ? static_cast<double>(inter) / uni : 1.0;
}

// The capture, tracked and labelled twice (tracked poses, true poses) into a temp folder. One
// test runs it all: CTest runs every test in its own process, so split tests would repeat it.
struct ClosedLoopRun {
  TempDir dir;
  fs::path Dir() const { return dir.path(); }
};

void RunClosedLoop(const ClosedLoopRun& run) {
  const std::string samples = (SourceDir() / "samples" / "aruco").string();
  const std::string d = run.Dir().string();
  const auto sim = RunGtforge("aruco simulate --board " + samples + "/board.json --objects " + samples +
                              "/objects.json -o " + d + "/capture --frames 24 --occluded 5,17 -j 2 -q");
  ASSERT_EQ(sim.exit_code, 0) << sim.output;
  const auto track = RunGtforge("aruco track " + d + "/capture/rgb --camera " + d + "/capture/camera.json --board " +
                                samples + "/board.json -o " + d + "/track.json -j 2 -q");
  ASSERT_EQ(track.exit_code, 0) << track.output;
  std::printf("%s", track.output.c_str());
  for (const std::string which : {"track", "truth"}) {
    const std::string t = which == "track" ? d + "/track.json" : d + "/capture/truth.json";
    const auto label = RunGtforge("aruco label --track " + t + " --objects " + samples + "/objects.json -o " + d + "/" +
                                  which + "_bop --depth " + d + "/capture/depth -j 2 -q");
    ASSERT_EQ(label.exit_code, 0) << label.output;
  }
}

void CheckCameraPoses(const ClosedLoopRun& run) {
  const TrackResult track = ReadTrackResult(run.Dir() / "track.json");
  const TrackResult truth = ReadTrackResult(run.Dir() / "capture" / "truth.json");
  ASSERT_EQ(track.frames.size(), 24u);
  double t_sum = 0, c_sum = 0, r_sum = 0, t_max = 0, r_max = 0;
  int n = 0;
  for (size_t i = 0; i < track.frames.size(); ++i) {
    const FrameTrack& f = track.frames[i];
    if (!f.accepted()) continue;
    const Rigid3& est = *f.cam_from_board;
    const Rigid3& gt = *truth.frames[i].cam_from_board;
    const double t_err = (est.translation - gt.translation).norm();
    const double c_err = (Inverse(est).translation - Inverse(gt).translation).norm();
    const double r_err = RotationDeg(est.rotation, gt.rotation);
    t_sum += t_err, c_sum += c_err, r_sum += r_err, ++n;
    t_max = std::max(t_max, t_err), r_max = std::max(r_max, r_err);
  }
  ASSERT_GE(n, 18) << "too many good frames rejected";
  std::printf("accepted %d of 24: translation error mean %.3f mm (max %.3f), camera centre %.3f mm, rotation mean "
              "%.4f deg (max %.4f)\n", n, t_sum / n * 1000, t_max * 1000, c_sum / n * 1000, r_sum / n, r_max);
  EXPECT_LT(t_sum / n, 0.001);
  EXPECT_LT(c_sum / n, 0.001);
  EXPECT_LT(r_sum / n, 0.1);
  EXPECT_LT(t_max, 0.003);
  EXPECT_LT(r_max, 0.3);
}

void CheckHiddenFramesRejected(const ClosedLoopRun& run) {
  const TrackResult track = ReadTrackResult(run.Dir() / "track.json");
  for (int hidden : {5, 17}) {
    EXPECT_FALSE(track.frames[hidden].accepted())
        << "frame " << hidden << " was accepted with " << track.frames[hidden].markers << " markers";
  }
  // Left out of the labelled scene, and listed with the reason.
  const fs::path scene = run.Dir() / "track_bop" / "train_real" / "000000";
  const BopScene bop = ReadBopSceneFolder(scene);
  EXPECT_EQ(bop.gt.count(5), 0u);
  EXPECT_EQ(bop.gt.count(17), 0u);
  const auto report = nlohmann::json::parse(ReadFileBytes(scene / "tracking.json"));
  EXPECT_NE(report[5]["verdict"].get<std::string>(), "accepted");
}

void CheckMasks(const ClosedLoopRun& run) {
  const DatasetPaths paths(run.Dir() / "track_bop", DatasetLayout::kBop);
  const DatasetPaths truth_paths(run.Dir() / "truth_bop", DatasetLayout::kBop);
  const fs::path scene = paths.SceneDir("train_real", 0), truth_scene = truth_paths.SceneDir("train_real", 0);
  const BopScene bop = ReadBopSceneFolder(scene), truth = ReadBopSceneFolder(truth_scene);
  ASSERT_GE(bop.gt.size(), 18u);
  double worst = 1, worst_visib = 1;
  int masks = 0;
  for (const auto& [im, gts] : bop.gt) {
    ASSERT_EQ(gts.size(), 3u);
    for (size_t g = 0; g < gts.size(); ++g) {
      const int gt_id = static_cast<int>(g);
      // Poses are the propagated ones: cam_from_model = cam_from_board * board_from_model.
      const Rigid3& est = gts[g].cam_from_model;
      const Rigid3& ref = truth.gt.at(im)[g].cam_from_model;
      EXPECT_LT((est.translation - ref.translation).norm(), 0.003) << "im " << im << " obj " << gts[g].obj_id;
      const double iou = Iou(ReadPng8(paths.MaskPath(scene, im, gt_id)), ReadPng8(truth_paths.MaskPath(truth_scene, im, gt_id)));
      const double iou_visib = Iou(ReadPng8(paths.MaskVisibPath(scene, im, gt_id)),
                                   ReadPng8(truth_paths.MaskVisibPath(truth_scene, im, gt_id)));
      EXPECT_GT(iou, 0.95) << "im " << im << " gt " << g;
      EXPECT_GT(iou_visib, 0.95) << "im " << im << " gt " << g;
      worst = std::min(worst, iou), worst_visib = std::min(worst_visib, iou_visib);
      ++masks;
    }
  }
  std::printf("%d masks: worst IoU %.4f (mask), %.4f (mask_visib)\n", masks, worst, worst_visib);
  // The labelled scene carries the board as world: cam_R_w2c / cam_t_w2c = cam_from_board.
  const TrackResult track = ReadTrackResult(run.Dir() / "track.json");
  for (const auto& [im, cam] : bop.camera) {
    ASSERT_TRUE(cam.cam_from_world.has_value());
    EXPECT_LT((cam.cam_from_world->translation - track.frames[im].cam_from_board->translation).norm(), 1e-6);
  }
}

TEST(ArucoClosedLoop, TrackAndLabelRecoverTheSimulatedCapture) {
  const ClosedLoopRun run;
  ASSERT_NO_FATAL_FAILURE(RunClosedLoop(run));
  {
    SCOPED_TRACE("camera poses: < 1 mm, < 0.1 deg on average");
    CheckCameraPoses(run);
  }
  {
    SCOPED_TRACE("frames with the board mostly hidden are rejected");
    CheckHiddenFramesRejected(run);
  }
  {
    SCOPED_TRACE("labelled masks: IoU > 0.95 against the true poses' masks");
    CheckMasks(run);
  }
}

}  // namespace
}  // namespace gtforge
