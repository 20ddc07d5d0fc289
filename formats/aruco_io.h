// Files of the `gtforge aruco` commands (README "gtforge aruco"), all JSON, lengths in mm as in
// BOP (metres in memory):
//   board spec    {"dictionary", "markers_x", "markers_y", "marker_length_mm",
//                  "marker_separation_mm", "first_id"[, "print": {...written by `aruco board`}]}
//   camera        BOP camera.json ({fx, fy, cx, cy, width, height[, depth_scale]}) or
//                 {"K": [9 row-major], "width", "height"[, "dist": [k1, k2, p1, p2[, k3...]]]}
//   calibrated camera  the K form above plus an informational "calibration": {"rms_px", "board",
//                  "source", "images": [{"image", "markers", "rms_px", "used", "reason"}]}
//   track result  {"board", "camera", "source": {"kind": "folder"|"video", "path"}, "options",
//                  ["order": {"kind": "sequence"|"unordered", "why", "motion_judged"},]
//                  "frames": [{"index", "image", "verdict", "reason", "markers", "rms_px",
//                              "cam_R_b2c": [9], "cam_t_b2c": [3 mm]}]}
//   objects       {"objects": [{"obj_id", "model", "scale", then either "board_R_m2b" + "board_t_m2b"
//                  (board_from_model) or "frame" + "cam_R_m2c" + "cam_t_m2c" (cam_from_model in
//                  that frame of the track result)}]}
// Readers throw std::runtime_error naming the file, the key path and what was expected.
#pragma once

#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include "libdata/aruco_board.h"
#include "libdata/board_track.h"
#include "libdata/rigid3.h"

namespace gtforge {

// Print details `aruco board` adds to the spec; informational, ignored by the readers.
struct BoardPrintInfo {
  std::string image;   // the PNG's file name
  double dpi = 0;
  int margin_px = 0, width_px = 0, height_px = 0;
};

void WriteBoardSpec(const std::filesystem::path& path, const ArucoBoardSpec& board,
                    const std::optional<BoardPrintInfo>& print = std::nullopt);
ArucoBoardSpec ReadBoardSpec(const std::filesystem::path& path);

// Either camera form above; the file's depth_scale (BOP form) is returned when present.
CaptureCamera ReadCaptureCamera(const std::filesystem::path& path, double* depth_scale = nullptr);

// What `aruco calibrate` writes: the camera in the K form (ReadCaptureCamera reads it back; the
// calibration block is ignored there) and how it was found.
struct CameraCalibrationReport {
  double rms_px = 0;
  std::string board, source;             // the board spec and photos it came from
  std::vector<CalibrationImage> images;
};
void WriteCalibratedCamera(const std::filesystem::path& path, const CaptureCamera& camera,
                           const CameraCalibrationReport& report);

struct TrackSource {
  std::string kind = "folder";  // "folder" (image files, sorted by name) or "video"
  std::filesystem::path path;
};

struct TrackResult {
  ArucoBoardSpec board;
  CaptureCamera camera;
  TrackSource source;
  std::string options;               // the track options as given, for the record
  std::string order;                 // "sequence" or "unordered" (empty: not recorded)
  std::string order_why;             // how it was decided
  int motion_judged = 0;             // frames the sequence motion check could judge
  std::vector<FrameTrack> frames;    // frames[i] is frame i of the source
};

void WriteTrackResult(const std::filesystem::path& path, const TrackResult& result);
TrackResult ReadTrackResult(const std::filesystem::path& path);

struct BoardObjectSpec {
  int obj_id = 0;
  std::filesystem::path model;  // resolved against the objects file's folder
  double scale = 1.0;           // model file units -> metres
  std::optional<Rigid3> board_from_model;
  int frame = -1;               // with cam_from_model: the frame where it was annotated
  Rigid3 cam_from_model;
};
std::vector<BoardObjectSpec> ReadBoardObjects(const std::filesystem::path& path);

}  // namespace gtforge
