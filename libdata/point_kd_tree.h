// A static 3D k-d tree over a point set for exact nearest-neighbour distances (ADD-S / ADI, as
// scipy's cKDTree answers them in bop_toolkit's pose_error.adi). Median splits on the widest
// axis, leaves of up to 8 points, each node with the tight bounding box of its points; a query
// visits the nearer child first and skips a node whose box is no nearer than the best point so
// far. Starting from a hint (e.g. the previous query's nearest point, when queries come in a
// spatially coherent order such as points()) makes that bound tight from the start.
#pragma once

#include <Eigen/Core>
#include <vector>

namespace gtforge {

class PointKdTree {
 public:
  explicit PointKdTree(std::vector<Eigen::Vector3d> points);
  // Euclidean distance from `q` to the nearest point; exact whatever the hint. `hint`, when
  // given: in, an index into points() to start from (or -1); out, the index of a nearest point.
  double NearestDistance(const Eigen::Vector3d& q, int* hint = nullptr) const;
  // The nearest distance of every queries[k], k in points() order, for queries that lie near
  // their own point (queries[k] = T points()[k] for a rigid T close to the identity, as ADD-S
  // asks): exact for any queries. One tree walk per leaf's batch of queries: a node is skipped
  // when the batch's box is no nearer than the worst best distance of the batch, a leaf for a
  // query when its box is no nearer than that query's best; each starts from its own point.
  std::vector<double> NearestDistancesNearOwnPoints(const std::vector<Eigen::Vector3d>& queries) const;
  size_t size() const { return points_.size(); }
  // The points in the tree's storage order (spatially coherent), and each one's input index.
  const std::vector<Eigen::Vector3d>& points() const { return points_; }
  const std::vector<int>& input_index() const { return input_index_; }

 private:
  struct Node {
    int begin = 0, end = 0;        // points_[begin, end) below this node
    int left = -1, right = -1;     // children; -1: leaf
    Eigen::Vector3d lo, hi;        // bounding box of its points
  };
  int Build(int begin, int end);
  void Search(int node, const Eigen::Vector3d& q, double& best_sq, int& best) const;
  void SearchBatch(int node, const Eigen::Vector3d* q, int m, const Eigen::Vector3d& lo, const Eigen::Vector3d& hi,
                   double* best_sq, double& worst) const;

  std::vector<Eigen::Vector3d> points_;
  std::vector<int> input_index_;
  std::vector<Node> nodes_;
};

}  // namespace gtforge
