#include "libdata/mesh.h"

#include <cmath>
#include <stdexcept>

namespace gtforge {

void TriangleMesh::Check() const {
  const std::string who = name.empty() ? std::string("mesh") : name;
  if (vertices.empty() || faces.empty()) throw std::invalid_argument(who + ": mesh has no faces");
  for (size_t i = 0; i < vertices.size(); ++i) {
    if (!vertices[i].allFinite()) {
      throw std::invalid_argument(who + ": vertex " + std::to_string(i) + " is not finite (NaN or Inf)");
    }
  }
  const int n = static_cast<int>(vertices.size());
  for (size_t i = 0; i < faces.size(); ++i) {
    for (int k = 0; k < 3; ++k) {
      if (faces[i][k] < 0 || faces[i][k] >= n) {
        throw std::invalid_argument(who + ": face " + std::to_string(i) + " indexes vertex " +
                                    std::to_string(faces[i][k]) + " of " + std::to_string(n));
      }
    }
  }
  if (!vertex_colors.empty() && vertex_colors.size() != vertices.size())
    throw std::invalid_argument(who + ": vertex colour count differs from vertex count");
  if (!uvs.empty() && uvs.size() != vertices.size())
    throw std::invalid_argument(who + ": uv count differs from vertex count");
  if (!uvs2.empty() && uvs2.size() != vertices.size())
    throw std::invalid_argument(who + ": second uv set count differs from vertex count");
  if (uvs2_maps != 0 && uvs2.empty())
    throw std::invalid_argument(who + ": a map samples the second uv set, which is empty");
  if (!texture.empty() && texture.channels != 3)
    throw std::invalid_argument(who + ": texture must be RGB");
  for (const Image8* map : {&metallic_roughness_texture, &normal_texture}) {
    if (!map->empty() && (map->channels != 3 || uvs.empty()))
      throw std::invalid_argument(who + ": metallic-roughness / normal textures must be RGB with uvs");
  }
  if (!face_maps.empty() && face_maps.size() != faces.size())
    throw std::invalid_argument(who + ": face map flags count differs from face count");
  if (!std::isfinite(normal_scale))
    throw std::invalid_argument(who + ": normal texture scale is not finite");
}

bool TriangleMesh::UsesMap(size_t face, uint8_t map) const {
  const Image8& tex = map == kNormalMap ? normal_texture : metallic_roughness_texture;
  return !tex.empty() && !UvsOf(map).empty() && (face_maps.empty() || (face_maps[face] & map) != 0);
}

Eigen::Vector3f TriangleMesh::Min() const {
  Eigen::Vector3f m = Eigen::Vector3f::Constant(INFINITY);
  for (const auto& v : vertices) m = m.cwiseMin(v);
  return m;
}

Eigen::Vector3f TriangleMesh::Max() const {
  Eigen::Vector3f m = Eigen::Vector3f::Constant(-INFINITY);
  for (const auto& v : vertices) m = m.cwiseMax(v);
  return m;
}

void TriangleMesh::Scale(float s) {
  for (auto& v : vertices) v *= s;
}

void TriangleMesh::Translate(const Eigen::Vector3f& d) {
  for (auto& v : vertices) v += d;
}

namespace {

// Adds a grid of n x n quads spanning origin + [0,1]^2 along (du, dv); outward = du x dv.
void AddGridFace(TriangleMesh& m, const Eigen::Vector3f& origin, const Eigen::Vector3f& du,
                 const Eigen::Vector3f& dv, int n) {
  const int base = static_cast<int>(m.vertices.size());
  for (int j = 0; j <= n; ++j)
    for (int i = 0; i <= n; ++i)
      m.vertices.push_back(origin + du * (float(i) / n) + dv * (float(j) / n));
  for (int j = 0; j < n; ++j) {
    for (int i = 0; i < n; ++i) {
      const int a = base + j * (n + 1) + i, b = a + 1, c = a + n + 1, d = c + 1;
      m.faces.emplace_back(a, b, d);
      m.faces.emplace_back(a, d, c);
    }
  }
}

}  // namespace

TriangleMesh MakeSubdividedBox(const Eigen::Vector3f& size, int n) {
  TriangleMesh m;
  m.name = "box";
  const Eigen::Vector3f h = size / 2;
  const Eigen::Vector3f X(size.x(), 0, 0), Y(0, size.y(), 0), Z(0, 0, size.z());
  AddGridFace(m, Eigen::Vector3f(-h.x(), -h.y(), -h.z()), Y, X, n);  // -z
  AddGridFace(m, Eigen::Vector3f(-h.x(), -h.y(), h.z()), X, Y, n);   // +z
  AddGridFace(m, Eigen::Vector3f(-h.x(), -h.y(), -h.z()), X, Z, n);  // -y
  AddGridFace(m, Eigen::Vector3f(-h.x(), h.y(), -h.z()), Z, X, n);   // +y
  AddGridFace(m, Eigen::Vector3f(-h.x(), -h.y(), -h.z()), Z, Y, n);  // -x
  AddGridFace(m, Eigen::Vector3f(h.x(), -h.y(), -h.z()), Y, Z, n);   // +x
  return m;
}

TriangleMesh MakeBox(const Eigen::Vector3f& size) { return MakeSubdividedBox(size, 1); }

TriangleMesh MakeUvSphere(float radius, int rings, int segments) {
  TriangleMesh m;
  m.name = "sphere";
  m.vertices.emplace_back(0, 0, radius);
  for (int r = 1; r < rings; ++r) {
    const double th = M_PI * r / rings;
    for (int s = 0; s < segments; ++s) {
      const double ph = 2 * M_PI * s / segments;
      m.vertices.emplace_back(radius * std::sin(th) * std::cos(ph), radius * std::sin(th) * std::sin(ph),
                              radius * std::cos(th));
    }
  }
  m.vertices.emplace_back(0, 0, -radius);
  const int south = static_cast<int>(m.vertices.size()) - 1;
  auto ring = [&](int r, int s) { return 1 + (r - 1) * segments + (s % segments); };
  for (int s = 0; s < segments; ++s) m.faces.emplace_back(0, ring(1, s), ring(1, s + 1));
  for (int r = 1; r < rings - 1; ++r) {
    for (int s = 0; s < segments; ++s) {
      m.faces.emplace_back(ring(r, s), ring(r + 1, s), ring(r + 1, s + 1));
      m.faces.emplace_back(ring(r, s), ring(r + 1, s + 1), ring(r, s + 1));
    }
  }
  for (int s = 0; s < segments; ++s) m.faces.emplace_back(south, ring(rings - 1, s + 1), ring(rings - 1, s));
  return m;
}

TriangleMesh MakeTorus(float major_radius, float minor_radius, int rings, int segments) {
  TriangleMesh m;
  m.name = "torus";
  for (int i = 0; i < rings; ++i) {
    const double u = 2 * M_PI * i / rings;
    for (int j = 0; j < segments; ++j) {
      const double v = 2 * M_PI * j / segments;
      const double r = major_radius + minor_radius * std::cos(v);
      m.vertices.emplace_back(r * std::cos(u), r * std::sin(u), minor_radius * std::sin(v));
    }
  }
  auto id = [&](int i, int j) { return (i % rings) * segments + (j % segments); };
  for (int i = 0; i < rings; ++i) {
    for (int j = 0; j < segments; ++j) {
      m.faces.emplace_back(id(i, j), id(i + 1, j), id(i + 1, j + 1));
      m.faces.emplace_back(id(i, j), id(i + 1, j + 1), id(i, j + 1));
    }
  }
  return m;
}

TriangleMesh MakePlane(float size_x, float size_y) {
  TriangleMesh m;
  m.name = "plane";
  AddGridFace(m, Eigen::Vector3f(-size_x / 2, -size_y / 2, 0), Eigen::Vector3f(size_x, 0, 0),
              Eigen::Vector3f(0, size_y, 0), 1);
  m.uvs = {{0, 1}, {1, 1}, {0, 0}, {1, 0}};
  return m;
}

}  // namespace gtforge
