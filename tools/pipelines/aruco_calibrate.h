// The `gtforge aruco calibrate` job: photos of the board -> camera intrinsics and distortion in the
// camera JSON form `aruco track --camera` reads (annotate/board_calibration.h).
#pragma once

#include <string>

#include "annotate/board_calibration.h"
#include "libdata/parallel.h"
#include "tools/pipelines/progress.h"

namespace gtforge {

struct ArucoCalibrateOptions {
  std::string images, board, output, refine = "subpix";
  TrackOptions detect;
  BoardCalibrationOptions calibration;
  int threads = DefaultThreadCount();
  bool overwrite = false;
};

// Detects the board in every photo (one size for all, first odd file named), calibrates, writes
// the camera JSON through the output policy (StagedFile). Returns the calibration with image names.
BoardCalibration RunArucoCalibrate(const ArucoCalibrateOptions& options, ProgressReporter& progress = SilentProgress());

}  // namespace gtforge
