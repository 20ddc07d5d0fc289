// Unordered photo sets (issue 12): independent random views of the board (0.4-0.8 m, tilt 0-50
// deg, any azimuth and roll, blur and noise; annotate/board_photo_sim.h) plus frames with a heavy
// occluder or the board out of view, tracked by `gtforge aruco track`: the set is recognised as
// unordered, >= 95 % of the good frames are accepted with mean errors < 0.5 mm / 0.05 deg, no
// frame is accepted with a wrong pose, and no frame is rejected for its distance to the others.
// A smooth sequence with one injected jump still loses that frame (and only it).
#include <gtest/gtest.h>

#include <cmath>
#include <fstream>

#include "annotate/aruco.h"
#include "annotate/board_photo_sim.h"
#include "formats/aruco_io.h"
#include "formats/image_io.h"
#include "test_util.h"

namespace gtforge {
namespace {

using testing::RunGtforge;
using testing::SourceDir;
using testing::TempDir;
namespace fs = std::filesystem;

constexpr uint64_t kSeed = 12;

std::string BoardPath() { return (SourceDir() / "samples" / "aruco" / "board.json").string(); }

CaptureCamera Camera640() {
  CaptureCamera c;
  c.pinhole = {615, 615, 319.5, 239.5, 640, 480};
  return c;
}

void WriteCameraJson(const fs::path& path, const CaptureCamera& c) {
  const PinholeCamera& p = c.pinhole;
  std::ofstream(path) << "{\"K\": [" << p.fx << ", 0, " << p.cx << ", 0, " << p.fy << ", " << p.cy
                      << ", 0, 0, 1], \"width\": " << p.width << ", \"height\": " << p.height << "}\n";
}

double RotationDeg(const Eigen::Matrix3d& a, const Eigen::Matrix3d& b) {
  return std::abs(Eigen::AngleAxisd(a.transpose() * b).angle()) * 180 / M_PI;
}

struct Shot {
  Rigid3 cam_from_board;
  bool good = true;  // false: occluded or out of view, must not be accepted
};

// Turns the camera about its own y axis: the board leaves the field of view.
Rigid3 LookAway(const Rigid3& p, double degrees) {
  return Rigid3(Eigen::AngleAxisd(degrees * M_PI / 180, Eigen::Vector3d::UnitY()).toRotationMatrix(),
                Eigen::Vector3d::Zero()) * p;
}

void WriteShots(const fs::path& dir, const std::vector<Shot>& shots, const std::vector<PhotoDefect>& defects) {
  BoardPhotoOptions o;
  o.board = ReadBoardSpec(BoardPath());
  o.camera = Camera640();
  const BoardPhotoSimulator sim(o);
  fs::create_directories(dir);
  for (size_t i = 0; i < shots.size(); ++i) {
    char name[32];
    std::snprintf(name, sizeof(name), "IMG_%04zu.png", i);
    WritePng(dir / name, sim.Render(shots[i].cam_from_board, defects[i], kSeed, static_cast<int>(i)), 1);
  }
}

struct Errors {
  int good = 0, good_accepted = 0, wrong_accepts = 0;
  double t_mean = 0, r_mean = 0, t_max = 0, r_max = 0;
};

Errors Compare(const TrackResult& track, const std::vector<Shot>& shots) {
  Errors e;
  EXPECT_EQ(track.frames.size(), shots.size());
  for (size_t i = 0; i < shots.size() && i < track.frames.size(); ++i) {
    const FrameTrack& f = track.frames[i];
    e.good += shots[i].good;
    if (!f.accepted()) continue;
    const double t = (f.cam_from_board->translation - shots[i].cam_from_board.translation).norm();
    const double r = RotationDeg(f.cam_from_board->rotation, shots[i].cam_from_board.rotation);
    if (!shots[i].good || t > 0.003 || r > 0.3) {
      ++e.wrong_accepts;
      ADD_FAILURE() << "frame " << i << " accepted with error " << t * 1000 << " mm / " << r << " deg"
                    << (shots[i].good ? "" : " (occluded or out of view)");
      continue;
    }
    ++e.good_accepted;
    e.t_mean += t, e.r_mean += r;
    e.t_max = std::max(e.t_max, t), e.r_max = std::max(e.r_max, r);
  }
  if (e.good_accepted) e.t_mean /= e.good_accepted, e.r_mean /= e.good_accepted;
  return e;
}

TEST(ArucoPhotoSet, AnUnorderedSetOfRandomViewsIsTrackedWithoutMotionRejection) {
  TempDir dir;
  const ArucoBoardSpec board = ReadBoardSpec(BoardPath());
  std::vector<Shot> shots;
  std::vector<PhotoDefect> defects;
  for (int i = 0; i < 36; ++i) {
    shots.push_back({RandomBoardView(board, {}, kSeed, i), true});
    defects.push_back(PhotoDefect::kNone);
  }
  for (int i : {7, 23}) shots[i].good = false, defects[i] = PhotoDefect::kOccluder;
  for (int i : {12, 30}) shots[i] = {LookAway(shots[i].cam_from_board, 75), false};
  WriteShots(dir / "photos", shots, defects);
  WriteCameraJson(dir / "camera.json", Camera640());
  const std::string common = (dir / "photos").string() + " --camera " + (dir / "camera.json").string() +
                             " --board " + BoardPath() + " -j 2 -q";
  const auto r = RunGtforge("aruco track " + common + " -o " + (dir / "auto.json").string());
  ASSERT_EQ(r.exit_code, 0) << r.output;
  std::printf("%s", r.output.c_str());
  EXPECT_NE(r.output.find("order: unordered (auto:"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("no motion check"), std::string::npos) << r.output;
  const TrackResult track = ReadTrackResult(dir / "auto.json");
  EXPECT_EQ(track.order, "unordered");
  const Errors e = Compare(track, shots);
  std::printf("good frames accepted %d of %d; error mean %.3f mm / %.4f deg, max %.3f mm / %.4f deg\n",
              e.good_accepted, e.good, e.t_mean * 1000, e.r_mean, e.t_max * 1000, e.r_max);
  EXPECT_GE(e.good_accepted, std::ceil(0.95 * e.good));
  EXPECT_EQ(e.wrong_accepts, 0);
  EXPECT_LT(e.t_mean, 0.0005);
  EXPECT_LT(e.r_mean, 0.05);
  for (const FrameTrack& f : track.frames) EXPECT_NE(f.verdict, TrackVerdict::kPoseJump) << f.image << ": " << f.reason;

}

TEST(ArucoPhotoSet, ASmoothSequenceIsRecognisedAndAnInjectedJumpRejected) {
  TempDir dir;
  const ArucoBoardSpec board = ReadBoardSpec(BoardPath());
  // A hand-held sweep: the camera circles the board centre at 0.55 m, 35 deg tilt, 4 deg steps.
  std::vector<Shot> shots;
  const Eigen::Vector3d centre(board.Width() / 2, board.Height() / 2, 0);
  for (int i = 0; i < 20; ++i) {
    const double a = i * 4 * M_PI / 180, tilt = 35 * M_PI / 180;
    const Eigen::Vector3d eye =
        centre + 0.55 * Eigen::Vector3d(std::sin(tilt) * std::cos(a), std::sin(tilt) * std::sin(a), -std::cos(tilt));
    shots.push_back({LookAt(eye, centre, -Eigen::Vector3d::UnitZ()), true});
  }
  // Frame 11 is a different shot: 25 degrees further round and 15 cm closer.
  {
    const double a = (11 * 4 + 25) * M_PI / 180, tilt = 35 * M_PI / 180;
    const Eigen::Vector3d eye =
        centre + 0.40 * Eigen::Vector3d(std::sin(tilt) * std::cos(a), std::sin(tilt) * std::sin(a), -std::cos(tilt));
    shots[11].cam_from_board = LookAt(eye, centre, -Eigen::Vector3d::UnitZ());
  }
  WriteShots(dir / "sweep", shots, std::vector<PhotoDefect>(shots.size(), PhotoDefect::kNone));
  WriteCameraJson(dir / "camera.json", Camera640());
  const auto r = RunGtforge("aruco track " + (dir / "sweep").string() + " --camera " + (dir / "camera.json").string() +
                            " --board " + BoardPath() + " -j 2 -q -o " + (dir / "t.json").string());
  ASSERT_EQ(r.exit_code, 0) << r.output;
  std::printf("%s", r.output.c_str());
  EXPECT_NE(r.output.find("order: sequence (auto:"), std::string::npos) << r.output;
  const TrackResult track = ReadTrackResult(dir / "t.json");
  EXPECT_EQ(track.order, "sequence");
  EXPECT_GE(track.motion_judged, 18);
  for (size_t i = 0; i < track.frames.size(); ++i) {
    if (i == 11) EXPECT_EQ(track.frames[i].verdict, TrackVerdict::kPoseJump);
    else EXPECT_TRUE(track.frames[i].accepted()) << i << ": " << track.frames[i].reason;
  }
  // Told it is an unordered set, the odd shot is kept: it is a good pose, only out of line.
  const auto u = RunGtforge("aruco track " + (dir / "sweep").string() + " --camera " + (dir / "camera.json").string() +
                            " --board " + BoardPath() + " --order unordered -j 2 -q -o " + (dir / "u.json").string());
  ASSERT_EQ(u.exit_code, 0) << u.output;
  EXPECT_NE(u.output.find("order: unordered (--order); no motion check"), std::string::npos) << u.output;
  const TrackResult unordered = ReadTrackResult(dir / "u.json");
  EXPECT_TRUE(unordered.frames[11].accepted()) << unordered.frames[11].reason;
  EXPECT_LT((unordered.frames[11].cam_from_board->translation - shots[11].cam_from_board.translation).norm(), 0.002);
}

// Far, nearly frontal views, where the planar pose flip is likely (the two solutions are 10-50 deg
// apart): no frame may be accepted with the flipped pose (off by more than 3 deg), some are
// ambiguous_pose, and frames where the two solutions are told apart stay accepted.
TEST(ArucoPhotoSet, AmbiguousPlanarPosesAreRejectedNotAcceptedFlipped) {
  BoardPhotoOptions o;
  o.board = ReadBoardSpec(BoardPath());
  o.camera = Camera640();
  const BoardPhotoSimulator sim(o);
  const BoardTracker tracker(o.board, o.camera, TrackOptions{});
  RandomViewOptions far;
  far.min_distance = 1.1, far.max_distance = 1.7, far.max_tilt_deg = 25;
  int ambiguous = 0, wrong = 0, accepted = 0;
  for (int i = 0; i < 24; ++i) {
    const Rigid3 truth = RandomBoardView(o.board, far, kSeed + 1, i);
    const BoardDetection d = tracker.Track(sim.Render(truth, PhotoDefect::kNone, kSeed + 1, i));
    if (!d.track.cam_from_board) continue;
    const double r = RotationDeg(d.track.cam_from_board->rotation, truth.rotation);
    std::printf("view %2d: %-15s rms %.3f, flipped %.3f px (ratio %.2f, %.1f deg away), error %.2f deg  %s\n", i,
                TrackVerdictName(d.track.verdict), d.track.rms_px, d.flip_rms_px, d.flip_rms_px / d.track.rms_px,
                d.flip_deg, r, d.track.reason.c_str());
    ambiguous += d.track.verdict == TrackVerdict::kAmbiguousPose;
    accepted += d.track.accepted();
    if (d.track.accepted() && r > 3) ++wrong;
  }
  std::printf("far views: %d accepted, %d ambiguous, %d accepted with an error > 3 deg\n", accepted, ambiguous, wrong);
  EXPECT_EQ(wrong, 0);
  EXPECT_GT(ambiguous, 0);
  EXPECT_GT(accepted, 0);
}

}  // namespace
}  // namespace gtforge
