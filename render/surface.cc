#include "render/surface.h"

#include <algorithm>
#include <cmath>

namespace gtforge {

Eigen::Vector3f SampleBilinear(const Image8& img, float x, float y) {
  x = std::clamp(x, 0.f, float(img.width - 1));
  y = std::clamp(y, 0.f, float(img.height - 1));
  const int x0 = static_cast<int>(x), y0 = static_cast<int>(y);
  const int x1 = std::min(x0 + 1, img.width - 1), y1 = std::min(y0 + 1, img.height - 1);
  const float fx = x - x0, fy = y - y0;
  Eigen::Vector3f c;
  for (int k = 0; k < 3; ++k) {
    const float top = img.at(x0, y0, k) * (1 - fx) + img.at(x1, y0, k) * fx;
    const float bottom = img.at(x0, y1, k) * (1 - fx) + img.at(x1, y1, k) * fx;
    c[k] = (top * (1 - fy) + bottom * fy) / 255.f;
  }
  return c;
}

namespace {

// Bilinear texel at uv (repeat), texel centres at (i + 0.5) / size.
Eigen::Vector3f SampleAtUv(const Image8& img, Eigen::Vector2f uv) {
  uv = uv.array() - uv.array().floor();
  return SampleBilinear(img, uv.x() * img.width - 0.5f, uv.y() * img.height - 0.5f);
}

Eigen::Vector2f InterpolateUv(const std::vector<Eigen::Vector2f>& uvs, const Eigen::Vector3i& f, const RayHit& hit) {
  return (1 - hit.u - hit.v) * uvs[f[0]] + hit.u * uvs[f[1]] + hit.v * uvs[f[2]];
}

}  // namespace

SurfacePoint Interpolate(const RayScene::Impl& s, const RayHit& hit, const Eigen::Vector3f& origin,
                         const Eigen::Vector3f& dir) {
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
  if (!mesh.uvs.empty() && !mesh.texture.empty()) {
    p.albedo = SampleAtUv(mesh.texture, InterpolateUv(mesh.uvs, f, hit));
  } else if (!mesh.vertex_colors.empty()) {
    p.albedo = w0 * mesh.vertex_colors[f[0]] + w1 * mesh.vertex_colors[f[1]] +
               w2 * mesh.vertex_colors[f[2]];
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
