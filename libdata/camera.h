// Distortion-free pinhole camera, OpenCV convention: pixel (u, v) = (0, 0) is the centre of the
// top-left pixel, so a pixel centre sits at integer coordinates.
#pragma once

#include <Eigen/Core>
#include <cmath>
#include <stdexcept>
#include <string>

namespace gtforge {

struct PinholeCamera {
  double fx = 0, fy = 0;  // focal lengths [px]
  double cx = 0, cy = 0;  // principal point [px]
  int width = 0, height = 0;  // image size [px]

  // Throws std::invalid_argument naming the first bad field.
  void Check() const {
    if (!(fx > 0) || !(fy > 0)) throw std::invalid_argument("camera: fx and fy must be > 0");
    if (width <= 0 || height <= 0) throw std::invalid_argument("camera: width and height must be > 0");
    if (!std::isfinite(cx) || !std::isfinite(cy)) throw std::invalid_argument("camera: cx, cy must be finite");
  }
  Eigen::Matrix3d K() const {
    Eigen::Matrix3d k;
    k << fx, 0, cx, 0, fy, cy, 0, 0, 1;
    return k;
  }
  static PinholeCamera FromK(const Eigen::Matrix3d& k, int width, int height) {
    PinholeCamera c;
    c.fx = k(0, 0);
    c.fy = k(1, 1);
    c.cx = k(0, 2);
    c.cy = k(1, 2);
    c.width = width;
    c.height = height;
    return c;
  }
  // Square pixels and the principal point at the image centre; fov across the width.
  static PinholeCamera FromHorizontalFov(double fov_rad, int width, int height);

  Eigen::Vector2d Project(const Eigen::Vector3d& p_cam) const {
    return {fx * p_cam.x() / p_cam.z() + cx, fy * p_cam.y() / p_cam.z() + cy};
  }
  // Direction (x, y, 1) through pixel (u, v): a hit at ray parameter t has camera depth z = t.
  Eigen::Vector3d RayDirection(double u, double v) const {
    return {(u - cx) / fx, (v - cy) / fy, 1.0};
  }
};

}  // namespace gtforge
