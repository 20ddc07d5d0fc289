// Camera intrinsics and lens distortion from photos of an ArUco GridBoard: every detected board
// marker corner is a 3D-2D pair (libdata/aruco_board.h's layout) and cv::calibrateCamera solves
// for K, distortion and one pose per photo, as cv::aruco::calibrateCameraAruco does in OpenCV 4.6
// (it is that function's body: board object points + calibrateCamera; this form also runs on the
// >= 4.7 API). Outlier photos are dropped one at a time and the rest recalibrated.
#pragma once

#include <vector>

#include "annotate/aruco.h"
#include "libdata/board_track.h"

namespace gtforge {

struct BoardCalibrationOptions {
  int min_markers = 6;          // photos with fewer board markers are not used
  int min_images = 4;           // fewer usable photos: an error
  bool fix_k3 = true;           // k1, k2, p1, p2 (k3 = 0), the usual model for non-fisheye lenses
  // A used photo is an outlier when its RMS exceeds max(outlier_factor * median RMS of the used
  // photos, outlier_floor_px); the worst is dropped, the rest recalibrated, until none is.
  double outlier_factor = 3;
  double outlier_floor_px = 1.0;
  void Check() const;  // throws std::invalid_argument naming the option
};

struct BoardCalibration {
  CaptureCamera camera;                  // K and (k1, k2, p1, p2, k3)
  double rms_px = 0;                     // over the corners of the used photos
  std::vector<CalibrationImage> images;  // per photo, in input order (image names left empty)
};

// `views[i]` are the board markers found in photo i (BoardTracker::Detect), all photos
// width x height. Throws std::runtime_error when fewer than min_images photos are usable.
BoardCalibration CalibrateFromBoard(const ArucoBoardSpec& board, const std::vector<std::vector<MarkerDetection>>& views,
                                    int width, int height, const BoardCalibrationOptions& options);

}  // namespace gtforge
