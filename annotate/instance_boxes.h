// Per-instance boxes of a labelled point cloud (DESIGN.md §4.3): for every instance id, the
// axis-aligned box (VoteNet protocol: centre and size of the min/max), the upright box
// (libdata/upright_box.h) and an oriented box (CGAL's oriented_bounding_box). No file I/O.
#pragma once

#include <Eigen/Core>
#include <cstdint>
#include <optional>
#include <vector>

#include "libdata/instance_box.h"

namespace gtforge {

// Centre and size of the min/max of `points` (non-empty).
AxisBox3 MinMaxBox(const std::vector<Eigen::Vector3d>& points);

// The box tightest around `points` in the frame whose axes are the columns of `axes` (a
// rotation), in the OrientedBox convention.
OrientedBox FitOrientedBox(const std::vector<Eigen::Vector3d>& points, const Eigen::Matrix3d& axes);

// The smaller-volume of (a) CGAL::oriented_bounding_box's orientation (a seeded, deterministic
// optimisation over rotations; it needs 4 or more points and is not guaranteed optimal) and (b) the
// upright box `upright` of the same points. The box is refitted to the points in that orientation,
// so it holds every point, and its volume is never larger than the upright (hence the
// axis-aligned) box's.
OrientedBox MinVolumeOrientedBox(const std::vector<Eigen::Vector3d>& points, const UprightBox& upright);

struct InstanceBoxOptions {
  std::optional<long long> ignore_instance = 0;  // this instance id is no object (unannotated)
  std::optional<long long> ignore_label = 0;     // instances with this label are dropped
  size_t min_points = 1;                         // instances with fewer points are dropped
  int threads = 1;
};

// instance and label: one per point. Results do not depend on options.threads.
InstanceBoxSet ComputeInstanceBoxes(const std::vector<Eigen::Vector3d>& points, const std::vector<long long>& instance,
                                    const std::vector<long long>& label, const InstanceBoxOptions& options);

}  // namespace gtforge
