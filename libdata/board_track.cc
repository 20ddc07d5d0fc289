#include "libdata/board_track.h"

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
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
                               {TrackVerdict::kPoseJump, "pose_jump"},
                               {TrackVerdict::kAmbiguousPose, "ambiguous_pose"}};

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
                              "\" (expected accepted, no_markers, too_few_markers, high_rms, pose_jump or ambiguous_pose)");
}

const char* FrameOrderName(FrameOrder order) {
  switch (order) {
    case FrameOrder::kAuto: return "auto";
    case FrameOrder::kSequence: return "sequence";
    case FrameOrder::kUnordered: return "unordered";
  }
  return "unknown";
}

FrameOrder FrameOrderFromName(const std::string& name) {
  for (FrameOrder o : {FrameOrder::kAuto, FrameOrder::kSequence, FrameOrder::kUnordered})
    if (name == FrameOrderName(o)) return o;
  throw std::invalid_argument("--order: expected auto, sequence or unordered, got \"" + name + "\"");
}

FrameOrderDecision DecideFrameOrder(const std::vector<FrameTrack>& frames, bool is_video, FrameOrder requested,
                                    const FrameOrderOptions& options) {
  FrameOrderDecision d;
  for (size_t i = 0; i + 1 < frames.size(); ++i) {
    if (!frames[i].accepted() || !frames[i + 1].accepted()) continue;
    const PoseDeviation step = PoseDifference(*frames[i].cam_from_board, *frames[i + 1].cam_from_board);
    ++d.pairs;
    if (step.rotation_deg <= options.max_step_deg && step.translation_m <= options.max_step_m) ++d.close_pairs;
  }
  char why[200];
  if (requested != FrameOrder::kAuto) {
    d.order = requested;
    d.automatic = false;
    std::snprintf(why, sizeof(why), "%s (--order)", FrameOrderName(requested));
  } else if (is_video) {
    d.order = FrameOrder::kSequence;
    std::snprintf(why, sizeof(why), "sequence (a video)");
  } else {
    const bool sequence = d.pairs >= 2 && d.close_pairs >= options.min_close_fraction * d.pairs;
    d.order = sequence ? FrameOrder::kSequence : FrameOrder::kUnordered;
    std::snprintf(why, sizeof(why), "%s (auto: %d of %d consecutive accepted pairs within %.0f deg / %.0f mm, %s %.0f %%)",
                  FrameOrderName(d.order), d.close_pairs, d.pairs, options.max_step_deg, options.max_step_m * 1000,
                  sequence ? "at least" : "fewer than", options.min_close_fraction * 100);
  }
  d.why = why;
  return d;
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

PoseJumpStats RejectPoseJumps(std::vector<FrameTrack>& frames, const PoseJumpOptions& options) {
  PoseJumpStats stats;
  const bool check_rotation = options.max_rotation_deg > 0, check_translation = options.max_translation_m > 0;
  if (!check_rotation && !check_translation) return stats;
  struct Verdict {
    double score = 0;  // deviation / limit over the best-agreeing reference pair; > 1 is a jump
    PoseDeviation deviation, limits;
    int a = -1, b = -1;
  };
  auto pose = [&](int i) -> const Rigid3& { return *frames[i].cam_from_board; };
  while (true) {
    std::vector<int> ok;
    for (int i = 0; i < static_cast<int>(frames.size()); ++i)
      if (frames[i].accepted()) ok.push_back(i);
    int worst = -1, judged = 0;
    Verdict worst_verdict;
    worst_verdict.score = 1.0;
    for (int k = 0; k < static_cast<int>(ok.size()); ++k) {
      // References: up to two accepted temporal neighbours on either side. A frame is judged by
      // the agreeing pair that agrees with it best, so one bad neighbour (or two flipped frames in
      // a row) cannot condemn a good frame.
      std::vector<int> near;
      for (int j = std::max(0, k - 2); j <= std::min(static_cast<int>(ok.size()) - 1, k + 2); ++j)
        if (j != k && std::abs(ok[j] - ok[k]) <= options.max_neighbour_gap) near.push_back(ok[j]);
      Verdict best;
      bool checked = false;
      for (size_t p = 0; p < near.size(); ++p) {
        for (size_t q = p + 1; q < near.size(); ++q) {
          const int ia = near[p], ib = near[q];
          const PoseDeviation motion = PoseDifference(pose(ia), pose(ib));
          if (motion.rotation_deg > options.max_reference_step_deg ||
              motion.translation_m > options.max_reference_step_m)
            continue;  // the neighbours disagree with each other: they predict nothing
          Verdict v;
          v.a = ia, v.b = ib;
          v.deviation = DeviationFromMotion(pose(ok[k]), ok[k], pose(ia), ia, pose(ib), ib);
          v.limits = {options.max_rotation_deg + 0.5 * motion.rotation_deg,
                      options.max_translation_m + 0.5 * motion.translation_m};
          if (check_rotation) v.score = std::max(v.score, v.deviation.rotation_deg / v.limits.rotation_deg);
          if (check_translation) v.score = std::max(v.score, v.deviation.translation_m / v.limits.translation_m);
          if (!checked || v.score < best.score) best = v;
          checked = true;
        }
      }
      judged += checked;
      if (checked && best.score > worst_verdict.score) worst = ok[k], worst_verdict = best;
    }
    if (worst < 0) {
      stats.judged = judged + stats.rejected;
      return stats;
    }
    const Verdict& v = worst_verdict;
    char reason[200];
    std::snprintf(reason, sizeof(reason),
                  "pose deviates %.2f deg / %.1f mm from the motion of frames %d and %d (limits %.2f deg / %.1f mm)",
                  v.deviation.rotation_deg, v.deviation.translation_m * 1000, v.a, v.b, v.limits.rotation_deg,
                  v.limits.translation_m * 1000);
    frames[worst].verdict = TrackVerdict::kPoseJump;
    frames[worst].reason = reason;
    ++stats.rejected;
  }
}

}  // namespace gtforge
