// Does a mesh bound a volume? Fruxel slicing (inside intervals along rays) is only right for
// closed, consistently oriented, outward meshes. Vertices are welded by exact position first
// (loaders split vertices at colour/uv seams), degenerate faces dropped, then CGAL's
// Polygon_mesh_processing tests: a valid polygon mesh (manifold), is_closed, does_bound_a_volume
// (no self-intersections, outward orientation).
#pragma once

#include <Eigen/Core>
#include <memory>
#include <string>
#include <vector>

#include "libdata/mesh.h"

namespace gtforge {

struct MeshClosure {
  bool bounds_volume = false;
  std::string reason;  // empty when it bounds a volume: "not manifold", "open: N border edges", ...
};

// The CGAL checks above; never throws for a mesh that passed TriangleMesh::Check().
MeshClosure CheckMeshClosure(const TriangleMesh& mesh);

// Exact point-in-mesh classification (CGAL Side_of_triangle_mesh, AABB tree) of a closed mesh,
// for references and tests. Points are in the mesh's frame.
class PointInMesh {
 public:
  explicit PointInMesh(const TriangleMesh& mesh);
  ~PointInMesh();
  bool Inside(const Eigen::Vector3d& p) const;  // strictly inside or on the boundary

  struct Impl;

 private:
  std::unique_ptr<Impl> impl_;
};

}  // namespace gtforge
