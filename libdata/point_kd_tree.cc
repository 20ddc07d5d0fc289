#include "libdata/point_kd_tree.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>

namespace gtforge {

namespace {
constexpr int kLeafSize = 8;
}  // namespace

PointKdTree::PointKdTree(std::vector<Eigen::Vector3d> points) : points_(std::move(points)) {
  if (points_.empty()) throw std::invalid_argument("PointKdTree: no points");
  nodes_.reserve(2 * points_.size() / kLeafSize + 2);
  Build(0, static_cast<int>(points_.size()));
}

int PointKdTree::Build(int begin, int end) {
  const int id = static_cast<int>(nodes_.size());
  nodes_.push_back({begin, end});
  if (end - begin <= kLeafSize) return id;
  Eigen::Vector3d lo = points_[begin], hi = points_[begin];
  for (int i = begin + 1; i < end; ++i) {
    lo = lo.cwiseMin(points_[i]);
    hi = hi.cwiseMax(points_[i]);
  }
  int axis = 0;
  (hi - lo).maxCoeff(&axis);
  const int mid = begin + (end - begin) / 2;
  std::nth_element(points_.begin() + begin, points_.begin() + mid, points_.begin() + end,
                   [axis](const Eigen::Vector3d& a, const Eigen::Vector3d& b) { return a[axis] < b[axis]; });
  const double split = points_[mid][axis];  // before the recursion reorders the halves
  const int left = Build(begin, mid);
  const int right = Build(mid, end);
  Node& n = nodes_[id];  // after the recursion: push_back may have moved the vector
  n.axis = axis;
  n.split = split;
  n.left = left;
  n.right = right;
  return id;
}

// `off` holds, per axis, how far q lies outside the current node's cell along that axis (as
// far as the splits above have cut it) and `cell_sq` their sum of squares: a lower bound on the
// squared distance to any point of the cell (Arya & Mount's incremental distance, as nanoflann).
void PointKdTree::Search(int id, const Eigen::Vector3d& q, double& best_sq, Eigen::Vector3d& off, double cell_sq) const {
  const Node& n = nodes_[id];
  if (n.axis < 0) {
    for (int i = n.begin; i < n.end; ++i) best_sq = std::min(best_sq, (points_[i] - q).squaredNorm());
    return;
  }
  // Left holds coordinates <= split, right >= split (the median itself is on the right).
  const double d = q[n.axis] - n.split;
  const int near = d < 0 ? n.left : n.right, far = d < 0 ? n.right : n.left;
  Search(near, q, best_sq, off, cell_sq);
  const double old = off[n.axis];
  const double far_sq = cell_sq - old * old + d * d;
  if (far_sq <= best_sq) {
    off[n.axis] = d;
    Search(far, q, best_sq, off, far_sq);
    off[n.axis] = old;
  }
}

double PointKdTree::NearestDistance(const Eigen::Vector3d& q) const {
  double best_sq = std::numeric_limits<double>::infinity();
  Eigen::Vector3d off = Eigen::Vector3d::Zero();
  Search(0, q, best_sq, off, 0.0);
  return std::sqrt(best_sq);
}

}  // namespace gtforge
