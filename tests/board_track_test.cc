// Pose-jump rejection on synthetic camera paths: a smooth dense orbit, a sparse photo set, and
// sequences with one or two flipped frames; the sequence / unordered decision.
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
  EXPECT_EQ(RejectPoseJumps(a, {}).rejected, 0);
  EXPECT_EQ(RejectPoseJumps(b, {}).rejected, 0);
}

TEST(PoseJumps, AFlippedFrameIsRejectedAndItsNeighboursKept) {
  std::vector<Rigid3> poses;
  for (int i = 0; i < 40; ++i) poses.push_back(OrbitPose(i, 120, 2 * M_PI));
  for (int flipped : {0, 17, 39}) {
    std::vector<Rigid3> p = poses;
    p[flipped] = Flipped(p[flipped], 25);
    std::vector<FrameTrack> frames = Accepted(p);
    EXPECT_EQ(RejectPoseJumps(frames, {}).rejected, 1) << "flipped frame " << flipped;
    EXPECT_EQ(frames[flipped].verdict, TrackVerdict::kPoseJump);
    EXPECT_NE(frames[flipped].reason.find("deg"), std::string::npos);
  }
  // Two flipped frames side by side: both go, the good frames around them stay.
  std::vector<Rigid3> p = poses;
  p[20] = Flipped(p[20], 30);
  p[21] = Flipped(p[21], -30);
  std::vector<FrameTrack> frames = Accepted(p);
  EXPECT_EQ(RejectPoseJumps(frames, {}).rejected, 2);
  EXPECT_EQ(frames[20].verdict, TrackVerdict::kPoseJump);
  EXPECT_EQ(frames[21].verdict, TrackVerdict::kPoseJump);
  // Rejected frames (no pose) are skipped when choosing neighbours; limits <= 0 turn it off.
  frames = Accepted(p);
  frames[19].verdict = TrackVerdict::kTooFewMarkers;
  EXPECT_EQ(RejectPoseJumps(frames, {0, 0}).rejected, 0);
}

TEST(PoseJumps, OnlyAgreeingTemporalNeighboursJudge) {
  // Every frame of a dense orbit is judged; the flipped one is rejected.
  std::vector<Rigid3> poses;
  for (int i = 0; i < 30; ++i) poses.push_back(OrbitPose(i, 120, 2 * M_PI));
  poses[10] = Flipped(poses[10], 25);
  std::vector<FrameTrack> frames = Accepted(poses);
  const PoseJumpStats stats = RejectPoseJumps(frames, {});
  EXPECT_EQ(stats.rejected, 1);
  EXPECT_EQ(stats.judged, 30);
  // Neighbours that disagree with each other judge nothing: a frame between two far-apart shots
  // stays, however far it is from them.
  std::vector<Rigid3> sparse = {OrbitPose(0, 8, 2 * M_PI), OrbitPose(3, 8, 2 * M_PI), OrbitPose(6, 8, 2 * M_PI)};
  std::vector<FrameTrack> apart = Accepted(sparse);
  const PoseJumpStats none = RejectPoseJumps(apart, {});
  EXPECT_EQ(none.judged, 0);
  EXPECT_EQ(none.rejected, 0);
  // Neighbours more than max_neighbour_gap frames away are not temporal neighbours.
  frames = Accepted(poses);
  for (int i : {7, 8, 9, 11, 12, 13}) frames[i].verdict = TrackVerdict::kTooFewMarkers;
  EXPECT_EQ(RejectPoseJumps(frames, {}).rejected, 0);
  EXPECT_EQ(frames[10].verdict, TrackVerdict::kAccepted);
}

TEST(FrameOrder, VideosAreSequencesAndPhotoSetsAreJudgedByTheirSteps) {
  std::vector<Rigid3> orbit, shuffled;
  for (int i = 0; i < 24; ++i) orbit.push_back(OrbitPose(i, 72, 2 * M_PI));  // 5 degree steps
  for (int i = 0; i < 24; ++i) shuffled.push_back(OrbitPose((i * 7) % 24, 24, 2 * M_PI));  // 105 degree steps
  const std::vector<FrameTrack> smooth = Accepted(orbit), unordered = Accepted(shuffled);
  FrameOrderDecision d = DecideFrameOrder(smooth, false, FrameOrder::kAuto);
  EXPECT_EQ(d.order, FrameOrder::kSequence);
  EXPECT_EQ(d.pairs, 23);
  EXPECT_EQ(d.close_pairs, 23);
  d = DecideFrameOrder(unordered, false, FrameOrder::kAuto);
  EXPECT_EQ(d.order, FrameOrder::kUnordered);
  EXPECT_EQ(d.close_pairs, 0);
  EXPECT_NE(d.why.find("0 of 23 consecutive accepted pairs"), std::string::npos) << d.why;
  EXPECT_EQ(DecideFrameOrder(unordered, true, FrameOrder::kAuto).order, FrameOrder::kSequence);  // a video
  d = DecideFrameOrder(smooth, false, FrameOrder::kUnordered);
  EXPECT_EQ(d.order, FrameOrder::kUnordered);
  EXPECT_FALSE(d.automatic);
  // 3 of 4 pairs close (75 %) is a sequence, 2 of 4 is not.
  std::vector<Rigid3> mixed = {orbit[0], orbit[1], orbit[2], orbit[3], shuffled[5]};
  EXPECT_EQ(DecideFrameOrder(Accepted(mixed), false, FrameOrder::kAuto).order, FrameOrder::kSequence);
  mixed[3] = shuffled[9];
  EXPECT_EQ(DecideFrameOrder(Accepted(mixed), false, FrameOrder::kAuto).order, FrameOrder::kUnordered);
  EXPECT_EQ(FrameOrderFromName("unordered"), FrameOrder::kUnordered);
  EXPECT_THROW(FrameOrderFromName("random"), std::invalid_argument);
}

TEST(PoseJumps, VerdictNamesRoundTrip) {
  for (TrackVerdict v : {TrackVerdict::kAccepted, TrackVerdict::kNoMarkers, TrackVerdict::kTooFewMarkers,
                         TrackVerdict::kHighRms, TrackVerdict::kPoseJump, TrackVerdict::kAmbiguousPose})
    EXPECT_EQ(TrackVerdictFromName(TrackVerdictName(v)), v);
  EXPECT_THROW(TrackVerdictFromName("ok"), std::invalid_argument);
}

}  // namespace
}  // namespace gtforge
