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
  struct Verdict {
    double score = 0;  // deviation / limit over the best-agreeing reference pair; > 1 is a jump
    PoseDeviation deviation, limits;
    int a = -1, b = -1;
  };
  auto pose = [&](int i) -> const Rigid3& { return *frames[i].cam_from_board; };
  int rejected = 0;
  while (true) {
    std::vector<int> ok;
    for (int i = 0; i < static_cast<int>(frames.size()); ++i)
      if (frames[i].accepted()) ok.push_back(i);
    if (ok.size() < 3) return rejected;
    int worst = -1;
    Verdict worst_verdict;
    worst_verdict.score = 1.0;
    for (int k = 0; k < static_cast<int>(ok.size()); ++k) {
      // References: up to two accepted frames on either side. A frame is judged by the pair that
      // agrees with it best, so one bad neighbour (or two flipped frames in a row) cannot
      // condemn a good frame; pairs further apart than max_reference_step_deg predict nothing.
      std::vector<int> near;
      for (int j = std::max(0, k - 2); j <= std::min(static_cast<int>(ok.size()) - 1, k + 2); ++j)
        if (j != k) near.push_back(ok[j]);
      Verdict best;
      bool checked = false;
      for (size_t p = 0; p < near.size(); ++p) {
        for (size_t q = p + 1; q < near.size(); ++q) {
          const int ia = near[p], ib = near[q];
          const PoseDeviation motion = PoseDifference(pose(ia), pose(ib));
          if (motion.rotation_deg > options.max_reference_step_deg) continue;
          Verdict v;
          v.a = ia, v.b = ib;
          v.deviation = DeviationFromMotion(pose(ok[k]), ok[k], pose(ia), ia, pose(ib), ib);
          // Uneven steps are judged by their own size: the limits grow by half the references' motion.
          v.limits = {options.max_rotation_deg + 0.5 * motion.rotation_deg,
                      options.max_translation_m + 0.5 * motion.translation_m};
          if (check_rotation) v.score = std::max(v.score, v.deviation.rotation_deg / v.limits.rotation_deg);
          if (check_translation) v.score = std::max(v.score, v.deviation.translation_m / v.limits.translation_m);
          if (!checked || v.score < best.score) best = v;
          checked = true;
        }
      }
      if (checked && best.score > worst_verdict.score) worst = ok[k], worst_verdict = best;
    }
    if (worst < 0) return rejected;
    const Verdict& v = worst_verdict;
    char reason[200];
    std::snprintf(reason, sizeof(reason),
                  "pose deviates %.2f deg / %.1f mm from the motion of frames %d and %d (limits %.2f deg / %.1f mm)",
                  v.deviation.rotation_deg, v.deviation.translation_m * 1000, v.a, v.b, v.limits.rotation_deg,
                  v.limits.translation_m * 1000);
    frames[worst].verdict = TrackVerdict::kPoseJump;
    frames[worst].reason = reason;
    ++rejected;
  }
}

}  // namespace gtforge
