// Still photos of a printed ArUco board taken from independent viewpoints (issue 12): the board
// image warped by the exact plane-to-image homography of each pose (through an OpenCV lens
// distortion model when the camera has one), supersampled, blurred and noisy. Much cheaper than
// the ray-traced capture (annotate/board_capture_sim.h): no objects, only the board, so tests
// and `gtforge bench aruco` can make unordered photo sets, calibration shots and 4000x3000
// photos in milliseconds per view.
//
// Conventions as everywhere: board frame of libdata/aruco_board.h (z into the board, the printed
// face seen from z < 0), OpenCV pixel centres at integer coordinates.
#pragma once

#include <cstdint>
#include <vector>

#include "libdata/aruco_board.h"
#include "libdata/board_track.h"
#include "libdata/image.h"
#include "libdata/rigid3.h"

namespace gtforge {

struct BoardPhotoOptions {
  ArucoBoardSpec board;
  CaptureCamera camera;        // size, K and distortion of the simulated photos
  double px_per_metre = 4000;  // board texture resolution
  int margin_px = 80;          // white border of the print at that resolution
  int supersample = 2;         // samples per pixel side before INTER_AREA downscaling
  double blur_sigma_px = 0.6;  // Gaussian optical blur
  double noise_sigma = 2.0;    // Gaussian sensor noise, 8-bit grey levels
  uint8_t background = 90;     // what lies around the board
};

// A random view: camera at distance [min_distance, max_distance] from a point near the board's
// centre (offset up to offset_fraction of the board's size), the viewing ray tilted
// [0, max_tilt_deg] from the board normal at any azimuth, any roll about the optical axis.
struct RandomViewOptions {
  double min_distance = 0.4, max_distance = 0.8;
  double max_tilt_deg = 50;
  double offset_fraction = 0.1;
};
Rigid3 RandomBoardView(const ArucoBoardSpec& board, const RandomViewOptions& options, uint64_t seed, int index);

// What a frame shows besides the board.
enum class PhotoDefect {
  kNone,
  kOccluder,  // a dark card hides all but a window of 15 % of the image's width and height
};

class BoardPhotoSimulator {
 public:
  explicit BoardPhotoSimulator(const BoardPhotoOptions& options);
  // Grey (1 channel) photo of the board seen from cam_from_board; `seed` and `index` seed the noise.
  Image8 Render(const Rigid3& cam_from_board, PhotoDefect defect, uint64_t seed, int index) const;

 private:
  BoardPhotoOptions options_;
  Image8 texture_;
  std::vector<float> rays_;  // distorted cameras: undistorted normalized (x, y) per supersampled pixel
};

}  // namespace gtforge
