// The boxes of one instance of a labelled point cloud (annotate/instance_boxes.h computes them,
// formats/instance_boxes_io.h writes them): axis-aligned, upright (yaw only) and oriented.
#pragma once

#include <Eigen/Core>
#include <cstddef>
#include <vector>

#include "libdata/box3d.h"
#include "libdata/upright_box.h"

namespace gtforge {

// A box with any orientation: p_world = centre + rotation * p_local, p_local in [-size/2, size/2].
// Convention: size[0] >= size[1] >= size[2]; the columns of `rotation` are the box axes in world
// coordinates in that order, each of the first two with its largest-magnitude component positive
// (the first such on a tie), the third their cross product (det +1).
struct OrientedBox {
  Eigen::Vector3d centre = Eigen::Vector3d::Zero();
  Eigen::Vector3d size = Eigen::Vector3d::Zero();
  Eigen::Matrix3d rotation = Eigen::Matrix3d::Identity();
  double Volume() const { return size.x() * size.y() * size.z(); }
};

struct InstanceBox {
  long long instance = 0;
  long long label = 0;       // the most frequent label of its points (ties: the smallest)
  size_t points = 0;
  size_t label_points = 0;   // how many of its points carry `label`
  AxisBox3 aabb;
  UprightBox upright;
  OrientedBox obb;
};

struct InstanceBoxSet {
  std::vector<InstanceBox> boxes;      // ascending instance id
  size_t ignored_points = 0;           // points of the ignored instance id
  size_t ignored_label_instances = 0;  // instances dropped for their label
  size_t small_instances = 0;          // instances dropped for min_points
  size_t mixed_label_instances = 0;    // kept instances whose points carry more than one label
};

}  // namespace gtforge
