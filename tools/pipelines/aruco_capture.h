// The `gtforge aruco` jobs (DESIGN.md §4.2): simulate a board capture, track the camera against
// the board in every frame, and label the objects on the board as a BOP dataset.
#pragma once

#include <functional>
#include <string>
#include <vector>

#include "annotate/aruco.h"
#include "annotate/board_capture_sim.h"
#include "formats/aruco_io.h"
#include "formats/image_sequence.h"
#include "libdata/parallel.h"
#include "tools/pipelines/progress.h"

namespace gtforge {

// "dir/000012.png" for a folder frame, "video.mp4: frame 12" for a video frame (for messages).
std::string FrameWhere(const ImageSequence& sequence, int i);

// Calls fn(i, frame i) for every frame, `threads` at a time: folder frames are decoded on the
// worker threads, video frames in order on the calling thread (batches of 4 * threads).
void ForEachFrameBatch(const ImageSequence& sequence, int threads, const std::function<void(int, const Image8&)>& fn);

// Every image of a folder has the same stored size: throws naming the first file that differs
// from the first one. Returns that size and how many JPEGs carry an EXIF orientation other than 1
// (gtforge reads stored pixels, formats/image_sequence.h). A video is not scanned (0x0, 0).
struct ImageSetInfo {
  int width = 0, height = 0, exif_rotated = 0;
  std::string first_rotated;  // the first such file, for messages
};
ImageSetInfo CheckImageSet(const ImageSequence& sequence);

// aruco track: SOURCE (a folder of images or a video) + intrinsics + board spec -> a track
// result JSON (per frame cam_from_board, quality, verdict) and optional overlay PNGs.
struct ArucoTrackOptions {
    std::string source, camera, board, output, overlays, refine = "subpix", order = "auto";
    TrackOptions track;
    double max_jump_deg = 10, max_jump_mm = 100;
    int threads = DefaultThreadCount();
    bool overwrite = false;
};
TrackResult RunArucoTrack(const ArucoTrackOptions& options, ProgressReporter& progress = SilentProgress());

// aruco label: a track result + objects on the board -> a BOP scene (poses, rendered masks,
// gt_info, models, tracking.json with every frame's verdict).
struct ArucoLabelOptions {
    std::string track, objects, output, depth, split = "train_real";
    double depth_scale = 1.0, delta_mm = 15;
    int scene_id = 0;
    int threads = DefaultThreadCount();
    bool overwrite = false;
};
struct ArucoLabelSummary {
  TrackResult track;
  size_t labelled_frames = 0, objects = 0;
};
ArucoLabelSummary RunArucoLabel(const ArucoLabelOptions& options, ProgressReporter& progress = SilentProgress());

// aruco simulate: rendered frames of the board with the objects on it, depth, camera.json and the
// true poses (truth.json, a track result). Returns the capture options used.
struct ArucoSimulateOptions {
    std::string board, objects, output;
    BoardCaptureOptions sim;
    std::vector<int> occluded;
    double fx = 615;
    bool overwrite = false;
};
BoardCaptureOptions RunArucoSimulate(const ArucoSimulateOptions& options, ProgressReporter& progress = SilentProgress());

}  // namespace gtforge
