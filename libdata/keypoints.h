// Model keypoints in memory (metres, model frame): what annotate/keypoints.h derives and
// formats/keypoints_io.h writes.
#pragma once

#include <Eigen/Core>
#include <array>
#include <string>
#include <vector>

namespace gtforge {

// Which points FPS ran on; kAuto (choose by mesh resolution) is an option, never a result.
enum class KeypointSource { kVertices, kSurface, kAuto };

// "vertices", "surface" or "auto".
inline std::string KeypointSourceName(KeypointSource source) {
  return source == KeypointSource::kVertices ? "vertices" : source == KeypointSource::kSurface ? "surface" : "auto";
}

struct ModelKeypoints {
  KeypointSource source = KeypointSource::kVertices;  // kVertices or kSurface
  int point_count = 0;                  // points FPS ran on (vertices or surface samples)
  int surface_samples = 0;              // N when source is kSurface, else 0
  unsigned long long seed = 0;          // surface sampling seed (kSurface only)
  std::vector<int> fps_indices;         // into the vertices or the samples
  std::vector<Eigen::Vector3f> fps;     // the K FPS keypoints
  Eigen::Vector3f centre = Eigen::Vector3f::Zero();  // vertex bbox centre, PVNet's center_3d
  std::array<Eigen::Vector3f, 8> corners;            // vertex bbox, clean-pvnet get_model_corners order
};

}  // namespace gtforge
