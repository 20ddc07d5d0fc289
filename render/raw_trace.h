// The reference for the render benchmark: raw Embree primary-ray tracing of a frame (coherent
// 16-ray packets over 16x16 tiles, all threads) that stores nothing, only counts hits.
#pragma once

#include <Eigen/Core>
#include <cstdint>
#include <vector>

#include "libdata/camera.h"
#include "libdata/rigid3.h"
#include "render/ray_scene.h"

namespace gtforge {

// Traces one ray per pixel centre; returns the number of rays that hit something.
int64_t TraceRawPrimaryRays(const RayScene& scene, const PinholeCamera& camera,
                            const Rigid3& cam_from_world, int threads);

// The reference for the path tracer: one rtcIntersect1 per ray (incoherent rays, no shading,
// nothing stored) on `threads` threads; returns the number of rays that hit something.
int64_t TraceRawIncoherentRays(const RayScene& scene, const std::vector<Eigen::Vector3f>& origins,
                               const std::vector<Eigen::Vector3f>& directions, int threads);

}  // namespace gtforge
