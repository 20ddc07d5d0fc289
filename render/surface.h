// Internal to render/: surface attributes at a ray hit (position, normals, albedo from texture,
// vertex colours or the mesh colour), shared by the fast shader and the path tracer.
#pragma once

#include <Eigen/Core>

#include "libdata/image.h"
#include "render/ray_scene_impl.h"

namespace gtforge {

// Bilinear sample of an 8-bit RGB image at pixel coordinates (x, y), clamped, in [0, 1].
Eigen::Vector3f SampleBilinear(const Image8& img, float x, float y);

// Surface attributes at a hit, in world coordinates; both normals face the incoming ray.
struct SurfacePoint {
  Eigen::Vector3f position, shading_normal, geometric_normal, albedo;
};

SurfacePoint Interpolate(const RayScene::Impl& s, const RayHit& hit, const Eigen::Vector3f& origin,
                         const Eigen::Vector3f& dir);

}  // namespace gtforge
