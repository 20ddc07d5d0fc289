#include "tools/pipelines/path_environment.h"

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <map>
#include <stdexcept>

#include "formats/image_io.h"
#include "libdata/random.h"

namespace gtforge {

namespace {
constexpr uint64_t kEnvironmentStream = 0xE7B1A0;
constexpr double kDegToRad = M_PI / 180.0;
}  // namespace

EnvironmentDraw DrawEnvironment(const EnvironmentSpec& spec, uint64_t seed, int scene_id) {
  // The same three draws whatever is randomised, so one key never shifts another.
  Random rng = Random::For({seed, static_cast<uint64_t>(scene_id), kEnvironmentStream});
  const uint64_t pick = rng.Below(spec.maps.size());
  const double r = rng.Uniform(), i = rng.Uniform();
  EnvironmentDraw d;
  d.map = spec.maps.empty() ? -1 : static_cast<int>(pick);
  d.rotation_deg = spec.rotation_deg_range ? (*spec.rotation_deg_range)[0] + r * ((*spec.rotation_deg_range)[1] - (*spec.rotation_deg_range)[0])
                                           : spec.rotation_deg;
  d.intensity = spec.intensity_range ? (*spec.intensity_range)[0] + i * ((*spec.intensity_range)[1] - (*spec.intensity_range)[0])
                                     : spec.intensity;
  return d;
}

bool EnvironmentRandomised(const EnvironmentSpec& spec) {
  return spec.maps.size() > 1 || spec.rotation_deg_range || spec.intensity_range;
}

std::string DescribeEnvironmentDraw(const EnvironmentSpec& spec, const EnvironmentDraw& draw) {
  char numbers[96];
  std::snprintf(numbers, sizeof numbers, "rotation %.3f deg, intensity %.4g", draw.rotation_deg, draw.intensity);
  if (draw.map < 0) return std::string("environment uniform, ") + numbers;
  return "environment " + std::filesystem::path(spec.maps.at(draw.map)).filename().string() + " (maps[" +
         std::to_string(draw.map) + "] of " + std::to_string(spec.maps.size()) + "), " + numbers;
}

EnvironmentMaps LoadEnvironmentMaps(const EnvironmentSpec& spec, double ambient, const std::string& source) {
  EnvironmentMaps out;
  out.uniform = spec.color ? *spec.color : Eigen::Vector3f::Constant(static_cast<float>(ambient));
  const float baked = spec.intensity_range ? 1.0f : static_cast<float>(spec.intensity);
  std::map<std::string, std::shared_ptr<const EnvironmentMap>> loaded;
  for (size_t i = 0; i < spec.maps.size(); ++i) {
    std::shared_ptr<const EnvironmentMap>& m = loaded[spec.maps[i]];
    try {
      if (!m) m = std::make_shared<const EnvironmentMap>(ReadRadianceMap(spec.maps[i]), baked);
    } catch (const std::exception& e) {
      const std::string key = spec.maps.size() > 1 ? "maps[" + std::to_string(i) + "]" : "map";
      throw std::runtime_error(source + ": render.environment." + key + ": " + e.what());
    }
    out.maps.push_back(m);
  }
  return out;
}

Environment SceneEnvironment(const EnvironmentSpec& spec, const EnvironmentMaps& maps, const EnvironmentDraw& draw) {
  const float rotation = static_cast<float>(draw.rotation_deg * kDegToRad);
  if (draw.map < 0) return Environment(maps.uniform * static_cast<float>(draw.intensity));
  // A fixed intensity is in the texels already (scale 1 keeps them bit for bit).
  const float scale = spec.intensity_range ? static_cast<float>(draw.intensity) : 1.0f;
  return Environment(maps.maps.at(draw.map), scale, rotation);
}

}  // namespace gtforge
