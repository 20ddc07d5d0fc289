#include "annotate/instance_boxes.h"

#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/optimal_bounding_box.h>

#include <Eigen/Eigenvalues>
#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <map>
#include <stdexcept>

#include "libdata/parallel.h"

namespace gtforge {

namespace {

using Kernel = CGAL::Exact_predicates_inexact_constructions_kernel;

// Makes `b` follow the OrientedBox convention (size order, column signs, det +1).
OrientedBox Canonical(OrientedBox b) {
  int order[3] = {0, 1, 2};
  std::stable_sort(order, order + 3, [&](int a, int c) { return b.size[a] > b.size[c]; });
  OrientedBox out;
  out.centre = b.centre;
  for (int k = 0; k < 3; ++k) {
    out.size[k] = b.size[order[k]];
    out.rotation.col(k) = b.rotation.col(order[k]);
  }
  for (int k = 0; k < 2; ++k) {
    Eigen::Index big = 0;
    out.rotation.col(k).cwiseAbs().maxCoeff(&big);
    if (out.rotation(big, k) < 0) out.rotation.col(k) *= -1;
  }
  out.rotation.col(2) = out.rotation.col(0).cross(out.rotation.col(1));
  return out;
}

}  // namespace

AxisBox3 MinMaxBox(const std::vector<Eigen::Vector3d>& points) {
  if (points.empty()) throw std::invalid_argument("MinMaxBox: no points");
  Eigen::Vector3d mn = points[0], mx = points[0];
  for (const Eigen::Vector3d& p : points) {
    mn = mn.cwiseMin(p);
    mx = mx.cwiseMax(p);
  }
  AxisBox3 b;
  for (int k = 0; k < 3; ++k) {
    b.centre[k] = (mn[k] + mx[k]) / 2;
    b.size[k] = mx[k] - mn[k];
  }
  return b;
}

OrientedBox FitOrientedBox(const std::vector<Eigen::Vector3d>& points, const Eigen::Matrix3d& axes) {
  if (points.empty()) throw std::invalid_argument("FitOrientedBox: no points");
  const Eigen::Matrix3d to_local = axes.transpose();
  Eigen::Vector3d mn = to_local * points[0], mx = mn;
  for (const Eigen::Vector3d& p : points) {
    const Eigen::Vector3d q = to_local * p;
    mn = mn.cwiseMin(q);
    mx = mx.cwiseMax(q);
  }
  OrientedBox b;
  b.centre = axes * ((mn + mx) / 2);
  b.size = mx - mn;
  b.rotation = axes;
  return Canonical(b);
}

namespace {

// Whether the points leave a line: CGAL's optimal box needs a convex hull of at least 3 points
// (its precondition; a release build does not check it), so all-collinear or coincident points
// keep the upright box.
bool LeavesALine(const std::vector<Eigen::Vector3d>& points) {
  Eigen::Vector3d mean = Eigen::Vector3d::Zero();
  for (const Eigen::Vector3d& p : points) mean += p;
  mean /= static_cast<double>(points.size());
  Eigen::Matrix3d scatter = Eigen::Matrix3d::Zero();
  for (const Eigen::Vector3d& p : points) scatter += (p - mean) * (p - mean).transpose();
  const Eigen::Vector3d ev = Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d>(scatter, Eigen::EigenvaluesOnly).eigenvalues();
  return ev[2] > 0 && ev[1] > 1e-12 * ev[2];  // ascending: the two largest spreads both non-zero
}

}  // namespace

OrientedBox MinVolumeOrientedBox(const std::vector<Eigen::Vector3d>& points, const UprightBox& upright) {
  const Eigen::Matrix3d yaw_axes = Eigen::AngleAxisd(upright.yaw, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  OrientedBox best = FitOrientedBox(points, yaw_axes);
  if (points.size() < 4 || !LeavesALine(points)) return best;  // CGAL refuses fewer than 4 points, or a line
  std::vector<Kernel::Point_3> pts;
  pts.reserve(points.size());
  for (const Eigen::Vector3d& p : points) pts.emplace_back(p.x(), p.y(), p.z());
  Kernel::Aff_transformation_3 local_from_world;
  CGAL::oriented_bounding_box(pts, local_from_world, CGAL::parameters::random_seed(0).use_convex_hull(true));
  Eigen::Matrix3d m;
  for (int r = 0; r < 3; ++r)
    for (int c = 0; c < 3; ++c) m(r, c) = CGAL::to_double(local_from_world.m(r, c));
  Eigen::Matrix3d axes = m.transpose();  // columns: the box axes in world coordinates
  if (!axes.allFinite() || (axes.transpose() * axes - Eigen::Matrix3d::Identity()).cwiseAbs().maxCoeff() > 1e-6)
    return best;  // no usable rotation (degenerate input): the upright box it is
  if (axes.determinant() < 0) axes.col(2) *= -1;
  const OrientedBox cgal = FitOrientedBox(points, axes);
  return cgal.Volume() < best.Volume() ? cgal : best;
}

InstanceBoxSet ComputeInstanceBoxes(const std::vector<Eigen::Vector3d>& points, const std::vector<long long>& instance,
                                    const std::vector<long long>& label, const InstanceBoxOptions& o) {
  if (instance.size() != points.size() || label.size() != points.size())
    throw std::invalid_argument("ComputeInstanceBoxes: instance and label need one entry per point");
  InstanceBoxSet set;
  std::map<long long, std::vector<size_t>> members;
  for (size_t i = 0; i < points.size(); ++i) {
    if (o.ignore_instance && instance[i] == *o.ignore_instance) {
      ++set.ignored_points;
      continue;
    }
    members[instance[i]].push_back(i);
  }
  struct Job {
    long long instance, label;
    size_t label_points;
    bool mixed;
    const std::vector<size_t>* idx;
  };
  std::vector<Job> jobs;
  for (const auto& [id, idx] : members) {
    std::map<long long, size_t> counts;
    for (size_t i : idx) ++counts[label[i]];
    auto top = counts.begin();  // ascending labels: the first maximum is the smallest label
    for (auto it = counts.begin(); it != counts.end(); ++it)
      if (it->second > top->second) top = it;
    if (o.ignore_label && top->first == *o.ignore_label) {
      ++set.ignored_label_instances;
      continue;
    }
    if (idx.size() < o.min_points) {
      ++set.small_instances;
      continue;
    }
    jobs.push_back({id, top->first, top->second, counts.size() > 1, &idx});
  }
  set.boxes.resize(jobs.size());
  ParallelFor(static_cast<int>(jobs.size()), o.threads, [&](int j) {
    const Job& job = jobs[j];
    std::vector<Eigen::Vector3d> pts;
    pts.reserve(job.idx->size());
    for (size_t i : *job.idx) pts.push_back(points[i]);
    InstanceBox& b = set.boxes[j];
    b.instance = job.instance;
    b.label = job.label;
    b.points = pts.size();
    b.label_points = job.label_points;
    b.aabb = MinMaxBox(pts);
    b.upright = MinAreaUprightBox(pts);
    b.obb = MinVolumeOrientedBox(pts, b.upright);
  });
  for (const Job& job : jobs) set.mixed_label_instances += job.mixed;
  return set;
}

}  // namespace gtforge
