#include "libdata/board_track.h"

#include <Eigen/Geometry>
#include <cmath>
#include <cstdio>
#include <stdexcept>

namespace gtforge {

namespace {

constexpr double kRadToDeg = 180.0 / M_PI;

struct Named {
  TrackVerdict verdict;
  const char* name;
};
constexpr Named kVerdicts[] = {{TrackVerdict::kAccepted, "accepted"},
                               {TrackVerdict::kNoMarkers, "no_markers"},
                               {TrackVerdict::kTooFewMarkers, "too_few_markers"},
                               {TrackVerdict::kHighRms, "high_rms"},
                               {TrackVerdict::kPoseJump, "pose_jump"}};

Eigen::Vector3d CameraCentre(const Rigid3& cam_from_board) { return Inverse(cam_from_board).translation; }

}  // namespace

const char* TrackVerdictName(TrackVerdict v) {
  for (const Named& n : kVerdicts)
    if (n.verdict == v) return n.name;
  return "unknown";
}

TrackVerdict TrackVerdictFromName(const std::string& name) {
  for (const Named& n : kVerdicts)
    if (name == n.name) return n.verdict;
  throw std::invalid_argument("unknown verdict \"" + name +
                              "\" (expected accepted, no_markers, too_few_markers, high_rms or pose_jump)");
}

PoseDeviation PoseDifference(const Rigid3& a, const Rigid3& b) {
  PoseDeviation d;
  d.rotation_deg = std::abs(Eigen::AngleAxisd(a.rotation.transpose() * b.rotation).angle()) * kRadToDeg;
  d.translation_m = (CameraCentre(a) - CameraCentre(b)).norm();
  return d;
}

PoseDeviation DeviationFromMotion(const Rigid3& pose, int index, const Rigid3& a, int index_a, const Rigid3& b,
                                  int index_b) {
  const double s = static_cast<double>(index - index_a) / (index_b - index_a);
  // Rotation on the SO(3) geodesic R_a * exp(s * log(R_a^T R_b)), camera centre on the line.
  const Eigen::AngleAxisd step(a.rotation.transpose() * b.rotation);
  Rigid3 predicted;
  predicted.rotation = a.rotation * Eigen::AngleAxisd(s * step.angle(), step.axis()).toRotationMatrix();
  const Eigen::Vector3d ca = CameraCentre(a), cb = CameraCentre(b);
  predicted.translation = -(predicted.rotation * (ca + s * (cb - ca)));
  return PoseDifference(predicted, pose);
}

int RejectPoseJumps(std::vector<FrameTrack>& frames, const PoseJumpOptions& options) {
  const bool check_rotation = options.max_rotation_deg > 0, check_translation = options.max_translation_m > 0;
  if (!check_rotation && !check_translation) return 0;
  int rejected = 0;
  while (true) {
    std::vector<int> ok;
    for (int i = 0; i < static_cast<int>(frames.size()); ++i)
      if (frames[i].accepted()) ok.push_back(i);
    if (ok.size() < 3) return rejected;
    int worst = -1;
    double worst_score = 1.0;  // deviation / threshold; above 1 means rejected
    PoseDeviation worst_dev, worst_limits;
    int worst_a = 0, worst_b = 0;
    for (size_t k = 0; k < ok.size(); ++k) {
      size_t ka, kb;
      if (k == 0) ka = 1, kb = 2;
      else if (k + 1 == ok.size()) ka = k - 2, kb = k - 1;
      else ka = k - 1, kb = k + 1;
      const PoseDeviation d = DeviationFromMotion(*frames[ok[k]].cam_from_board, ok[k], *frames[ok[ka]].cam_from_board,
                                                  ok[ka], *frames[ok[kb]].cam_from_board, ok[kb]);
      // Sparse captures move a lot between frames and follow no constant velocity: the limits
      // grow by half the motion between the two reference frames.
      const PoseDeviation motion = PoseDifference(*frames[ok[ka]].cam_from_board, *frames[ok[kb]].cam_from_board);
      const double rotation_limit = options.max_rotation_deg + 0.5 * motion.rotation_deg;
      const double translation_limit = options.max_translation_m + 0.5 * motion.translation_m;
      double score = 0;
      if (check_rotation) score = std::max(score, d.rotation_deg / rotation_limit);
      if (check_translation) score = std::max(score, d.translation_m / translation_limit);
      if (score > worst_score) {
        worst_score = score, worst = ok[k], worst_dev = d, worst_a = ok[ka], worst_b = ok[kb];
        worst_limits = {rotation_limit, translation_limit};
      }
    }
    if (worst < 0) return rejected;
    char reason[200];
    std::snprintf(reason, sizeof(reason),
                  "pose deviates %.2f deg / %.1f mm from the motion of frames %d and %d (limits %.2f deg / %.1f mm)",
                  worst_dev.rotation_deg, worst_dev.translation_m * 1000, worst_a, worst_b, worst_limits.rotation_deg,
                  worst_limits.translation_m * 1000);
    frames[worst].verdict = TrackVerdict::kPoseJump;
    frames[worst].reason = reason;
    ++rejected;
  }
}

}  // namespace gtforge
