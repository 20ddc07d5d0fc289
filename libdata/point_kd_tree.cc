#include "libdata/point_kd_tree.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numeric>
#include <stdexcept>

namespace gtforge {

namespace {

constexpr int kLeafSize = 8;

double SquaredDistance(const Eigen::Vector3d& a, const Eigen::Vector3d& b) {
  const double dx = a.x() - b.x(), dy = a.y() - b.y(), dz = a.z() - b.z();
  return (dx * dx + dy * dy) + dz * dz;
}

// Squared distance from q to the box [lo, hi], summed as SquaredDistance sums: every per-axis
// gap is at most the gap to any point of the box and rounding is monotonic, so the result is
// never above the computed SquaredDistance to a point inside (pruning on it stays exact).
double BoxSquaredDistance(const Eigen::Vector3d& q, const Eigen::Vector3d& lo, const Eigen::Vector3d& hi) {
  auto gap = [&](int a) { return q[a] < lo[a] ? lo[a] - q[a] : q[a] > hi[a] ? q[a] - hi[a] : 0.0; };
  const double dx = gap(0), dy = gap(1), dz = gap(2);
  return (dx * dx + dy * dy) + dz * dz;
}

// The same for the boxes [alo, ahi] and [blo, bhi]: never above the computed SquaredDistance of
// a point of one to a point of the other.
double BoxBoxSquaredDistance(const Eigen::Vector3d& alo, const Eigen::Vector3d& ahi, const Eigen::Vector3d& blo,
                             const Eigen::Vector3d& bhi) {
  auto gap = [&](int k) { return alo[k] > bhi[k] ? alo[k] - bhi[k] : blo[k] > ahi[k] ? blo[k] - ahi[k] : 0.0; };
  const double dx = gap(0), dy = gap(1), dz = gap(2);
  return (dx * dx + dy * dy) + dz * dz;
}

}  // namespace

PointKdTree::PointKdTree(std::vector<Eigen::Vector3d> points) : points_(std::move(points)) {
  if (points_.empty()) throw std::invalid_argument("PointKdTree: no points");
  input_index_.resize(points_.size());
  std::iota(input_index_.begin(), input_index_.end(), 0);
  nodes_.reserve(2 * points_.size() / kLeafSize + 2);
  Build(0, static_cast<int>(points_.size()));
}

int PointKdTree::Build(int begin, int end) {
  const int id = static_cast<int>(nodes_.size());
  Eigen::Vector3d lo = points_[begin], hi = points_[begin];
  for (int i = begin + 1; i < end; ++i) {
    lo = lo.cwiseMin(points_[i]);
    hi = hi.cwiseMax(points_[i]);
  }
  nodes_.push_back({begin, end, -1, -1, lo, hi});
  if (end - begin <= kLeafSize) return id;
  int axis = 0;
  (hi - lo).maxCoeff(&axis);
  const int mid = begin + (end - begin) / 2;
  // Points and their input indices move together.
  std::vector<int> order(end - begin);
  std::iota(order.begin(), order.end(), begin);
  std::nth_element(order.begin(), order.begin() + (mid - begin), order.end(),
                   [&](int a, int b) { return points_[a][axis] < points_[b][axis]; });
  std::vector<Eigen::Vector3d> p(order.size());
  std::vector<int> index(order.size());
  for (size_t k = 0; k < order.size(); ++k) {
    p[k] = points_[order[k]];
    index[k] = input_index_[order[k]];
  }
  std::copy(p.begin(), p.end(), points_.begin() + begin);
  std::copy(index.begin(), index.end(), input_index_.begin() + begin);
  const int left = Build(begin, mid);
  const int right = Build(mid, end);
  nodes_[id].left = left;  // after the recursion: push_back may have moved the vector
  nodes_[id].right = right;
  return id;
}

void PointKdTree::Search(int id, const Eigen::Vector3d& q, double& best_sq, int& best) const {
  const Node& n = nodes_[id];
  if (n.left < 0) {
    for (int i = n.begin; i < n.end; ++i) {
      const double d = SquaredDistance(points_[i], q);
      if (d < best_sq) best_sq = d, best = i;
    }
    return;
  }
  const Node& l = nodes_[n.left];
  const Node& r = nodes_[n.right];
  const double dl = BoxSquaredDistance(q, l.lo, l.hi), dr = BoxSquaredDistance(q, r.lo, r.hi);
  const bool left_first = dl <= dr;
  const double d_near = left_first ? dl : dr, d_far = left_first ? dr : dl;
  if (d_near < best_sq) Search(left_first ? n.left : n.right, q, best_sq, best);
  if (d_far < best_sq) Search(left_first ? n.right : n.left, q, best_sq, best);
}

void PointKdTree::SearchBatch(int id, const Eigen::Vector3d* q, int m, const Eigen::Vector3d& lo,
                              const Eigen::Vector3d& hi, double* best_sq, double& worst) const {
  const Node& n = nodes_[id];
  if (n.left < 0) {
    worst = 0;
    for (int i = 0; i < m; ++i) {
      if (BoxSquaredDistance(q[i], n.lo, n.hi) < best_sq[i])
        for (int j = n.begin; j < n.end; ++j) best_sq[i] = std::min(best_sq[i], SquaredDistance(points_[j], q[i]));
      worst = std::max(worst, best_sq[i]);
    }
    return;
  }
  const Node& l = nodes_[n.left];
  const Node& r = nodes_[n.right];
  const double dl = BoxBoxSquaredDistance(lo, hi, l.lo, l.hi), dr = BoxBoxSquaredDistance(lo, hi, r.lo, r.hi);
  const bool left_first = dl <= dr;
  const double d_near = left_first ? dl : dr, d_far = left_first ? dr : dl;
  if (d_near < worst) SearchBatch(left_first ? n.left : n.right, q, m, lo, hi, best_sq, worst);
  if (d_far < worst) SearchBatch(left_first ? n.right : n.left, q, m, lo, hi, best_sq, worst);
}

std::vector<double> PointKdTree::NearestDistancesNearOwnPoints(const std::vector<Eigen::Vector3d>& queries) const {
  if (queries.size() != points_.size())
    throw std::invalid_argument("PointKdTree::NearestDistancesNearOwnPoints: one query per point expected");
  std::vector<double> out(points_.size());
  double best_sq[kLeafSize];
  for (const Node& leaf : nodes_) {
    if (leaf.left >= 0) continue;
    const int m = leaf.end - leaf.begin;
    const Eigen::Vector3d* q = &queries[leaf.begin];
    Eigen::Vector3d lo = q[0], hi = q[0];
    double worst = 0;
    for (int i = 0; i < m; ++i) {
      lo = lo.cwiseMin(q[i]);
      hi = hi.cwiseMax(q[i]);
      best_sq[i] = SquaredDistance(points_[leaf.begin + i], q[i]);
      worst = std::max(worst, best_sq[i]);
    }
    if (BoxBoxSquaredDistance(lo, hi, nodes_[0].lo, nodes_[0].hi) < worst) SearchBatch(0, q, m, lo, hi, best_sq, worst);
    for (int i = 0; i < m; ++i) out[leaf.begin + i] = std::sqrt(best_sq[i]);
  }
  return out;
}

double PointKdTree::NearestDistance(const Eigen::Vector3d& q, int* hint) const {
  int best = hint && *hint >= 0 ? *hint : 0;
  double best_sq = SquaredDistance(points_[best], q);
  if (BoxSquaredDistance(q, nodes_[0].lo, nodes_[0].hi) < best_sq) Search(0, q, best_sq, best);
  if (hint) *hint = best;
  return std::sqrt(best_sq);
}

}  // namespace gtforge
