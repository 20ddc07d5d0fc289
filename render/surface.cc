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
    Eigen::Vector2f uv = w0 * mesh.uvs[f[0]] + w1 * mesh.uvs[f[1]] + w2 * mesh.uvs[f[2]];
    uv = uv.array() - uv.array().floor();  // repeat
    p.albedo = SampleBilinear(mesh.texture, uv.x() * mesh.texture.width - 0.5f,
                              uv.y() * mesh.texture.height - 0.5f);
  } else if (!mesh.vertex_colors.empty()) {
    p.albedo = w0 * mesh.vertex_colors[f[0]] + w1 * mesh.vertex_colors[f[1]] +
               w2 * mesh.vertex_colors[f[2]];
  } else {
    p.albedo = mesh.base_color;
  }
  return p;
}

}  // namespace gtforge
