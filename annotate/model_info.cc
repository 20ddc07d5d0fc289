#include "annotate/model_info.h"

#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/Surface_mesh.h>
#include <CGAL/convex_hull_3.h>

#include <cmath>
#include <stdexcept>

namespace gtforge {
namespace {

using Kernel = CGAL::Exact_predicates_inexact_constructions_kernel;
using Point = Kernel::Point_3;

double FarthestPair(const std::vector<Eigen::Vector3d>& p) {
  double best = 0;
  for (size_t i = 0; i < p.size(); ++i)
    for (size_t j = i + 1; j < p.size(); ++j) best = std::max(best, (p[i] - p[j]).squaredNorm());
  return std::sqrt(best);
}

// Farthest pair of collinear points: the farthest point from any point is an end of the
// segment, and the farthest point from that end is the other end.
double CollinearDiameter(const std::vector<Eigen::Vector3d>& p) {
  auto farthest = [&](const Eigen::Vector3d& from) {
    size_t best = 0;
    for (size_t i = 1; i < p.size(); ++i)
      if ((p[i] - from).squaredNorm() > (p[best] - from).squaredNorm()) best = i;
    return p[best];
  };
  const Eigen::Vector3d a = farthest(p[0]);
  return (farthest(a) - a).norm();
}

// Hull vertices of `points`; empty when the hull is degenerate (collinear points: CGAL then
// returns a face-less segment whose ends are not always the extremes).
std::vector<Eigen::Vector3d> HullVertices(const std::vector<Point>& points) {
  std::vector<Eigen::Vector3d> out;
  CGAL::Surface_mesh<Point> hull;
  try {
    CGAL::convex_hull_3(points.begin(), points.end(), hull);
  } catch (const std::exception&) {  // CGAL precondition failures on degenerate input
    return out;
  }
  if (hull.number_of_faces() == 0) return out;
  for (const auto v : hull.vertices()) {
    const Point& q = hull.point(v);
    out.emplace_back(q.x(), q.y(), q.z());
  }
  return out;
}

}  // namespace

double Diameter(const std::vector<Eigen::Vector3f>& points) {
  if (points.size() < 2) return 0;
  std::vector<Point> pts;
  pts.reserve(points.size());
  for (const auto& v : points) pts.emplace_back(v.x(), v.y(), v.z());
  if (points.size() <= 3) {
    std::vector<Eigen::Vector3d> all;
    for (const auto& v : points) all.push_back(v.cast<double>());
    return FarthestPair(all);
  }
  const std::vector<Eigen::Vector3d> hull = HullVertices(pts);
  if (!hull.empty()) return FarthestPair(hull);
  std::vector<Eigen::Vector3d> all;  // collinear (or identical) points
  for (const auto& v : points) all.push_back(v.cast<double>());
  return CollinearDiameter(all);
}

ModelInfo ComputeModelInfo(const TriangleMesh& mesh) {
  if (mesh.vertices.empty()) throw std::invalid_argument((mesh.name.empty() ? "mesh" : mesh.name) + ": no vertices");
  ModelInfo info;
  const Eigen::Vector3d lo = mesh.Min().cast<double>(), hi = mesh.Max().cast<double>();
  info.min = lo;
  info.size = hi - lo;
  info.diameter = Diameter(mesh.vertices);
  return info;
}

Eigen::Vector3f BoundingBoxCentre(const TriangleMesh& mesh) {
  return ((mesh.Min().cast<double>() + mesh.Max().cast<double>()) / 2).cast<float>();
}

Rigid3 CentringOffset(const TriangleMesh& mesh) {
  return Rigid3(Eigen::Matrix3d::Identity(), BoundingBoxCentre(mesh).cast<double>());
}

TriangleMesh Centred(const TriangleMesh& mesh) {
  TriangleMesh out = mesh;
  out.Translate(-BoundingBoxCentre(mesh));
  return out;
}

}  // namespace gtforge
