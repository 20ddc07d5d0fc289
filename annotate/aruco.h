// ArUco boards with OpenCV 4.6 contrib (DESIGN.md §4.2): dictionaries by name, printable board
// images, per-frame board detection and camera pose, overlays, undistortion. OpenCV stays out of
// this header; images are libdata Image8 (1 or 3 channels, RGB).
//
// Poses come from 3D-2D pairs of every detected board corner and cv::solvePnP (IPPE for the
// planar start, then Levenberg-Marquardt on all corners), which works on OpenCV 4.6 and on the
// >= 4.7 objdetect API alike; the corner layout is libdata/aruco_board.h's.
#pragma once

#include <Eigen/Core>
#include <array>
#include <memory>
#include <string>
#include <vector>

#include "libdata/aruco_board.h"
#include "libdata/board_track.h"
#include "libdata/image.h"

namespace gtforge {

// OpenCV's own worker threads (cv::setNumThreads). gtforge runs frames in parallel itself, so the
// commands set 1 to keep --threads the whole story.
void SetOpenCvThreads(int threads);

// OpenCV's predefined dictionary names ("DICT_4X4_50", ..., "DICT_APRILTAG_36h11").
std::vector<std::string> ArucoDictionaryNames();
// Number of markers in a dictionary; throws std::invalid_argument listing the names when unknown.
int ArucoDictionarySize(const std::string& name);
// ArucoBoardSpec::Check plus: the dictionary exists and holds ids first_id .. first_id + count - 1.
void CheckBoard(const ArucoBoardSpec& board);

// The printable board: the marker grid at `px_per_metre` with a white margin of `margin_px` on
// every side (cv::aruco::GridBoard::draw). Marker corners land at pixel edges
// margin_px + corner * px_per_metre when board lengths are whole pixels at this scale.
Image8 DrawBoard(const ArucoBoardSpec& board, double px_per_metre, int margin_px);

enum class CornerRefinement { kNone, kSubpix, kContour, kApriltag };
CornerRefinement CornerRefinementFromName(const std::string& name);  // none|subpix|contour|apriltag

struct TrackOptions {
  CornerRefinement refinement = CornerRefinement::kSubpix;
  int refinement_window = 3;  // half window [px]; OpenCV's 5 can snap small tilted corners (§4.9)
  bool refine_detected = true;  // cv::aruco::refineDetectedMarkers: recover missed board markers
  int min_markers = 4;          // fewer board markers: rejected
  double max_rms_px = 1.5;      // higher corner reprojection RMS: rejected
  // Planar flips (verdict ambiguous_pose): the two IPPE solutions, each refined by
  // Levenberg-Marquardt, are compared. A frame is ambiguous when the worse one's RMS is at most
  // ambiguity_ratio times the better one's, the two differ by more than ambiguity_min_deg of
  // rotation, and the board is small (its detected corners span less than
  // ambiguity_small_fraction of the image diagonal) or frontal (its normal within
  // ambiguity_frontal_deg of the ray to its centre). ambiguity_ratio <= 1 turns the check off.
  double ambiguity_ratio = 1.5;
  double ambiguity_min_deg = 1;
  double ambiguity_small_fraction = 0.25;
  double ambiguity_frontal_deg = 20;
  // Images whose larger side exceeds this are searched for markers on a copy downscaled to it
  // (INTER_AREA) and the corners refined at full resolution (cornerSubPix); 0 = always full size.
  int detect_max_side = 2000;
  void Check() const;           // throws std::invalid_argument naming the option
};

struct MarkerDetection {
  int id = 0;
  std::array<Eigen::Vector2d, 4> corners;  // image pixels, OpenCV corner order
};

struct BoardDetection {
  std::vector<MarkerDetection> markers;  // board markers only (ids of other boards are dropped)
  FrameTrack track;                       // pose, quality and the per-frame verdict
  double flip_rms_px = 0;                 // RMS of the other planar solution (0: none)
  double flip_deg = 0;                    // its rotation away from the chosen pose
  double detect_scale = 1;                // < 1: markers were found on a downscaled copy
};

// Detects one board in frames of one camera. Thread-safe: Track may run on many threads at once.
class BoardTracker {
 public:
  BoardTracker(const ArucoBoardSpec& board, const CaptureCamera& camera, const TrackOptions& options);
  // Without intrinsics (camera calibration): Detect only, refineDetectedMarkers by homography.
  BoardTracker(const ArucoBoardSpec& board, const TrackOptions& options);
  ~BoardTracker();
  BoardDetection Track(const Image8& image) const;
  // The board's markers in the image (ids of other boards dropped): detection (on a downscaled
  // copy for large images, TrackOptions::detect_max_side), corner refinement, recovery of missed
  // markers. `detect_scale` gets the scale of the searched copy (1 = full size).
  std::vector<MarkerDetection> Detect(const Image8& image, double* detect_scale = nullptr) const;
  // Marker detection alone (cv::aruco::detectMarkers with the same parameters): the bench's floor.
  int DetectOnly(const Image8& image) const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

// A picture of one frame's tracking: detected markers with ids, the board axes (x red, y green,
// z blue, one marker long), every board corner reprojected from the pose (small circles), and a
// line of text with the verdict, markers used and RMS. RGB out.
Image8 DrawTrackOverlay(const Image8& image, const BoardDetection& detection, const ArucoBoardSpec& board,
                        const CaptureCamera& camera);

// The image as the distortion-free pinhole `camera.pinhole` would see it (cv::undistort with the
// same K): bilinear for colour, nearest for depth so no depth values are invented.
Image8 UndistortColor(const Image8& image, const CaptureCamera& camera);
Image16 UndistortDepth(const Image16& depth, const CaptureCamera& camera);

}  // namespace gtforge
