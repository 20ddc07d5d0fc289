#include "render/ray_scene.h"

#include <limits>
#include <stdexcept>

#include "render/ray_scene_impl.h"

namespace gtforge {

namespace {

std::vector<Eigen::Vector3f> AreaWeightedNormals(const TriangleMesh& m) {
  std::vector<Eigen::Vector3f> n(m.vertices.size(), Eigen::Vector3f::Zero());
  for (const auto& f : m.faces) {
    const Eigen::Vector3f fn =
        (m.vertices[f[1]] - m.vertices[f[0]]).cross(m.vertices[f[2]] - m.vertices[f[0]]);
    for (int k = 0; k < 3; ++k) n[f[k]] += fn;
  }
  for (auto& v : n) {
    const float len = v.norm();
    v = len > 0 ? Eigen::Vector3f(v / len) : Eigen::Vector3f::UnitZ();
  }
  return n;
}

}  // namespace

MeshLibrary::MeshLibrary(std::vector<TriangleMesh> meshes) : impl_(std::make_shared<Impl>()) {
  for (const auto& m : meshes) m.Check();
  impl_->device = embree::NewDevice();
  impl_->meshes = std::move(meshes);
  for (const auto& m : impl_->meshes) {
    impl_->normals.push_back(AreaWeightedNormals(m));
    impl_->prototypes.push_back(BuildPrototypeScene(impl_->device.get(), m, RTC_SCENE_FLAG_ROBUST));
  }
}

MeshLibrary::~MeshLibrary() = default;
int MeshLibrary::size() const { return static_cast<int>(impl_->meshes.size()); }
const TriangleMesh& MeshLibrary::mesh(int i) const { return impl_->meshes.at(i); }
const std::vector<Eigen::Vector3f>& MeshLibrary::vertex_normals(int i) const {
  return impl_->normals.at(i);
}
size_t MeshLibrary::triangle_count() const {
  size_t n = 0;
  for (const auto& m : impl_->meshes) n += m.faces.size();
  return n;
}

embree::Scene BuildPrototypeScene(RTCDevice device, const TriangleMesh& mesh, RTCSceneFlags flags) {
  embree::Geometry geom(rtcNewGeometry(device, RTC_GEOMETRY_TYPE_TRIANGLE));
  auto* v = static_cast<float*>(rtcSetNewGeometryBuffer(geom.get(), RTC_BUFFER_TYPE_VERTEX, 0,
                                                        RTC_FORMAT_FLOAT3, 3 * sizeof(float),
                                                        mesh.vertices.size()));
  auto* f = static_cast<unsigned*>(rtcSetNewGeometryBuffer(geom.get(), RTC_BUFFER_TYPE_INDEX, 0,
                                                           RTC_FORMAT_UINT3, 3 * sizeof(unsigned),
                                                           mesh.faces.size()));
  embree::CheckDevice(device, "allocating buffers for " + mesh.name);
  for (size_t i = 0; i < mesh.vertices.size(); ++i)
    for (int k = 0; k < 3; ++k) v[3 * i + k] = mesh.vertices[i][k];
  for (size_t i = 0; i < mesh.faces.size(); ++i)
    for (int k = 0; k < 3; ++k) f[3 * i + k] = static_cast<unsigned>(mesh.faces[i][k]);
  rtcCommitGeometry(geom.get());
  embree::Scene scene(rtcNewScene(device));
  rtcSetSceneFlags(scene.get(), flags);
  rtcSetSceneBuildQuality(scene.get(), RTC_BUILD_QUALITY_HIGH);
  rtcAttachGeometryByID(scene.get(), geom.get(), 0);
  rtcCommitScene(scene.get());
  embree::CheckDevice(device, "building the BVH of " + mesh.name);
  return scene;
}

embree::Scene BuildInstanceScene(RTCDevice device, const std::vector<embree::Scene>& prototypes,
                                 const std::vector<MeshInstance>& instances,
                                 const std::vector<bool>& enabled, RTCSceneFlags flags) {
  embree::Scene scene(rtcNewScene(device));
  rtcSetSceneFlags(scene.get(), flags);
  for (size_t i = 0; i < instances.size(); ++i) {
    if (!enabled.empty() && !enabled[i]) continue;
    const MeshInstance& inst = instances[i];
    if (inst.mesh < 0 || inst.mesh >= static_cast<int>(prototypes.size()))
      throw std::out_of_range("RayScene: instance " + std::to_string(i) + " names no mesh");
    embree::Geometry geom(rtcNewGeometry(device, RTC_GEOMETRY_TYPE_INSTANCE));
    rtcSetGeometryInstancedScene(geom.get(), prototypes[inst.mesh].get());
    const Eigen::Matrix4f m = inst.world_from_model.Matrix().cast<float>();  // column-major
    rtcSetGeometryTransform(geom.get(), 0, RTC_FORMAT_FLOAT4X4_COLUMN_MAJOR, m.data());
    rtcCommitGeometry(geom.get());
    rtcAttachGeometryByID(scene.get(), geom.get(), static_cast<unsigned>(i));
  }
  rtcCommitScene(scene.get());
  embree::CheckDevice(device, "building the instance scene");
  return scene;
}

RayScene::RayScene(const MeshLibrary& library, std::vector<MeshInstance> instances)
    : impl_(std::make_shared<Impl>()) {
  impl_->library = library.impl_;
  impl_->instances = std::move(instances);
  for (const auto& inst : impl_->instances) {
    impl_->normal_to_world.push_back(inst.world_from_model.rotation.cast<float>());
  }
  impl_->scene = BuildInstanceScene(impl_->library->device.get(), impl_->library->prototypes,
                                    impl_->instances, {}, RTC_SCENE_FLAG_ROBUST);
  for (const auto& inst : impl_->instances) impl_->triangles += library.mesh(inst.mesh).faces.size();
}

RayScene::~RayScene() = default;

RayScene RayScene::Only(int instance) const {
  auto only = std::make_shared<Impl>(*impl_);
  std::vector<bool> enabled(impl_->instances.size(), false);
  enabled.at(instance) = true;
  only->scene = BuildInstanceScene(impl_->library->device.get(), impl_->library->prototypes,
                                   impl_->instances, enabled, RTC_SCENE_FLAG_ROBUST);
  only->enabled = enabled;
  only->triangles = impl_->library->meshes[impl_->instances[instance].mesh].faces.size();
  return RayScene(only);
}

const std::vector<MeshInstance>& RayScene::instances() const { return impl_->instances; }
size_t RayScene::triangle_count() const { return impl_->triangles; }

RayHit RayScene::Intersect(const Eigen::Vector3f& origin, const Eigen::Vector3f& direction,
                           float tnear) const {
  RTCIntersectContext context;
  rtcInitIntersectContext(&context);
  RTCRayHit rh = MakeRayHit(origin, direction, tnear, std::numeric_limits<float>::infinity());
  rtcIntersect1(impl_->scene.get(), &context, &rh);
  RayHit hit;
  if (rh.hit.geomID != RTC_INVALID_GEOMETRY_ID) {
    hit.t = rh.ray.tfar;
    hit.instance = static_cast<int>(rh.hit.instID[0]);
    hit.primitive = static_cast<int>(rh.hit.primID);
    hit.u = rh.hit.u;
    hit.v = rh.hit.v;
  }
  return hit;
}

bool RayScene::Occluded(const Eigen::Vector3f& origin, const Eigen::Vector3f& direction,
                        float tnear, float tfar) const {
  RTCIntersectContext context;
  rtcInitIntersectContext(&context);
  RTCRay ray = MakeRay(origin, direction, tnear, tfar);
  rtcOccluded1(impl_->scene.get(), &context, &ray);
  return ray.tfar < 0;  // Embree sets tfar = -inf on occlusion
}

}  // namespace gtforge
