// Yaw-only ("upright") boxes of point sets, world +z up: the minimum-area rectangle of the xy
// projection (exact: convex hull + rotating calipers, one rectangle per hull edge) and the z range
// from min/max. No file I/O.
//
// Convention (unique for every rectangle except yaw exactly at the range ends):
//   yaw in [-pi/4, pi/4): the angle from world +x to the box's local x axis, counter-clockwise
//   seen from above; size[0] = dx is the extent along the local x axis, size[1] = dy along the
//   local y axis (yaw + pi/2), size[2] = dz. So dx may be smaller than dy; an axis-aligned point
//   set gives yaw 0 and the same sizes as its axis-aligned box.
//   A point p is inside when |Rz(-yaw) (p - centre)| <= size / 2 on every axis.
#pragma once

#include <Eigen/Core>
#include <array>
#include <vector>

namespace gtforge {

struct Rectangle2 {
  Eigen::Vector2d centre = Eigen::Vector2d::Zero();
  Eigen::Vector2d size = Eigen::Vector2d::Zero();  // along the local x and y axes
  double yaw = 0;                                  // local x axis angle, in [-pi/4, pi/4)
  double Area() const { return size.x() * size.y(); }
};

struct UprightBox {
  Eigen::Vector3d centre = Eigen::Vector3d::Zero();
  Eigen::Vector3d size = Eigen::Vector3d::Zero();  // dx dy dz (see the convention above)
  double yaw = 0;
  double Volume() const { return size.x() * size.y() * size.z(); }
};

// The convex hull of `points`, counter-clockwise, without collinear points (Andrew's monotone
// chain); one point for a single distinct point, two for collinear points.
std::vector<Eigen::Vector2d> ConvexHull2(std::vector<Eigen::Vector2d> points);

// The minimum-area rectangle holding `points` (non-empty), in the convention above. Collinear
// points give a rectangle of zero width along the line; one distinct point a zero-size rectangle.
// Ties between equal areas keep the first hull edge found (from the lowest-leftmost hull point).
Rectangle2 MinAreaRectangle(const std::vector<Eigen::Vector2d>& points);

// The rectangle with local x axis at angle `angle` (any value) and sizes `size` re-expressed in
// the convention above (yaw reduced to [-pi/4, pi/4), dx/dy swapped on a quarter turn).
Rectangle2 CanonicalRectangle(const Eigen::Vector2d& centre, const Eigen::Vector2d& size, double angle);

// Upright box of `points` (non-empty): MinAreaRectangle of the xy projection, z from min/max.
UprightBox MinAreaUprightBox(const std::vector<Eigen::Vector3d>& points);

}  // namespace gtforge
