// Triangle meshes in metres, with optional per-vertex colours and UV texture.
#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <cstdint>
#include <string>
#include <vector>

#include "libdata/image.h"

namespace gtforge {

struct TriangleMesh {
  std::string name;                              // where it came from (file path), for messages
  std::vector<Eigen::Vector3f> vertices;         // metres, model frame
  std::vector<Eigen::Vector3i> faces;            // counter-clockwise seen from outside
  std::vector<Eigen::Vector3f> vertex_colors;    // empty or one per vertex, RGB in [0, 1]
  std::vector<Eigen::Vector2f> uvs;              // empty or one per vertex; v = 0 at the image top
  Image8 texture;                                // RGB texture sampled by `uvs`; empty if none
  // Colour spaces, read by render mode `path` only (docs/scene_spec.md, "Colour spaces"):
  // texture bytes are sRGB-encoded with texture_factor (linear; glTF's baseColorFactor) already
  // multiplied into them; vertex_colors are sRGB-encoded where vertex_colors_srgb (PLY), else
  // linear (glTF COLOR_0, material colours).
  Eigen::Vector3f texture_factor{1, 1, 1};
  bool vertex_colors_srgb = false;
  Eigen::Vector3f base_color{0.7f, 0.7f, 0.7f};  // diffuse colour when there is no other
  // Metallic-roughness material (glTF 2.0 factors, OBJ/MTL Ns and Ks), used by the path tracer.
  float roughness = 0.5f;  // perceptual roughness in [0, 1] (GGX alpha = roughness^2)
  float metallic = 0.0f;   // 0 dielectric .. 1 metal
  float specular = 0.5f;   // dielectric reflectance at normal incidence = 0.08 * specular
  // glTF 2.0 PBR maps (linear 8-bit RGB, sampled by `uvs` or `uvs2`, empty if none), used by the path tracer:
  // metallic_roughness_texture: G x roughness and B x metallic (the factors above);
  // normal_texture: tangent-space normals (RGB = (n + 1) / 2, +Y towards the image top), x and y
  // scaled by normal_scale. face_maps (empty: every face) says which faces use them (bits
  // kMetallicRoughnessMap, kNormalMap): a file's parts without a map leave it off.
  static constexpr uint8_t kMetallicRoughnessMap = 1, kNormalMap = 2;
  Image8 metallic_roughness_texture;
  Image8 normal_texture;
  float normal_scale = 1.0f;
  std::vector<uint8_t> face_maps;
  // A second uv set (glTF: a map on another TEXCOORD_n than the first map's), empty or one per
  // vertex; uvs2_maps has the bits of the maps that sample it instead of `uvs`.
  std::vector<Eigen::Vector2f> uvs2;
  uint8_t uvs2_maps = 0;
  // The uv set that map bit `map` samples (`uvs` or `uvs2`).
  const std::vector<Eigen::Vector2f>& UvsOf(uint8_t map) const { return (uvs2_maps & map) ? uvs2 : uvs; }

  // Throws std::invalid_argument with `name` and the reason: no faces, non-finite vertices,
  // face indices out of range, colour/uv arrays of the wrong size.
  void Check() const;
  // Whether face f uses the map bit `map` (a texture is present and face_maps allows it).
  bool UsesMap(size_t face, uint8_t map) const;
  // Axis-aligned bounds of the vertices.
  Eigen::Vector3f Min() const;
  Eigen::Vector3f Max() const;
  void Scale(float s);
  void Translate(const Eigen::Vector3f& d);
};

// Shapes with known geometry, for tests, samples and benchmarks. Outward CCW faces.
TriangleMesh MakeBox(const Eigen::Vector3f& size);  // centred at the origin
TriangleMesh MakeSubdividedBox(const Eigen::Vector3f& size, int n);  // n x n quads per face
TriangleMesh MakeUvSphere(float radius, int rings, int segments);
TriangleMesh MakeTorus(float major_radius, float minor_radius, int rings, int segments);
TriangleMesh MakePlane(float size_x, float size_y);  // z = 0, normal +z, centred

}  // namespace gtforge
