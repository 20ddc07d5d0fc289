// gtforge aruco calibrate: photos of the board -> camera intrinsics + distortion JSON for
// `aruco track --camera` (annotate/board_calibration.h).
#include <cstdio>
#include <memory>

#include "tools/cli/aruco_commands.h"
#include "tools/cli/cli.h"
#include "tools/cli/progress_bar.h"
#include "tools/pipelines/aruco_calibrate.h"

namespace gtforge {

void AddArucoCalibrateCommand(CLI::App& aruco, int& exit_code) {
  auto* cmd = aruco.add_subcommand("calibrate", "Camera intrinsics and lens distortion from photos of the board.");
  cmd->footer(
      "IMAGES is a folder of photos (or a video) of the printed board, all the same size, taken with the camera\n"
      "and zoom setting you will track with: 10-30 shots, the board filling much of the frame, tilted 20-50 deg\n"
      "in different directions, some near the image corners. Per photo the board markers are detected as in\n"
      "`aruco track`; every marker corner is a 3D-2D pair and cv::calibrateCamera (the body of OpenCV 4.6's\n"
      "calibrateCameraAruco) solves K = [fx 0 cx; 0 fy cy; 0 0 1] and distortion k1, k2, p1, p2 (k3 with --k3).\n"
      "Photos with fewer than --min-markers markers are not used. A used photo whose reprojection RMS is above\n"
      "max(--outlier-factor x the median, --outlier-floor px) is dropped (worst first) and the rest recalibrated.\n"
      "Pixels are read as stored (a JPEG's EXIF orientation is not applied), as `aruco track` reads them.\n"
      "Output: {\"K\", \"width\", \"height\", \"dist\", \"calibration\": {\"rms_px\", \"images\": [per photo: image,\n"
      "markers, rms_px, used, reason]}}, the form `aruco track --camera` reads.\n"
      "Example:\n"
      "  gtforge aruco calibrate photos/ --board samples/aruco/board.json -o camera.json\n"
      "  gtforge aruco track photos/ --camera camera.json --board samples/aruco/board.json -o track.json\n"
      "Exit codes: 0 ok, 1 bad input or too few usable photos (nothing is written), 2 usage error.");
  struct Args : ArucoCalibrateOptions {
    bool quiet = false, k3 = false;
  };
  auto a = std::make_shared<Args>();
  cmd->add_option("images", a->images, "folder of photos of the board (or a video)")->required();
  cmd->add_option("--board", a->board, "board spec JSON (from `gtforge aruco board`)")->required();
  cmd->add_option("-o,--output", a->output, "camera JSON to write")->required();
  cmd->add_option("--refine", a->refine, "corner refinement: subpix (default), apriltag, contour, none")
      ->check(CLI::IsMember({"subpix", "apriltag", "contour", "none"}));
  cmd->add_option("--refine-window", a->detect.refinement_window, "corner refinement half window in px (default 3)")
      ->check(CLI::PositiveNumber);
  cmd->add_option("--min-markers", a->calibration.min_markers, "photos with fewer board markers are not used (6)")
      ->check(CLI::PositiveNumber);
  cmd->add_option("--min-images", a->calibration.min_images, "fewest usable photos (4)")->check(CLI::PositiveNumber);
  cmd->add_option("--outlier-factor", a->calibration.outlier_factor, "outlier: RMS above this x the median (3)")
      ->check(CLI::PositiveNumber);
  cmd->add_option("--outlier-floor", a->calibration.outlier_floor_px, "... and above this many px (1.0)")
      ->check(CLI::PositiveNumber);
  cmd->add_option("--detect-max-side", a->detect.detect_max_side,
                  "search larger images downscaled to this side, 0 = full size (default 2000)")
      ->check(CLI::NonNegativeNumber);
  cmd->add_flag("--k3", a->k3, "also solve k3 (wide-angle lenses); default k3 = 0");
  cmd->add_option("-j,--threads", a->threads, "worker threads (default: all cores)")->check(CLI::PositiveNumber);
  cmd->add_flag("--overwrite", a->overwrite, "replace a camera JSON gtforge wrote");
  cmd->add_flag("-q,--quiet", a->quiet, "no progress");
  cmd->callback([a, &exit_code] {
    a->calibration.fix_k3 = !a->k3;
    ProgressBar progress("aruco calibrate", a->quiet);
    const BoardCalibration c = RunArucoCalibrate(*a, progress);
    int used = 0;
    for (const CalibrationImage& img : c.images) used += img.used;
    const PinholeCamera& p = c.camera.pinhole;
    std::printf("photos %zu: used %d, left out %zu; reprojection RMS %.3f px\n", c.images.size(), used,
                c.images.size() - used, c.rms_px);
    std::printf("fx %.2f  fy %.2f  cx %.2f  cy %.2f  (%dx%d)\n", p.fx, p.fy, p.cx, p.cy, p.width, p.height);
    std::printf("dist k1 %.5f  k2 %.5f  p1 %.5f  p2 %.5f  k3 %.5f\n", c.camera.distortion[0], c.camera.distortion[1],
                c.camera.distortion[2], c.camera.distortion[3], c.camera.distortion[4]);
    std::printf("%-24s %7s %8s %-5s %s\n", "image", "markers", "rms_px", "used", "reason");
    for (const CalibrationImage& img : c.images)
      std::printf("%-24s %7d %8.3f %-5s %s\n", img.image.c_str(), img.markers, img.rms_px, img.used ? "yes" : "no",
                  img.reason.c_str());
    std::printf("wrote %s\n", a->output.c_str());
    exit_code = 0;
  });
}

}  // namespace gtforge
