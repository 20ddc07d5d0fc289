// Rigid transforms named by the frames they map between: p_cam = cam_from_model * p_model.
#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>

namespace gtforge {

struct Rigid3 {
  Eigen::Matrix3d rotation = Eigen::Matrix3d::Identity();  // orthonormal, det +1
  Eigen::Vector3d translation = Eigen::Vector3d::Zero();   // metres

  Rigid3() = default;
  Rigid3(const Eigen::Matrix3d& r, const Eigen::Vector3d& t) : rotation(r), translation(t) {}

  Eigen::Vector3d operator*(const Eigen::Vector3d& p) const { return rotation * p + translation; }
  Rigid3 operator*(const Rigid3& b) const {
    return {rotation * b.rotation, rotation * b.translation + translation};
  }
  Eigen::Matrix4d Matrix() const {
    Eigen::Matrix4d m = Eigen::Matrix4d::Identity();
    m.topLeftCorner<3, 3>() = rotation;
    m.topRightCorner<3, 1>() = translation;
    return m;
  }
  static Rigid3 FromMatrix(const Eigen::Matrix4d& m) {
    return {m.topLeftCorner<3, 3>(), m.topRightCorner<3, 1>()};
  }
};

inline Rigid3 Inverse(const Rigid3& a) {
  const Eigen::Matrix3d rt = a.rotation.transpose();
  return {rt, -(rt * a.translation)};
}

// Largest deviation of R^T R from identity plus |det R - 1|; 0 for an exact rotation.
inline double RotationError(const Eigen::Matrix3d& r) {
  return (r.transpose() * r - Eigen::Matrix3d::Identity()).cwiseAbs().maxCoeff() +
         std::abs(r.determinant() - 1.0);
}

// cam_from_world for a camera at `eye` looking at `target`, OpenCV axes (x right, y down,
// z forward); `up` is the world direction that appears upwards in the image.
Rigid3 LookAt(const Eigen::Vector3d& eye, const Eigen::Vector3d& target,
              const Eigen::Vector3d& up = Eigen::Vector3d::UnitZ());

}  // namespace gtforge
