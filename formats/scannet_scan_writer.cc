#include "formats/scannet_scan_writer.h"

#include <cstdio>
#include <cstring>
#include <nlohmann/json.hpp>
#include <stdexcept>

#include "formats/atomic_file.h"

namespace gtforge {

namespace {

template <typename T>
void Put(std::string& out, T v) {  // the PLY is little endian, as every host gtforge targets
  char b[sizeof(T)];
  std::memcpy(b, &v, sizeof(T));
  out.append(b, sizeof(T));
}

std::string Num(double v) {
  char b[40];
  std::snprintf(b, sizeof(b), "%.17g", v);
  return b;
}

}  // namespace

void WriteScannetMeshPly(const std::filesystem::path& path, const ScannetMesh& mesh) {
  if (mesh.colors.size() != mesh.vertices.size())
    throw std::runtime_error(path.string() + ": " + std::to_string(mesh.colors.size()) + " colours for " +
                             std::to_string(mesh.vertices.size()) + " vertices");
  std::string out = "ply\nformat binary_little_endian 1.0\nelement vertex " + std::to_string(mesh.vertices.size()) +
                    "\nproperty float x\nproperty float y\nproperty float z\nproperty uchar red\n"
                    "property uchar green\nproperty uchar blue\nproperty uchar alpha\nelement face " +
                    std::to_string(mesh.faces.size()) + "\nproperty list uchar int vertex_indices\nend_header\n";
  out.reserve(out.size() + mesh.vertices.size() * 16 + mesh.faces.size() * 13);
  for (size_t i = 0; i < mesh.vertices.size(); ++i) {
    for (int k = 0; k < 3; ++k) Put<float>(out, mesh.vertices[i][k]);
    for (int k = 0; k < 4; ++k) Put<uint8_t>(out, mesh.colors[i][k]);
  }
  for (const Eigen::Vector3i& f : mesh.faces) {
    Put<uint8_t>(out, 3);
    for (int k = 0; k < 3; ++k) {
      if (f[k] < 0 || static_cast<size_t>(f[k]) >= mesh.vertices.size())
        throw std::runtime_error(path.string() + ": face index " + std::to_string(f[k]) + " out of range");
      Put<int32_t>(out, f[k]);
    }
  }
  WriteFileAtomic(path, out);
}

void WriteScannetSegs(const std::filesystem::path& path, const std::string& scene,
                      const std::vector<int64_t>& seg_indices) {
  const nlohmann::json j = {{"params", {{"kThresh", "0.0001"}, {"segMinVerts", "20"}, {"minPoints", "750"},
                                        {"maxPoints", "30000"}, {"thinThresh", "0.05"}, {"flatThresh", "0.001"},
                                        {"minLength", "0.02"}, {"maxLength", "1"}}},
                            {"sceneId", scene},
                            {"segIndices", seg_indices}};
  WriteFileAtomic(path, j.dump());
}

void WriteScannetAggregation(const std::filesystem::path& path, const std::string& scene,
                             const std::vector<ScannetObjectRecord>& objects) {
  nlohmann::json groups = nlohmann::json::array();
  for (const ScannetObjectRecord& o : objects)
    groups.push_back({{"id", o.object_id}, {"objectId", o.object_id}, {"segments", o.segments}, {"label", o.label}});
  const nlohmann::json j = {{"sceneId", "scannet." + scene},
                            {"appId", "gtforge.render"},
                            {"segGroups", groups},
                            {"segmentsFile", "scannet." + scene + "_vh_clean_2.0.010000.segs.json"}};
  WriteFileAtomic(path, j.dump(1) + "\n");
}

void WriteScannetMeta(const std::filesystem::path& path, const std::array<double, 16>& a, const PinholeCamera& c,
                      size_t frames, const std::string& scene_type) {
  std::string axis;
  for (double v : a) axis += (axis.empty() ? "" : " ") + Num(v);
  std::string out = "axisAlignment = " + axis + "\n";
  for (const char* kind : {"color", "depth"}) {
    const std::string k = kind;
    out += k + "Height = " + std::to_string(c.height) + "\n" + k + "Width = " + std::to_string(c.width) + "\n";
  }
  for (const char* kind : {"color", "depth"}) {
    const std::string k = kind;
    out += "fx_" + k + " = " + Num(c.fx) + "\nfy_" + k + " = " + Num(c.fy) + "\nmx_" + k + " = " + Num(c.cx) +
           "\nmy_" + k + " = " + Num(c.cy) + "\n";
  }
  out += "numColorFrames = " + std::to_string(frames) + "\nnumDepthFrames = " + std::to_string(frames) +
         "\nnumIMUmeasurements = 0\nsceneType = " + scene_type + "\n";
  WriteFileAtomic(path, out);
}

}  // namespace gtforge
