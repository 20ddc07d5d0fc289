#include "annotate/camera_views.h"

#include <cmath>
#include <stdexcept>
#include <string>

namespace gtforge {
namespace {

constexpr double kDeg = M_PI / 180.0;

// Looks at the target, then tilts the view direction by up to jitter_deg (2 draws, always).
Rigid3 AimedView(const Eigen::Vector3d& eye, const Eigen::Vector3d& target, double jitter_deg, Random& rng) {
  const double u = rng.Uniform(), phi = rng.Uniform(0, 2 * M_PI);
  if (!(jitter_deg > 0)) return LookAt(eye, target);
  const Rigid3 look = LookAt(eye, target);
  // Uniform over the spherical cap: cos(theta) uniform in [cos(jitter), 1].
  const double cos_t = 1.0 - u * (1.0 - std::cos(jitter_deg * kDeg));
  const double sin_t = std::sqrt(std::max(0.0, 1.0 - cos_t * cos_t));
  const Eigen::Vector3d dir_cam(sin_t * std::cos(phi), sin_t * std::sin(phi), cos_t);
  const Eigen::Vector3d dir_world = look.rotation.transpose() * dir_cam;
  return LookAt(eye, eye + dir_world);
}

}  // namespace

Eigen::Vector3d ViewEye(const Eigen::Vector3d& target, double distance, double azimuth, double elevation) {
  return target + distance * Eigen::Vector3d(std::cos(elevation) * std::cos(azimuth),
                                             std::cos(elevation) * std::sin(azimuth), std::sin(elevation));
}

std::vector<Rigid3> CameraViews(const CameraSpec& spec, int frames, Random& rng) {
  if (frames < 0) throw std::invalid_argument("CameraViews: negative frame count");
  std::vector<Rigid3> out;
  switch (spec.mode) {
    case CameraMode::kExplicit:
      if (frames != static_cast<int>(spec.cam_from_world.size()))
        throw std::invalid_argument("CameraViews: " + std::to_string(frames) + " frames but " +
                                    std::to_string(spec.cam_from_world.size()) + " explicit poses");
      return spec.cam_from_world;
    case CameraMode::kOrbit:
      for (int i = 0; i < frames; ++i) {
        const double az = 2 * M_PI * i / frames;
        out.push_back(AimedView(ViewEye(spec.target, spec.radius, az, spec.elevation_deg * kDeg), spec.target,
                                spec.jitter_deg, rng));
      }
      return out;
    case CameraMode::kHemisphere:
      for (int i = 0; i < frames; ++i) {
        const double az = rng.Uniform(0, 2 * M_PI);
        const double el = rng.Uniform(spec.elevation_range_deg[0], spec.elevation_range_deg[1]) * kDeg;
        const double dist = rng.Uniform(spec.distance[0], spec.distance[1]);
        out.push_back(AimedView(ViewEye(spec.target, dist, az, el), spec.target, spec.jitter_deg, rng));
      }
      return out;
  }
  return out;
}

}  // namespace gtforge
