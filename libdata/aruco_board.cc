#include "libdata/aruco_board.h"

#include <cmath>
#include <stdexcept>

namespace gtforge {

void ArucoBoardSpec::Check() const {
  if (markers_x < 1 || markers_y < 1)
    throw std::invalid_argument("board: markers_x and markers_y must be >= 1");
  if (!(marker_length > 0) || !std::isfinite(marker_length))
    throw std::invalid_argument("board: marker_length must be a positive number of metres");
  if (!(marker_separation >= 0) || !std::isfinite(marker_separation))
    throw std::invalid_argument("board: marker_separation must be >= 0 metres");
  if (first_id < 0) throw std::invalid_argument("board: first_id must be >= 0");
}

double ArucoBoardSpec::Width() const {
  return markers_x * marker_length + (markers_x - 1) * marker_separation;
}

double ArucoBoardSpec::Height() const {
  return markers_y * marker_length + (markers_y - 1) * marker_separation;
}

std::array<Eigen::Vector3d, 4> ArucoBoardSpec::MarkerCorners(int index) const {
  const double pitch = marker_length + marker_separation;
  const Eigen::Vector3d top_left((index % markers_x) * pitch, (index / markers_x) * pitch, 0);
  return {top_left, top_left + Eigen::Vector3d(marker_length, 0, 0),
          top_left + Eigen::Vector3d(marker_length, marker_length, 0),
          top_left + Eigen::Vector3d(0, marker_length, 0)};
}

int ArucoBoardSpec::IndexOfId(int id) const {
  const int index = id - first_id;
  return (index >= 0 && index < MarkerCount()) ? index : -1;
}

}  // namespace gtforge
