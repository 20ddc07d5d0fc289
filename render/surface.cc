#include "render/surface.h"

#include <algorithm>
#include <cmath>

namespace gtforge {

namespace {

// Bilinear filter of texel(x, y, k) at pixel coordinates (x, y), clamped.
template <typename Texel>
Eigen::Vector3f Bilinear(const Image8& img, float x, float y, Texel&& texel) {
  x = std::clamp(x, 0.f, float(img.width - 1));
  y = std::clamp(y, 0.f, float(img.height - 1));
  const int x0 = static_cast<int>(x), y0 = static_cast<int>(y);
  const int x1 = std::min(x0 + 1, img.width - 1), y1 = std::min(y0 + 1, img.height - 1);
  const float fx = x - x0, fy = y - y0;
  Eigen::Vector3f c;
  for (int k = 0; k < 3; ++k) {
    const float top = texel(x0, y0, k) * (1 - fx) + texel(x1, y0, k) * fx;
    const float bottom = texel(x0, y1, k) * (1 - fx) + texel(x1, y1, k) * fx;
    c[k] = top * (1 - fy) + bottom * fy;
  }
  return c;
}

float SrgbEotf(double c) { return static_cast<float>(c <= 0.04045 ? c / 12.92 : std::pow((c + 0.055) / 1.055, 2.4)); }

const std::array<float, 256>& SrgbByteTable() {
  static const std::array<float, 256> table = [] {
    std::array<float, 256> t{};
    for (int b = 0; b < 256; ++b) t[b] = SrgbEotf(b / 255.0);
    return t;
  }();
  return table;
}

}  // namespace

Eigen::Vector3f SampleBilinear(const Image8& img, float x, float y) {
  return Bilinear(img, x, y, [&](int px, int py, int k) { return float(img.at(px, py, k)); }) / 255.f;
}

float SrgbDecode(float c) {
  c = std::clamp(c, 0.0f, 1.0f);
  const float scaled = c * 255.f;
  const int b = static_cast<int>(std::lround(scaled));
  if (std::abs(scaled - b) < 1e-3f) return SrgbByteTable()[b];  // byte values (8-bit sources)
  return SrgbEotf(c);
}

LinearAlbedo::LinearAlbedo(const TriangleMesh& mesh) : srgb_vertex_colors(mesh.vertex_colors_srgb) {
  for (int k = 0; k < 3; ++k) {
    const float f = mesh.texture_factor[k];
    for (int b = 0; b < 256; ++b)
      texel[k][b] = f == 1.f ? SrgbByteTable()[b] : f > 0 ? f * SrgbDecode(std::min(1.f, b / (255.f * f))) : 0.f;
  }
}

std::vector<LinearAlbedo> LinearAlbedos(const RayScene::Impl& s) {
  std::vector<LinearAlbedo> out;
  for (const TriangleMesh& m : s.library->meshes) out.emplace_back(m);
  return out;
}

namespace {

// Bilinear texel at uv (repeat), texel centres at (i + 0.5) / size; bytes / 255, or decoded
// through `table` (LinearAlbedo::texel) before filtering.
Eigen::Vector3f SampleAtUv(const Image8& img, Eigen::Vector2f uv,
                           const std::array<std::array<float, 256>, 3>* table = nullptr) {
  uv = uv.array() - uv.array().floor();
  const float x = uv.x() * img.width - 0.5f, y = uv.y() * img.height - 0.5f;
  if (!table) return SampleBilinear(img, x, y);
  return Bilinear(img, x, y, [&](int px, int py, int k) { return (*table)[k][img.at(px, py, k)]; });
}

Eigen::Vector2f InterpolateUv(const std::vector<Eigen::Vector2f>& uvs, const Eigen::Vector3i& f, const RayHit& hit) {
  return (1 - hit.u - hit.v) * uvs[f[0]] + hit.u * uvs[f[1]] + hit.v * uvs[f[2]];
}

}  // namespace

SurfacePoint Interpolate(const RayScene::Impl& s, const RayHit& hit, const Eigen::Vector3f& origin,
                         const Eigen::Vector3f& dir, const std::vector<LinearAlbedo>* linear) {
  const MeshInstance& inst = s.instances[hit.instance];
  const TriangleMesh& mesh = s.library->meshes[inst.mesh];
  const auto& vn = s.library->normals[inst.mesh];
  const Eigen::Vector3i f = mesh.faces[hit.primitive];
  const float w0 = 1 - hit.u - hit.v, w1 = hit.u, w2 = hit.v;
  const Eigen::Matrix3f& r = s.normal_to_world[hit.instance];
  SurfacePoint p;
  p.position = origin + hit.t * dir;
  Eigen::Vector3f ng = r * (mesh.vertices[f[1]] - mesh.vertices[f[0]])
                               .cross(mesh.vertices[f[2]] - mesh.vertices[f[0]]);
  ng.normalize();
  Eigen::Vector3f ns = (r * (w0 * vn[f[0]] + w1 * vn[f[1]] + w2 * vn[f[2]])).normalized();
  if (ng.dot(dir) > 0) ng = -ng;  // face the viewer (open meshes are seen from both sides)
  if (ns.dot(ng) < 0 || !ns.allFinite()) ns = ng;
  p.geometric_normal = ng;
  p.shading_normal = ns;
  const LinearAlbedo* decode = linear ? &(*linear)[inst.mesh] : nullptr;
  if (!mesh.uvs.empty() && !mesh.texture.empty()) {
    p.albedo = SampleAtUv(mesh.texture, InterpolateUv(mesh.uvs, f, hit), decode ? &decode->texel : nullptr);
  } else if (!mesh.vertex_colors.empty()) {
    auto colour = [&](int v) -> Eigen::Vector3f {
      const Eigen::Vector3f& c = mesh.vertex_colors[v];
      if (!decode || !decode->srgb_vertex_colors) return c;
      return {SrgbDecode(c[0]), SrgbDecode(c[1]), SrgbDecode(c[2])};
    };
    p.albedo = w0 * colour(f[0]) + w1 * colour(f[1]) + w2 * colour(f[2]);
  } else {
    p.albedo = mesh.base_color;
  }
  return p;
}

void ApplyPbrMaps(const RayScene::Impl& s, const RayHit& hit, SurfacePoint* p) {
  const TriangleMesh& mesh = s.library->meshes[s.instances[hit.instance].mesh];
  const bool mr = mesh.UsesMap(hit.primitive, TriangleMesh::kMetallicRoughnessMap);
  const bool normal = mesh.UsesMap(hit.primitive, TriangleMesh::kNormalMap);
  if (!mr && !normal) return;
  const Eigen::Vector3i f = mesh.faces[hit.primitive];
  if (mr) {
    const Eigen::Vector2f uv = InterpolateUv(mesh.UvsOf(TriangleMesh::kMetallicRoughnessMap), f, hit);
    const Eigen::Vector3f texel = SampleAtUv(mesh.metallic_roughness_texture, uv);
    p->roughness_scale = texel[1];
    p->metallic_scale = texel[2];
  }
  if (!normal) return;
  const Eigen::Vector3f e1 = mesh.vertices[f[1]] - mesh.vertices[f[0]], e2 = mesh.vertices[f[2]] - mesh.vertices[f[0]];
  const std::vector<Eigen::Vector2f>& uvs = mesh.UvsOf(TriangleMesh::kNormalMap);  // the frame of the normal map's set
  const Eigen::Vector2f uv = InterpolateUv(uvs, f, hit);
  const Eigen::Vector2f d1 = uvs[f[1]] - uvs[f[0]], d2 = uvs[f[2]] - uvs[f[0]];
  const float det = d1.x() * d2.y() - d2.x() * d1.y();
  if (!(std::abs(det) > 1e-12f)) return;
  const Eigen::Matrix3f& r = s.normal_to_world[hit.instance];
  const Eigen::Vector3f dpdu = r * ((e1 * d2.y() - e2 * d1.y()) / det);
  const Eigen::Vector3f dpdv = r * ((e2 * d1.x() - e1 * d2.x()) / det);
  // The front side's frame; a hit on the back mirrors the result.
  const float side = (r * e1.cross(e2)).dot(p->geometric_normal) >= 0 ? 1.0f : -1.0f;
  const Eigen::Vector3f n = side * p->shading_normal;
  const Eigen::Vector3f t = (dpdu - n * n.dot(dpdu)).normalized();
  Eigen::Vector3f b = n.cross(t);
  if (b.dot(dpdv) > 0) b = -b;  // towards the image top (v = 0)
  const Eigen::Vector3f c = SampleAtUv(mesh.normal_texture, uv) * 2 - Eigen::Vector3f::Ones();
  const Eigen::Vector3f mapped =
      side * (mesh.normal_scale * (c.x() * t + c.y() * b) + c.z() * n).normalized();
  if (mapped.allFinite() && mapped.dot(p->geometric_normal) > 0) p->shading_normal = mapped;
}

}  // namespace gtforge
