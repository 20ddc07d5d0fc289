// Per-frame results of tracking a camera against an ArUco board (annotate/aruco.h makes them),
// and the sequence-level check that rejects pose jumps and planar flips.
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
};
// "accepted", "no_markers", "too_few_markers", "high_rms", "pose_jump".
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

// A frame is a jump when it deviates from its neighbours' motion by more than the limit plus half
// the motion between those two neighbours (so uneven steps are judged by their own size). Where
// the two neighbours are further apart than max_reference_step_deg (a sparse photo set rather than
// a video), motion predicts nothing and the frame is not checked.
struct PoseJumpOptions {
  double max_rotation_deg = 10;    // <= 0 disables the rotation check
  double max_translation_m = 0.1;  // camera centre; <= 0 disables the translation check
  double max_reference_step_deg = 30;
};

// How far `pose` lies from the constant-velocity prediction between (or beyond) two other
// frames: rotation [deg] and camera-centre distance [m]. Frame indices give the time axis.
struct PoseDeviation {
  double rotation_deg = 0, translation_m = 0;
};
PoseDeviation PoseDifference(const Rigid3& cam_from_board_a, const Rigid3& cam_from_board_b);
PoseDeviation DeviationFromMotion(const Rigid3& cam_from_board, int index, const Rigid3& a, int index_a,
                                  const Rigid3& b, int index_b);

// Rejects accepted frames whose pose disagrees with the motion of every pair of reference frames
// among their nearest accepted neighbours (up to two on either side; interpolated between them or
// extrapolated beyond). The worst offender is rejected first and the rest re-checked, so flipped
// frames do not condemn their neighbours. Needs at least 3 accepted frames. Returns the number
// of frames rejected.
int RejectPoseJumps(std::vector<FrameTrack>& frames, const PoseJumpOptions& options);

}  // namespace gtforge
