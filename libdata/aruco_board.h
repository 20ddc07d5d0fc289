// ArUco grid boards (DESIGN.md §4.2) as geometry: the board spec the `gtforge aruco` commands
// share, and the 3D marker corners in the board frame. No OpenCV here (annotate/aruco.h draws,
// detects and estimates poses); the corner layout is OpenCV 4.6 contrib's GridBoard, pinned
// against cv::aruco::GridBoard by tests/aruco_board_test.cc.
//
// Board frame (OpenCV 4.6 GridBoard): origin at the top-left corner of the top-left marker (the
// one with id first_id), x to the right along a marker row, y down the printed page, z = x × y
// pointing into the board. An object resting on the board has z < 0.
#pragma once

#include <Eigen/Core>
#include <array>
#include <string>

namespace gtforge {

struct ArucoBoardSpec {
  std::string dictionary = "DICT_4X4_50";  // an OpenCV predefined dictionary name
  int markers_x = 5;                 // markers per row
  int markers_y = 7;                 // markers per column
  double marker_length = 0.04;       // marker side [m], black border included
  double marker_separation = 0.01;   // gap between neighbouring markers [m]
  int first_id = 0;                  // id of the top-left marker; ids run row by row

  // Throws std::invalid_argument naming the first bad field (the dictionary name and its
  // capacity are checked by annotate/aruco.h, which knows OpenCV's dictionaries).
  void Check() const;
  int MarkerCount() const { return markers_x * markers_y; }
  // Extent of the marker grid [m]: markers_x * length + (markers_x - 1) * separation, ...
  double Width() const;
  double Height() const;
  // Corners of the marker in grid cell (col, row) = (index % markers_x, index / markers_x), in
  // OpenCV's order: top-left, top-right, bottom-right, bottom-left (clockwise on the page).
  std::array<Eigen::Vector3d, 4> MarkerCorners(int index) const;
  // Index of marker `id` in the grid, or -1 if the board has no such marker.
  int IndexOfId(int id) const;
};

}  // namespace gtforge
