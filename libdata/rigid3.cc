#include "libdata/rigid3.h"

#include <stdexcept>

namespace gtforge {

Rigid3 LookAt(const Eigen::Vector3d& eye, const Eigen::Vector3d& target,
              const Eigen::Vector3d& up) {
  const Eigen::Vector3d z = (target - eye).normalized();
  Eigen::Vector3d x = z.cross(up);
  if (x.norm() < 1e-9) {  // looking along `up`: pick any perpendicular right axis
    x = z.cross(std::abs(z.x()) < 0.9 ? Eigen::Vector3d::UnitX() : Eigen::Vector3d::UnitY());
  }
  x.normalize();
  const Eigen::Vector3d y = z.cross(x);  // image down
  Eigen::Matrix3d world_from_cam_r;
  world_from_cam_r.col(0) = x;
  world_from_cam_r.col(1) = y;
  world_from_cam_r.col(2) = z;
  if (!(z.allFinite() && x.allFinite())) throw std::invalid_argument("LookAt: eye equals target");
  return Inverse(Rigid3(world_from_cam_r, eye));
}

}  // namespace gtforge
