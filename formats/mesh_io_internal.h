// Shared by the mesh readers (mesh_io.cc, gltf_reader.cc, assimp_reader.cc); not a public API.
#pragma once

#include <filesystem>
#include <memory>
#include <string>
#include <vector>

#include "libdata/mesh.h"

namespace gtforge::mesh_io {

// One primitive / submesh of a file, already in the file's model frame (node transforms applied).
struct MeshPart {
  std::vector<Eigen::Vector3f> vertices;
  std::vector<Eigen::Vector3i> faces;
  std::vector<Eigen::Vector3f> colors;        // empty or one per vertex, [0, 1]
  bool colors_srgb = false;                   // colours sRGB-encoded (PLY), else linear
  std::vector<Eigen::Vector2f> uvs;           // empty or one per vertex, v = 0 at the top
  std::shared_ptr<const Image8> texture;      // null when the part has none
  std::string texture_key;                    // identifies the texture among parts
  Eigen::Vector3f texture_factor{1, 1, 1};    // linear factor multiplied into the texture bytes
  Eigen::Vector3f diffuse{0.7f, 0.7f, 0.7f};  // material colour
  bool has_material = false;
  float roughness = 0.5f, metallic = 0.0f, specular = 0.5f;  // metallic-roughness factors
  // PBR maps sampled by `uvs` (null when none), keys as texture_key; TriangleMesh documents them.
  std::shared_ptr<const Image8> metallic_roughness_texture, normal_texture;
  std::string metallic_roughness_key, normal_key;
  float normal_scale = 1.0f;
  // A second uv set and the map bits (TriangleMesh::kMetallicRoughnessMap, kNormalMap) that
  // sample it, as TriangleMesh::uvs2 / uvs2_maps.
  std::vector<Eigen::Vector2f> uvs2;
  uint8_t uvs2_maps = 0;
};

// Decodes PNG/JPEG/... bytes to RGB 8-bit; empty image when OpenCV cannot decode them.
Image8 DecodeImageRgb(const unsigned char* bytes, size_t size);

// Merges parts as mesh_io.h documents; appends warnings. Faces may end up empty.
TriangleMesh MergeParts(const std::vector<MeshPart>& parts, std::vector<std::string>& warnings);

// Throws std::runtime_error naming `path` when a PLY file is truncated or indexes missing
// vertices (assimp would hang, crash or drop data silently).
void CheckPlyStructure(const std::filesystem::path& path);

std::vector<MeshPart> ReadGltfParts(const std::filesystem::path& path,
                                    std::vector<std::string>& warnings);
std::vector<MeshPart> ReadAssimpParts(const std::filesystem::path& path,
                                      std::vector<std::string>& warnings);

}  // namespace gtforge::mesh_io
