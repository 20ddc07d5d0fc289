// Pose-jump rejection on synthetic camera paths: a smooth dense orbit, a sparse photo set, and
// sequences with one or two flipped frames.
#include <gtest/gtest.h>

#include <cmath>

#include "libdata/board_track.h"

namespace gtforge {
namespace {

// cam_from_board of a camera on a circle of radius r at height h above the board, looking at
// the origin, frame i of n over `turn` radians.
Rigid3 OrbitPose(int i, int n, double turn, double r = 0.5, double h = 0.4) {
  const double a = turn * i / n;
  const Eigen::Vector3d eye(r * std::cos(a), r * std::sin(a), -h);
  return LookAt(eye, Eigen::Vector3d::Zero(), -Eigen::Vector3d::UnitZ());
}

std::vector<FrameTrack> Accepted(const std::vector<Rigid3>& poses) {
  std::vector<FrameTrack> frames;
  for (const Rigid3& p : poses) {
    FrameTrack f;
    f.verdict = TrackVerdict::kAccepted;
    f.cam_from_board = p;
    frames.push_back(f);
  }
  return frames;
}

// The planar flip: the board seen mirrored about the camera's viewing ray, a rotation of
// 2 * tilt about an axis in the image plane.
Rigid3 Flipped(const Rigid3& p, double degrees) {
  return Rigid3(Eigen::AngleAxisd(degrees * M_PI / 180, Eigen::Vector3d::UnitX()).toRotationMatrix(),
                Eigen::Vector3d::Zero()) * p;
}

TEST(PoseJumps, DeviationFromMotionIsZeroOnAUniformOrbit) {
  const PoseDeviation mid = DeviationFromMotion(OrbitPose(5, 60, 2 * M_PI), 5, OrbitPose(4, 60, 2 * M_PI), 4,
                                                OrbitPose(6, 60, 2 * M_PI), 6);
  EXPECT_LT(mid.rotation_deg, 1e-9);
  EXPECT_LT(mid.translation_m, 0.5 * (1 - std::cos(2 * M_PI / 60)) + 1e-9);  // chord vs arc
  const PoseDeviation ahead = DeviationFromMotion(OrbitPose(7, 60, 2 * M_PI), 7, OrbitPose(5, 60, 2 * M_PI), 5,
                                                  OrbitPose(6, 60, 2 * M_PI), 6);
  EXPECT_LT(ahead.rotation_deg, 1e-9);
  const PoseDeviation d = PoseDifference(OrbitPose(0, 4, 2 * M_PI), OrbitPose(1, 4, 2 * M_PI));
  EXPECT_NEAR(d.rotation_deg, 90, 1e-9);
  EXPECT_NEAR(d.translation_m, 0.5 * std::sqrt(2.0), 1e-9);
}

TEST(PoseJumps, SmoothSequencesKeepEveryFrame) {
  std::vector<Rigid3> dense, sparse;
  for (int i = 0; i < 120; ++i) dense.push_back(OrbitPose(i, 120, 2 * M_PI));
  for (int i = 0; i < 12; ++i) sparse.push_back(OrbitPose(i, 12, 2 * M_PI));  // 30 degree steps
  std::vector<FrameTrack> a = Accepted(dense), b = Accepted(sparse);
  EXPECT_EQ(RejectPoseJumps(a, {}), 0);
  EXPECT_EQ(RejectPoseJumps(b, {}), 0);
}

TEST(PoseJumps, AFlippedFrameIsRejectedAndItsNeighboursKept) {
  std::vector<Rigid3> poses;
  for (int i = 0; i < 40; ++i) poses.push_back(OrbitPose(i, 120, 2 * M_PI));
  for (int flipped : {0, 17, 39}) {
    std::vector<Rigid3> p = poses;
    p[flipped] = Flipped(p[flipped], 25);
    std::vector<FrameTrack> frames = Accepted(p);
    EXPECT_EQ(RejectPoseJumps(frames, {}), 1) << "flipped frame " << flipped;
    EXPECT_EQ(frames[flipped].verdict, TrackVerdict::kPoseJump);
    EXPECT_NE(frames[flipped].reason.find("deg"), std::string::npos);
  }
  // Two flipped frames side by side: both go, the good frames around them stay.
  std::vector<Rigid3> p = poses;
  p[20] = Flipped(p[20], 30);
  p[21] = Flipped(p[21], -30);
  std::vector<FrameTrack> frames = Accepted(p);
  EXPECT_EQ(RejectPoseJumps(frames, {}), 2);
  EXPECT_EQ(frames[20].verdict, TrackVerdict::kPoseJump);
  EXPECT_EQ(frames[21].verdict, TrackVerdict::kPoseJump);
  // Rejected frames (no pose) are skipped when choosing neighbours; limits <= 0 turn it off.
  frames = Accepted(p);
  frames[19].verdict = TrackVerdict::kTooFewMarkers;
  EXPECT_EQ(RejectPoseJumps(frames, {0, 0}), 0);
}

TEST(PoseJumps, VerdictNamesRoundTrip) {
  for (TrackVerdict v : {TrackVerdict::kAccepted, TrackVerdict::kNoMarkers, TrackVerdict::kTooFewMarkers,
                         TrackVerdict::kHighRms, TrackVerdict::kPoseJump})
    EXPECT_EQ(TrackVerdictFromName(TrackVerdictName(v)), v);
  EXPECT_THROW(TrackVerdictFromName("ok"), std::invalid_argument);
}

}  // namespace
}  // namespace gtforge
