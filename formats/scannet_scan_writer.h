// Writers of a raw ScanNet V2 scan folder's annotation files (DESIGN.md §3.3), the counterparts of
// formats/scannet_io.h's readers: `{scene}_vh_clean_2.ply`, `{scene}_vh_clean_2.0.010000.segs.json`,
// `{scene}.aggregation.json` and the `{scene}.txt` meta file. (`.sens`: formats/sens_io.h.)
// Every file is written atomically; errors throw std::runtime_error naming the path.
#pragma once

#include <Eigen/Core>
#include <array>
#include <cstdint>
#include <filesystem>
#include <string>
#include <vector>

#include "libdata/camera.h"

namespace gtforge {

struct ScannetMesh {
  std::vector<Eigen::Vector3f> vertices;             // scan (raw) frame, metres
  std::vector<std::array<uint8_t, 4>> colors;        // red green blue alpha, one per vertex
  std::vector<Eigen::Vector3i> faces;
};

// Binary little-endian PLY as ScanNet's: vertex float x y z, uchar red green blue alpha; face
// "list uchar int vertex_indices".
void WriteScannetMeshPly(const std::filesystem::path& path, const ScannetMesh& mesh);

// {"params": {...}, "sceneId": scene, "segIndices": [segment id per vertex]}.
void WriteScannetSegs(const std::filesystem::path& path, const std::string& scene,
                      const std::vector<int64_t>& seg_indices);

struct ScannetObjectRecord {
  int object_id = 0;              // 0..K-1
  std::string label;              // raw category
  std::vector<int64_t> segments;
};

// {"sceneId": "scannet.{scene}", "appId", "segGroups": [{"id", "objectId", "segments", "label"}],
//  "segmentsFile": "scannet.{scene}_vh_clean_2.0.010000.segs.json"}.
void WriteScannetAggregation(const std::filesystem::path& path, const std::string& scene,
                             const std::vector<ScannetObjectRecord>& objects);

// "key = value" lines as ScanNet's: axisAlignment (16 numbers, row-major, 17 significant
// digits), colour/depth sizes and intrinsics (fx_color, fy_color, mx_color, my_color, ...; colour
// and depth share `camera`), numColorFrames, numDepthFrames, sceneType.
void WriteScannetMeta(const std::filesystem::path& path, const std::array<double, 16>& axis_alignment,
                      const PinholeCamera& camera, size_t frames, const std::string& scene_type);

}  // namespace gtforge
