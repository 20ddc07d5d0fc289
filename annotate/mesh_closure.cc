#include "annotate/mesh_closure.h"

#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/Polygon_mesh_processing/orient_polygon_soup.h>
#include <CGAL/Polygon_mesh_processing/orientation.h>
#include <CGAL/Polygon_mesh_processing/polygon_soup_to_polygon_mesh.h>
#include <CGAL/Polygon_mesh_processing/self_intersections.h>
#include <CGAL/Side_of_triangle_mesh.h>
#include <CGAL/Surface_mesh.h>
#include <CGAL/boost/graph/helpers.h>

#include <array>
#include <map>
#include <stdexcept>

namespace gtforge {

namespace {

using Kernel = CGAL::Exact_predicates_inexact_constructions_kernel;
using Point = Kernel::Point_3;
using Mesh = CGAL::Surface_mesh<Point>;
namespace PMP = CGAL::Polygon_mesh_processing;

// Welds vertices by exact position and drops faces that become degenerate.
void WeldedSoup(const TriangleMesh& m, std::vector<Point>* points, std::vector<std::array<size_t, 3>>* faces) {
  std::map<std::array<float, 3>, size_t> index;
  std::vector<size_t> remap(m.vertices.size());
  for (size_t i = 0; i < m.vertices.size(); ++i) {
    const auto& v = m.vertices[i];
    const auto [it, added] = index.emplace(std::array<float, 3>{v.x(), v.y(), v.z()}, points->size());
    if (added) points->emplace_back(v.x(), v.y(), v.z());
    remap[i] = it->second;
  }
  for (const auto& f : m.faces) {
    const std::array<size_t, 3> t{remap[f[0]], remap[f[1]], remap[f[2]]};
    if (t[0] == t[1] || t[1] == t[2] || t[0] == t[2]) continue;
    faces->push_back(t);
  }
}

// The welded mesh, or false with `reason` when the soup is not a manifold polygon mesh.
bool BuildMesh(const TriangleMesh& m, Mesh* mesh, std::string* reason) {
  std::vector<Point> points;
  std::vector<std::array<size_t, 3>> faces;
  WeldedSoup(m, &points, &faces);
  if (faces.empty()) {
    *reason = "no non-degenerate triangles";
    return false;
  }
  if (!PMP::is_polygon_soup_a_polygon_mesh(faces)) {
    *reason = "not manifold (an edge is shared by more than two triangles, or orientations disagree)";
    // Say whether it is also open: orient a copy (splitting non-manifold vertices) and count.
    std::vector<Point> p2 = points;
    std::vector<std::array<size_t, 3>> f2 = faces;
    PMP::orient_polygon_soup(p2, f2);
    Mesh oriented;
    if (PMP::is_polygon_soup_a_polygon_mesh(f2)) {
      PMP::polygon_soup_to_polygon_mesh(p2, f2, oriented);
      size_t border = 0;
      for (auto h : oriented.halfedges()) border += oriented.is_border(h);
      if (border) *reason = "open: " + std::to_string(border) + " border edge(s), and " + *reason;
    }
    return false;
  }
  PMP::polygon_soup_to_polygon_mesh(points, faces, *mesh);
  return true;
}

}  // namespace

MeshClosure CheckMeshClosure(const TriangleMesh& m) {
  MeshClosure out;
  Mesh mesh;
  if (!BuildMesh(m, &mesh, &out.reason)) return out;
  if (!CGAL::is_closed(mesh)) {
    size_t border = 0;
    for (auto h : mesh.halfedges()) border += mesh.is_border(h);
    out.reason = "open: " + std::to_string(border) + " border edge(s)";
    return out;
  }
  if (PMP::does_self_intersect(mesh)) {
    out.reason = "self-intersecting";
    return out;
  }
  if (!PMP::does_bound_a_volume(mesh)) {
    out.reason = "does not bound a volume (inward or inconsistently nested orientation)";
    return out;
  }
  out.bounds_volume = true;
  return out;
}

struct PointInMesh::Impl {
  Mesh mesh;
  std::unique_ptr<CGAL::Side_of_triangle_mesh<Mesh, Kernel>> side;
};

PointInMesh::PointInMesh(const TriangleMesh& m) : impl_(std::make_unique<Impl>()) {
  std::string reason;
  if (!BuildMesh(m, &impl_->mesh, &reason)) throw std::invalid_argument(m.name + ": " + reason);
  impl_->side = std::make_unique<CGAL::Side_of_triangle_mesh<Mesh, Kernel>>(impl_->mesh);
}

PointInMesh::~PointInMesh() = default;

bool PointInMesh::Inside(const Eigen::Vector3d& p) const {
  return (*impl_->side)(Point(p.x(), p.y(), p.z())) != CGAL::ON_UNBOUNDED_SIDE;
}

}  // namespace gtforge
