// gtforge aruco track: an image sequence + intrinsics + board spec -> per-frame cam_from_board
// with quality and a verdict (annotate/aruco.h, libdata/board_track.h).
#include <algorithm>
#include <cstdio>
#include <map>
#include <memory>
#include <utility>

#include "libdata/parallel.h"
#include "tools/cli/aruco_commands.h"
#include "tools/cli/cli.h"
#include "tools/cli/progress_bar.h"
#include "tools/pipelines/aruco_capture.h"

namespace gtforge {

namespace fs = std::filesystem;

namespace {

void PrintTrackSummary(const TrackResult& result) {
  const std::vector<FrameTrack>& frames = result.frames;
  std::map<std::string, int> rejected;
  std::vector<double> rms;
  std::vector<int> markers;
  for (const FrameTrack& f : frames) {
    if (f.accepted()) {
      rms.push_back(f.rms_px);
      markers.push_back(f.markers);
    } else {
      ++rejected[TrackVerdictName(f.verdict)];
    }
  }
  std::printf("frames %zu: accepted %zu, rejected %zu", frames.size(), rms.size(), frames.size() - rms.size());
  std::string sep = " (";
  for (const auto& [name, n] : rejected) std::printf("%s%s %d", std::exchange(sep, ", ").c_str(), name.c_str(), n);
  std::printf("%s\n", rejected.empty() ? "" : ")");
  if (result.order == "sequence")
    std::printf("order: %s; motion check judged %d frames (the others had no agreeing temporal neighbours)\n",
                result.order_why.c_str(), result.motion_judged);
  else
    std::printf("order: %s; no motion check (each frame stands alone)\n", result.order_why.c_str());
  if (!rms.empty()) {
    std::sort(rms.begin(), rms.end());
    std::sort(markers.begin(), markers.end());
    std::printf("accepted frames: markers median %d (min %d), reprojection RMS median %.3f px (max %.3f px)\n",
                markers[markers.size() / 2], markers.front(), rms[rms.size() / 2], rms.back());
  }
  if (!rejected.empty()) {
    std::printf("%-6s %-24s %-16s %7s %8s  %s\n", "frame", "image", "verdict", "markers", "rms_px", "reason");
    for (size_t i = 0; i < frames.size(); ++i) {
      const FrameTrack& f = frames[i];
      if (f.accepted()) continue;
      std::printf("%-6zu %-24s %-16s %7d %8.3f  %s\n", i, f.image.c_str(), TrackVerdictName(f.verdict), f.markers,
                  f.rms_px, f.reason.c_str());
    }
  }
}

}  // namespace

void AddArucoTrackCommand(CLI::App& aruco, int& exit_code) {
  auto* cmd = aruco.add_subcommand("track", "Camera poses against an ArUco board, per frame, with quality and a verdict.");
  cmd->footer(
      "SOURCE is a folder of images (sorted by file name) or a video file. --camera is a BOP camera.json or\n"
      "{\"K\": [9 numbers row-major], \"width\", \"height\", \"dist\": [k1, k2, p1, p2, k3]} (OpenCV distortion).\n"
      "Per frame: markers detected (cv::aruco, corner refinement --refine), missed board markers recovered\n"
      "(refineDetectedMarkers), pose from all board corners (solvePnP IPPE + Levenberg-Marquardt), RMS of the\n"
      "corner reprojection. Verdicts: accepted, or rejected as no_markers, too_few_markers (< --min-markers),\n"
      "high_rms (> --max-rms), ambiguous_pose (the two planar IPPE solutions fit about equally: the worse RMS\n"
      "within --flip-ratio of the better, more than 1 deg apart, and the board small (< 25 % of the image\n"
      "diagonal) or frontal (normal within 20 deg of the view ray): a flip is likely), pose_jump (sequences only).\n"
      "Order (--order auto): a video is a sequence; images are a sequence when at least 75 % of consecutive\n"
      "accepted pairs are within 20 deg / 200 mm of each other, else an unordered photo set. In an unordered\n"
      "set no frame is judged by its distance to others. In a sequence a frame is pose_jump only when two of its\n"
      "temporal neighbours (accepted, <= 3 frames away, up to two per side) agree with each other (<= 15 deg /\n"
      "150 mm) and it is off their motion by more than --max-jump-deg or --max-jump-mm plus half their motion.\n"
      "Images are read as stored: a JPEG's EXIF orientation is not applied (K is the sensor's); all images of\n"
      "a folder must have one size. Images larger than --detect-max-side are searched downscaled and their\n"
      "corners refined at full resolution.\n"
      "Output JSON (lengths in mm): board, camera, source, options and per frame index, image, verdict, reason,\n"
      "markers, rms_px, cam_R_b2c (9, row-major), cam_t_b2c (3) = cam_from_board. `aruco label` reads it.\n"
      "--overlays DIR writes one PNG per frame (named like the image; 000012.png for video frame 12): markers\n"
      "with ids (green), reprojected board corners (magenta), board axes x/y/z (red/green/blue), verdict.\n"
      "Example:\n"
      "  gtforge aruco track out/capture/rgb --camera out/capture/camera.json --board samples/aruco/board.json \\\n"
      "      -o out/track.json --overlays out/track_overlays\n"
      "Exit codes: 0 ok, 1 bad input (nothing is written), 2 usage error.");
  struct Args : ArucoTrackOptions {
    bool quiet = false;
  };
  auto a = std::make_shared<Args>();
  cmd->add_option("source", a->source, "folder of images or a video file")->required();
  cmd->add_option("--camera", a->camera, "intrinsics JSON (BOP camera.json or K + dist)")->required();
  cmd->add_option("--board", a->board, "board spec JSON (from `gtforge aruco board`)")->required();
  cmd->add_option("-o,--output", a->output, "track result JSON")->required();
  cmd->add_option("--refine", a->refine, "corner refinement: subpix (default), apriltag, contour, none")
      ->check(CLI::IsMember({"subpix", "apriltag", "contour", "none"}));
  cmd->add_option("--refine-window", a->track.refinement_window, "corner refinement half window in px (default 3)")
      ->check(CLI::PositiveNumber);
  cmd->add_option("--min-markers", a->track.min_markers, "reject frames with fewer board markers (default 4)")
      ->check(CLI::PositiveNumber);
  cmd->add_option("--max-rms", a->track.max_rms_px, "reject frames with a higher reprojection RMS in px (default 1.5)")
      ->check(CLI::PositiveNumber);
  cmd->add_option("--max-jump-deg", a->max_jump_deg, "pose-jump limit in degrees, 0 = off (default 10)")
      ->check(CLI::NonNegativeNumber);
  cmd->add_option("--max-jump-mm", a->max_jump_mm, "pose-jump limit of the camera centre in mm, 0 = off (default 100)")
      ->check(CLI::NonNegativeNumber);
  cmd->add_option("--order", a->order, "auto (default), sequence or unordered (no motion check)")
      ->check(CLI::IsMember({"auto", "sequence", "unordered"}));
  cmd->add_option("--flip-ratio", a->track.ambiguity_ratio,
                  "ambiguous_pose when the flipped solution's RMS is within this ratio, 0 = off (default 1.5)")
      ->check(CLI::NonNegativeNumber);
  cmd->add_option("--detect-max-side", a->track.detect_max_side,
                  "search larger images downscaled to this side, 0 = full size (default 2000)")
      ->check(CLI::NonNegativeNumber);
  cmd->add_option("--overlays", a->overlays, "folder for one overlay PNG per frame");
  cmd->add_option("-j,--threads", a->threads, "worker threads (default: all cores)")->check(CLI::PositiveNumber);
  cmd->add_flag("--overwrite", a->overwrite, "replace a track result and overlays gtforge wrote");
  cmd->add_flag("-q,--quiet", a->quiet, "no progress");
  cmd->callback([a, &exit_code] {
    ProgressBar progress("aruco track", a->quiet);
    const TrackResult result = RunArucoTrack(*a, progress);
    PrintTrackSummary(result);
    exit_code = 0;
  });
}

}  // namespace gtforge
