// The environment of render mode "path", per scene: one of the spec's maps drawn per scene,
// a rotation and an intensity drawn from their ranges, all from Random::For({seed, scene,
// stream}), so a scene has the same environment in every frame, for any thread count, shard or
// --resume. A single map with fixed rotation and intensity is the same for every scene (and
// renders the bytes of versions without randomisation).
#pragma once

#include <memory>
#include <string>
#include <vector>

#include "libdata/scene_spec.h"
#include "render/lights.h"

namespace gtforge {

// What one scene drew: the map (index into spec maps, -1 for a uniform environment), the
// rotation about +z and the intensity.
struct EnvironmentDraw {
  int map = -1;
  double rotation_deg = 0, intensity = 1;
};
EnvironmentDraw DrawEnvironment(const EnvironmentSpec& spec, uint64_t seed, int scene_id);

// Whether scenes can differ (several maps or a range): then each scene's draw is logged.
bool EnvironmentRandomised(const EnvironmentSpec& spec);

// "environment sky.exr (maps[1] of 3), rotation 12.5 deg, intensity 0.84" for the render log.
std::string DescribeEnvironmentDraw(const EnvironmentSpec& spec, const EnvironmentDraw& draw);

// Every map of the spec, read, checked (finite, in [0, 1e9]: formats/image_io.h) and
// importance-sampled once per run, before any frame; a file listed twice is loaded once. All
// stay in memory for the run (about 20 bytes per texel: 40 MB for a 2048 x 1024 map). A fixed
// intensity is baked into the texels, a range is applied per scene. Errors name the spec key
// and the file.
struct EnvironmentMaps {
  std::vector<std::shared_ptr<const EnvironmentMap>> maps;  // parallel to spec maps
  Eigen::Vector3f uniform{0, 0, 0};                         // no maps: radiance before intensity
};
EnvironmentMaps LoadEnvironmentMaps(const EnvironmentSpec& spec, double ambient, const std::string& source);

// The scene's Environment (cheap: it shares the loaded map).
Environment SceneEnvironment(const EnvironmentSpec& spec, const EnvironmentMaps& maps, const EnvironmentDraw& draw);

}  // namespace gtforge
