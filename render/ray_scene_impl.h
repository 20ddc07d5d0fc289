// Internals of MeshLibrary and RayScene, shared by render/*.cc (not a public header).
#pragma once

#include "render/embree_handles.h"
#include "render/ray_check.h"
#include "render/ray_scene.h"

namespace gtforge {

struct MeshLibrary::Impl {
  embree::Device device;
  std::vector<TriangleMesh> meshes;
  std::vector<std::vector<Eigen::Vector3f>> normals;
  std::vector<embree::Scene> prototypes;  // one scene with one triangle geometry per mesh
};

struct RayScene::Impl {
  std::shared_ptr<const MeshLibrary::Impl> library;  // meshes and prototypes, kept alive
  std::vector<MeshInstance> instances;
  std::vector<Eigen::Matrix3f> normal_to_world;  // rotation of each instance
  std::vector<bool> enabled;                     // empty: all instances are in `scene`
  embree::Scene scene;                           // top level: instance i has geomID i
  size_t triangles = 0;
};

// A scene holding `mesh` as its one triangle geometry (geomID 0), built with `flags`.
embree::Scene BuildPrototypeScene(RTCDevice device, const TriangleMesh& mesh, RTCSceneFlags flags);

// The top-level scene over `instances` of `prototypes` (instance i gets geomID i), holding only
// the `enabled` ones (all when empty), built with `flags`.
embree::Scene BuildInstanceScene(RTCDevice device, const std::vector<embree::Scene>& prototypes,
                                 const std::vector<MeshInstance>& instances,
                                 const std::vector<bool>& enabled, RTCSceneFlags flags);

// A single ray origin + t direction, t in [tnear, tfar], visible to every geometry (mask all
// ones: Debian's Embree is built with ray masks), with no hit recorded yet.
inline RTCRay MakeRay(const Eigen::Vector3f& origin, const Eigen::Vector3f& direction, float tnear,
                      float tfar) {
  CheckRay(origin, direction, tnear, tfar, "ray query");
  RTCRay ray;
  ray.org_x = origin.x();
  ray.org_y = origin.y();
  ray.org_z = origin.z();
  ray.dir_x = direction.x();
  ray.dir_y = direction.y();
  ray.dir_z = direction.z();
  ray.tnear = tnear;
  ray.tfar = tfar;
  ray.mask = 0xFFFFFFFFu;
  ray.time = 0;
  ray.flags = 0;
  return ray;
}

inline RTCRayHit MakeRayHit(const Eigen::Vector3f& origin, const Eigen::Vector3f& direction,
                            float tnear, float tfar) {
  RTCRayHit rh;
  rh.ray = MakeRay(origin, direction, tnear, tfar);
  rh.hit.geomID = RTC_INVALID_GEOMETRY_ID;
  rh.hit.instID[0] = RTC_INVALID_GEOMETRY_ID;
  return rh;
}

}  // namespace gtforge
