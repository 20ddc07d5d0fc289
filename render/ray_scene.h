// Embree scenes built from libdata meshes: a MeshLibrary turns each mesh into one prototype
// scene (built once per run), a RayScene instances them at world poses (built once per scene).
// Embree stays out of this header (pimpl); render/*.cc reach it through ray_scene_impl.h.
#pragma once

#include <Eigen/Core>
#include <memory>
#include <vector>

#include "libdata/mesh.h"
#include "libdata/rigid3.h"

namespace gtforge {

struct MeshInstance {
  int mesh = 0;              // index into the MeshLibrary
  Rigid3 world_from_model;   // where the mesh sits
};

class MeshLibrary {
 public:
  // Checks every mesh (TriangleMesh::Check) and builds its BVH.
  explicit MeshLibrary(std::vector<TriangleMesh> meshes);
  ~MeshLibrary();
  int size() const;
  const TriangleMesh& mesh(int i) const;
  // Per-vertex unit normals (area-weighted), for smooth shading.
  const std::vector<Eigen::Vector3f>& vertex_normals(int i) const;
  size_t triangle_count() const;

  struct Impl;
  const Impl& impl() const { return *impl_; }

 private:
  friend class RayScene;
  std::shared_ptr<Impl> impl_;
};

// What a ray hit: t is the ray parameter (camera depth z for rays (x, y, 1) in camera frame).
struct RayHit {
  float t = 0;
  int instance = -1;   // index into the RayScene's instances; -1 = nothing hit
  int primitive = -1;  // triangle index in the instance's mesh
  float u = 0, v = 0;  // barycentrics: p = (1-u-v) p0 + u p1 + v p2
};

class RayScene {
 public:
  RayScene(const MeshLibrary& library, std::vector<MeshInstance> instances);
  ~RayScene();
  // The same instances but only `instance` present (full, unoccluded silhouettes).
  RayScene Only(int instance) const;
  const std::vector<MeshInstance>& instances() const;
  size_t triangle_count() const;  // over all instances
  // One ray from `origin` along `direction` (not necessarily unit) in world coordinates.
  RayHit Intersect(const Eigen::Vector3f& origin, const Eigen::Vector3f& direction,
                   float tnear = 0.f) const;
  // True if anything lies on the segment origin + t direction, t in (tnear, tfar).
  bool Occluded(const Eigen::Vector3f& origin, const Eigen::Vector3f& direction, float tnear,
                float tfar) const;

  struct Impl;
  const Impl& impl() const { return *impl_; }

 private:
  RayScene(std::shared_ptr<Impl> impl) : impl_(std::move(impl)) {}
  std::shared_ptr<Impl> impl_;
};

}  // namespace gtforge
