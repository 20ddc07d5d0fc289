// A synthetic ArUco-board capture (the set-up of the ArUco-board paper, Liu et al. 2022, rendered): the printed board as a textured
// plane, objects resting on it, a camera orbiting the static scene, sensor blur and noise. The
// ground truth of every frame is known, so `aruco track` and `aruco label` can be checked in a
// closed loop (tests/aruco_closed_loop_test.cc) and benchmarked (`gtforge bench aruco`).
//
// World = the board frame (libdata/aruco_board.h: z into the board, objects at z < 0).
#pragma once

#include <vector>

#include "libdata/aruco_board.h"
#include "libdata/camera.h"
#include "libdata/image.h"
#include "libdata/mesh.h"
#include "libdata/rigid3.h"
#include "render/ray_scene.h"

namespace gtforge {

struct BoardCaptureOptions {
  ArucoBoardSpec board;
  double px_per_metre = 2500;  // board texture resolution (a 40 mm marker = 100 px)
  int margin_px = 50;          // white border of the printed board
  PinholeCamera camera = {615, 615, 319.5, 239.5, 640, 480};
  int frames = 36;
  double min_distance = 0.4, max_distance = 0.8;      // camera to board centre [m]
  double min_elevation_deg = 45, max_elevation_deg = 75;  // above the board plane
  std::vector<int> occluded_frames;  // frames where a near occluder hides most of the board
  int supersample = 3;         // RGB samples per pixel side (anti-aliasing of the print)
  double blur_sigma_px = 0.6;  // Gaussian optical blur
  double noise_sigma = 2.0;    // Gaussian sensor noise, 8-bit grey levels
  uint64_t seed = 0;
  int threads = 1;
};

struct BoardCaptureObject {
  TriangleMesh mesh;        // model frame as loaded
  Rigid3 board_from_model;  // where it rests
};

struct BoardCaptureFrame {
  Image8 rgb;             // blurred and noisy
  ImageF depth;           // exact camera z [m], 0 = nothing hit
  Rigid3 cam_from_board;  // the truth
  bool occluded = false;
};

class BoardCaptureSimulator {
 public:
  BoardCaptureSimulator(const BoardCaptureOptions& options, std::vector<BoardCaptureObject> objects);
  int frame_count() const { return options_.frames; }
  // cam_from_board of frame i: azimuth evenly around the board centre, distance and elevation
  // swept through their ranges, looking at the board centre with a seeded wobble of <= 1 degree.
  Rigid3 CameraPose(int frame) const;
  BoardCaptureFrame Render(int frame) const;

 private:
  BoardCaptureOptions options_;
  std::vector<BoardCaptureObject> objects_;
  MeshLibrary library_;  // objects, the board plane, the occluder
};

}  // namespace gtforge
