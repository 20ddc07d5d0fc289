// Per-frame results of tracking a camera against an ArUco board (annotate/aruco.h makes them),
// whether the frames are a sequence or an unordered photo set, and the sequence-level check that
// rejects pose jumps and planar flips.
#pragma once

#include <optional>
#include <string>
#include <vector>

#include "libdata/camera.h"
#include "libdata/rigid3.h"

namespace gtforge {

// Intrinsics of a real capture: a pinhole K plus OpenCV distortion coefficients
// (k1, k2, p1, p2[, k3[, k4, k5, k6]]); empty = none.
struct CaptureCamera {
  PinholeCamera pinhole;
  std::vector<double> distortion;
};

enum class TrackVerdict {
  kAccepted,
  kNoMarkers,     // no marker of the board was found
  kTooFewMarkers, // fewer than TrackOptions::min_markers
  kHighRms,       // reprojection RMS above TrackOptions::max_rms_px
  kPoseJump,      // disagrees with the motion of its accepted neighbours (jump or planar flip)
  kAmbiguousPose, // the two planar (IPPE) solutions fit about equally well: a flip is likely
};
// "accepted", "no_markers", "too_few_markers", "high_rms", "pose_jump", "ambiguous_pose".
const char* TrackVerdictName(TrackVerdict v);
TrackVerdict TrackVerdictFromName(const std::string& name);  // throws std::invalid_argument

struct FrameTrack {
  std::string image;                    // where the frame came from (file name or video index)
  int markers = 0;                      // board markers used for the pose
  double rms_px = 0;                    // reprojection RMS of their corners [px]
  std::optional<Rigid3> cam_from_board; // set whenever a pose was estimated
  TrackVerdict verdict = TrackVerdict::kNoMarkers;
  std::string reason;                   // for a rejection: the measured value and the threshold
  bool accepted() const { return verdict == TrackVerdict::kAccepted; }
};

// One photo of a camera calibration from the board (`gtforge aruco calibrate`).
struct CalibrationImage {
  std::string image;     // file name
  int markers = 0;       // board markers detected
  double rms_px = 0;     // corner reprojection RMS under the final calibration (0: not posed)
  bool used = false;     // part of the final calibration
  std::string reason;    // why not
};

// Is the capture a sequence (motion between consecutive frames is small, so a frame can be judged
// by its temporal neighbours) or an unordered photo set (each shot from wherever the photographer
// stood: distance to other frames means nothing)?
enum class FrameOrder { kAuto, kSequence, kUnordered };
const char* FrameOrderName(FrameOrder order);         // "auto", "sequence", "unordered"
FrameOrder FrameOrderFromName(const std::string& name);  // throws std::invalid_argument

// The auto rule for images: consecutive accepted frames (adjacent in file order, each with a pose)
// form a close pair when the camera turns by at most max_step_deg and its centre moves by at most
// max_step_m. The set is a sequence when at least min_close_fraction of the pairs are close and
// there are at least 2 pairs; otherwise unordered. A video is always a sequence.
struct FrameOrderOptions {
  double max_step_deg = 20;
  double max_step_m = 0.2;
  double min_close_fraction = 0.75;
};
struct FrameOrderDecision {
  FrameOrder order = FrameOrder::kSequence;
  bool automatic = true;  // decided by the rule (false: given by --order)
  int pairs = 0, close_pairs = 0;
  std::string why;        // one line for the summary
};
FrameOrderDecision DecideFrameOrder(const std::vector<FrameTrack>& frames, bool is_video, FrameOrder requested,
                                    const FrameOrderOptions& options = {});

// The sequence check. A frame is judged against pairs of its temporal neighbours: accepted frames
// at most max_neighbour_gap frames away, up to two on either side. A pair counts only when its two
// frames agree with each other (they differ by at most max_reference_step_deg and
// max_reference_step_m); a frame with no such pair is not judged. A judged frame is a jump when it
// deviates from the motion of every agreeing pair by more than the limit plus half the pair's own
// motion (so uneven steps are judged by their own size).
struct PoseJumpOptions {
  double max_rotation_deg = 10;    // <= 0 disables the rotation check
  double max_translation_m = 0.1;  // camera centre; <= 0 disables the translation check
  double max_reference_step_deg = 15;
  double max_reference_step_m = 0.15;
  int max_neighbour_gap = 3;       // frames of the source, not accepted frames
};

// How far `pose` lies from the constant-velocity prediction between (or beyond) two other
// frames: rotation [deg] and camera-centre distance [m]. Frame indices give the time axis.
struct PoseDeviation {
  double rotation_deg = 0, translation_m = 0;
};
PoseDeviation PoseDifference(const Rigid3& cam_from_board_a, const Rigid3& cam_from_board_b);
PoseDeviation DeviationFromMotion(const Rigid3& cam_from_board, int index, const Rigid3& a, int index_a,
                                  const Rigid3& b, int index_b);

// Rejects accepted frames of a sequence that disagree with their temporal neighbours (above). The
// worst offender is rejected first and the rest re-checked, so flipped frames do not condemn their
// neighbours. `judged` counts the frames (accepted in the end or rejected here) that had an
// agreeing neighbour pair in the last pass.
struct PoseJumpStats {
  int judged = 0, rejected = 0;
};
PoseJumpStats RejectPoseJumps(std::vector<FrameTrack>& frames, const PoseJumpOptions& options);

}  // namespace gtforge
