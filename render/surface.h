// Internal to render/: surface attributes at a ray hit (position, normals, albedo from texture,
// vertex colours or the mesh colour), shared by the fast shader and the path tracer.
#pragma once

#include <Eigen/Core>
#include <array>
#include <vector>

#include "libdata/image.h"
#include "render/ray_scene_impl.h"

namespace gtforge {

// Bilinear sample of an 8-bit RGB image at pixel coordinates (x, y), clamped, in [0, 1].
Eigen::Vector3f SampleBilinear(const Image8& img, float x, float y);

// Surface attributes at a hit, in world coordinates; both normals face the incoming ray.
struct SurfacePoint {
  Eigen::Vector3f position, shading_normal, geometric_normal, albedo;
  // ApplyPbrMaps: the metallic-roughness texel's G (roughness) and B (metallic), else 1.
  float roughness_scale = 1, metallic_scale = 1;
};

// How one mesh's albedo bytes become linear reflectance in mode `path` (TriangleMesh's colour
// spaces): a texture byte b of channel k -> texture_factor_k x EOTF(b / (255 texture_factor_k))
// (the factor taken back out of the bytes, the sRGB EOTF, the factor put back in linear); vertex
// colours through the sRGB EOTF where vertex_colors_srgb, else as stored.
struct LinearAlbedo {
  explicit LinearAlbedo(const TriangleMesh& mesh);
  std::array<std::array<float, 256>, 3> texel;
  bool srgb_vertex_colors;
};
// One per mesh of the scene's library.
std::vector<LinearAlbedo> LinearAlbedos(const RayScene::Impl& s);

// The exact sRGB EOTF (IEC 61966-2-1) of an encoded value in [0, 1]; a table for the 256 byte
// values, the formula between them.
float SrgbDecode(float encoded);

// linear: null (mode `fast`) takes texture bytes / 255 and vertex colours as stored; else the
// meshes' LinearAlbedo (mode `path`), texels decoded before the bilinear filter, vertex colours
// before interpolation.
SurfacePoint Interpolate(const RayScene::Impl& s, const RayHit& hit, const Eigen::Vector3f& origin,
                         const Eigen::Vector3f& dir, const std::vector<LinearAlbedo>* linear = nullptr);

// The path tracer's glTF 2.0 maps at the hit, where the mesh has them (TriangleMesh::UsesMap):
// the metallic-roughness texel into roughness_scale / metallic_scale, and the normal texture
// into shading_normal. Tangent frame per triangle from its uvs (no file tangents: gtforge
// computes its own vertex normals): T = dp/du made orthogonal to the interpolated normal N,
// B = N x T with the sign that points it to the image's top (-dp/dv), so mirrored uvs keep
// glTF's "+Y up" convention; n = normalize(scale x T + scale y B + z N), with (x, y, z) = 2 rgb - 1.
// Each map is sampled with its own uv set (TriangleMesh::UvsOf), the frame from the normal map's.
// Seen from the back the mapped normal is mirrored with the surface; one tilted below the
// geometric surface is left unmapped. Triangles with degenerate uvs stay unmapped.
void ApplyPbrMaps(const RayScene::Impl& s, const RayHit& hit, SurfacePoint* p);

}  // namespace gtforge
