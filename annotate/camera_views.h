// Camera poses per frame from a CameraSpec: explicit, orbit or random hemisphere views.
#pragma once

#include <vector>

#include "libdata/random.h"
#include "libdata/rigid3.h"
#include "libdata/scene_spec.h"

namespace gtforge {

// cam_from_world for `frames` frames. kExplicit: the given poses (throws std::invalid_argument
// unless frames equals their count). kOrbit: azimuth 2 pi i / frames (from +x towards +y around
// the target), fixed elevation and radius. kHemisphere: azimuth uniform in [0, 2 pi), elevation
// uniform in elevation_range_deg, distance uniform in `distance`. Orbit and hemisphere cameras
// look at `target` with world +z up in the image; jitter_deg > 0 then tilts the viewing
// direction by a random angle up to jitter_deg (uniform over that cone of directions), keeping
// the camera position. Draws from `rng` only for random parts, a fixed number per frame.
std::vector<Rigid3> CameraViews(const CameraSpec& spec, int frames, Random& rng);

// Camera centre for a view of `target` from `distance` at azimuth/elevation (radians, z up).
Eigen::Vector3d ViewEye(const Eigen::Vector3d& target, double distance, double azimuth, double elevation);

}  // namespace gtforge
