// A static 3D k-d tree over a point set for exact nearest-neighbour distances (ADD-S / ADI, as
// scipy's cKDTree answers them in bop_toolkit's pose_error.adi). Median splits on the widest
// axis, leaves of up to 8 points; queries prune by the distance to each cell (incremental).
#pragma once

#include <Eigen/Core>
#include <vector>

namespace gtforge {

class PointKdTree {
 public:
  explicit PointKdTree(std::vector<Eigen::Vector3d> points);
  // Euclidean distance from `q` to the nearest point; the tree must not be empty.
  double NearestDistance(const Eigen::Vector3d& q) const;
  size_t size() const { return points_.size(); }

 private:
  struct Node {
    int begin = 0, end = 0;        // points_[begin, end) below this node
    int axis = -1;                 // -1: leaf
    double split = 0;              // coordinate of the median point on `axis`
    int left = -1, right = -1;     // children
  };
  int Build(int begin, int end);
  void Search(int node, const Eigen::Vector3d& q, double& best_sq, Eigen::Vector3d& off, double cell_sq) const;

  std::vector<Eigen::Vector3d> points_;
  std::vector<Node> nodes_;
};

}  // namespace gtforge
