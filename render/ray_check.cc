#include "render/ray_check.h"

#include <cmath>
#include <sstream>
#include <stdexcept>
#include <string>

namespace gtforge {

namespace {

bool ComponentOk(float v) { return std::isfinite(v) && std::fabs(v) <= kMaxRayComponent; }

std::string Vec(const Eigen::Vector3f& v) {
  std::ostringstream os;
  os << "(" << v.x() << ", " << v.y() << ", " << v.z() << ")";
  return os.str();
}

}  // namespace

bool RayIsValid(const Eigen::Vector3f& origin, const Eigen::Vector3f& direction, float tnear, float tfar) {
  for (int i = 0; i < 3; ++i)
    if (!ComponentOk(origin[i]) || !ComponentOk(direction[i])) return false;
  return !std::isnan(tnear) && !std::isnan(tfar);
}

void CheckRay(const Eigen::Vector3f& origin, const Eigen::Vector3f& direction, float tnear, float tfar,
              const char* what) {
  if (RayIsValid(origin, direction, tnear, tfar)) return;
  std::ostringstream os;
  os << what << ": ray origin " << Vec(origin) << " direction " << Vec(direction) << " t [" << tnear << ", " << tfar
     << "] is not valid (expected finite components within +-" << kMaxRayComponent << ", a non-zero direction and "
     << "0 <= tnear <= tfar)";
  throw std::invalid_argument(os.str());
}

void CheckCameraRays(const PinholeCamera& camera, const Rigid3& cam_from_world) {
  CheckCameraRays(camera, cam_from_world, -0.5, camera.width - 0.5, -0.5, camera.height - 0.5);
}

void CheckCameraRays(const PinholeCamera& camera, const Rigid3& cam_from_world, double u_lo, double u_hi,
                     double v_lo, double v_hi) {
  std::ostringstream cam;
  cam << "camera fx " << camera.fx << " fy " << camera.fy << " cx " << camera.cx << " cy " << camera.cy << " "
      << camera.width << "x" << camera.height;
  const Eigen::Matrix3d& r = cam_from_world.rotation;
  const Eigen::Vector3d& t = cam_from_world.translation;
  if (!r.allFinite() || !t.allFinite())
    throw std::invalid_argument(cam.str() + ": the camera pose is not finite");
  if (!(camera.width > 0 && camera.height > 0) || !std::isfinite(camera.fx) || !std::isfinite(camera.fy) ||
      !(camera.fx > 0) || !(camera.fy > 0) || !std::isfinite(camera.cx) || !std::isfinite(camera.cy))
    throw std::invalid_argument(cam.str() + ": expected finite fx, fy > 0, finite cx, cy and a size > 0");
  const Eigen::Matrix3d world_from_cam = r.transpose();
  const Eigen::Vector3f origin = (-(world_from_cam * t)).cast<float>();
  for (int corner = 0; corner < 4; ++corner) {
    const double u = (corner & 1) ? u_hi : u_lo, v = (corner & 2) ? v_hi : v_lo;
    const Eigen::Vector3f dir = (world_from_cam * camera.RayDirection(u, v)).cast<float>();
    if (!RayIsValid(origin, dir, 0.f, INFINITY)) {
      std::ostringstream os;
      os << cam.str() << ": the ray through pixel (" << u << ", " << v << ") has origin " << Vec(origin)
         << " and direction " << Vec(dir) << ", which Embree cannot trace (expected finite components within +-"
         << kMaxRayComponent << ")";
      throw std::invalid_argument(os.str());
    }
  }
}

}  // namespace gtforge
