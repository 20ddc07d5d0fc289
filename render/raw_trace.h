// The reference for the render benchmark: raw Embree primary-ray tracing of a frame (coherent
// 16-ray packets over 16x16 tiles, all threads) that stores nothing, only counts hits.
#pragma once

#include <cstdint>

#include "libdata/camera.h"
#include "libdata/rigid3.h"
#include "render/ray_scene.h"

namespace gtforge {

// Traces one ray per pixel centre; returns the number of rays that hit something.
int64_t TraceRawPrimaryRays(const RayScene& scene, const PinholeCamera& camera,
                            const Rigid3& cam_from_world, int threads);

}  // namespace gtforge
