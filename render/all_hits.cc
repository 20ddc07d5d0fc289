#include "render/all_hits.h"

#include <algorithm>
#include <cmath>

#include "render/ray_scene_impl.h"

namespace gtforge {

namespace {

constexpr float kMergeEps = 1e-5f;  // relative t tolerance for duplicate edge/vertex hits
constexpr float kEdgeEps = 1e-4f;   // barycentric distance to a triangle's boundary: "on an edge"

// The intersect context handed to Embree; the filter reads the collector behind it.
struct CollectContext {
  RTCIntersectContext base;  // must stay first: Embree passes &base to the filter
  AllHits* out;
  const Eigen::Matrix3f* normal_to_world;
  Eigen::Vector3f dir;  // world direction of the ray
};

// Records every hit and rejects it, so traversal goes on to the end of the ray.
void RecordAndReject(const RTCFilterFunctionNArguments* args) {
  const auto* ctx = reinterpret_cast<const CollectContext*>(args->context);
  for (unsigned i = 0; i < args->N; ++i) {
    if (args->valid[i] != -1) continue;
    args->valid[i] = 0;
    const unsigned inst = RTCHitN_instID(args->hit, args->N, i, 0);
    const Eigen::Vector3f ng(RTCHitN_Ng_x(args->hit, args->N, i), RTCHitN_Ng_y(args->hit, args->N, i),
                             RTCHitN_Ng_z(args->hit, args->N, i));
    const float d = (ctx->normal_to_world[inst] * ng).dot(ctx->dir);
    ++ctx->out->raw_hits;
    if (d == 0.f || !std::isfinite(d)) continue;  // ray in the triangle's plane: no crossing
    SurfaceCrossing c;
    c.t = RTCRayN_tfar(args->ray, args->N, i);
    c.instance = static_cast<int>(inst);
    c.primitive = static_cast<int>(RTCHitN_primID(args->hit, args->N, i));
    c.entering = d < 0.f;
    const float u = RTCHitN_u(args->hit, args->N, i), v = RTCHitN_v(args->hit, args->N, i);
    c.on_edge = std::min({u, v, 1.f - u - v}) < kEdgeEps;
    ctx->out->crossings.push_back(c);
  }
}

const RTCSceneFlags kFlags =
    static_cast<RTCSceneFlags>(RTC_SCENE_FLAG_ROBUST | RTC_SCENE_FLAG_CONTEXT_FILTER_FUNCTION);

}  // namespace

// Embree scenes hold a reference to their device, so the prototypes outlive the MeshLibrary safely.
struct AllHitsLibrary::Impl {
  std::vector<embree::Scene> prototypes;
};

AllHitsLibrary::AllHitsLibrary(const MeshLibrary& library) : impl_(std::make_shared<Impl>()) {
  const MeshLibrary::Impl& lib = library.impl();
  for (const TriangleMesh& m : lib.meshes) impl_->prototypes.push_back(BuildPrototypeScene(lib.device.get(), m, kFlags));
}

AllHitsLibrary::~AllHitsLibrary() = default;

struct AllHitsScene::Impl {
  std::shared_ptr<const AllHitsLibrary::Impl> library;
  embree::Scene scene;
};

namespace {

embree::Scene BuildFilteredScene(const AllHitsLibrary::Impl& lib, const RayScene::Impl& s) {
  return BuildInstanceScene(s.library->device.get(), lib.prototypes, s.instances, s.enabled, kFlags);
}

}  // namespace

AllHitsScene::AllHitsScene(const AllHitsLibrary& library, const RayScene& scene)
    : scene_(scene), impl_(std::make_unique<Impl>()) {
  // Shares the prototypes (aliasing would need the library's shared_ptr; copy the handles).
  auto lib = std::make_shared<AllHitsLibrary::Impl>(library.impl());
  impl_->library = lib;
  impl_->scene = BuildFilteredScene(*lib, scene.impl());
}

AllHitsScene::AllHitsScene(const RayScene& scene) : scene_(scene), impl_(std::make_unique<Impl>()) {
  auto lib = std::make_shared<AllHitsLibrary::Impl>();
  const MeshLibrary::Impl& ml = *scene.impl().library;
  for (const TriangleMesh& m : ml.meshes) lib->prototypes.push_back(BuildPrototypeScene(ml.device.get(), m, kFlags));
  impl_->library = lib;
  impl_->scene = BuildFilteredScene(*lib, scene.impl());
}

AllHitsScene::~AllHitsScene() = default;

void AllHitsScene::Query(const Eigen::Vector3f& origin, const Eigen::Vector3f& direction, float tnear,
                         float tfar, AllHits* out, const std::vector<bool>* open_instances) const {
  out->crossings.clear();
  out->intervals.clear();
  out->unbalanced_instances.clear();
  out->raw_hits = 0;
  CollectContext ctx;
  rtcInitIntersectContext(&ctx.base);
  ctx.base.filter = RecordAndReject;
  ctx.out = out;
  ctx.normal_to_world = scene_.impl().normal_to_world.data();
  ctx.dir = direction;
  RTCRayHit rh = MakeRayHit(origin, direction, tnear, tfar);
  rtcIntersect1(impl_->scene.get(), &ctx.base, &rh);
  BuildInsideIntervals(out, open_instances);
  for (auto& iv : out->intervals) iv.t_in = std::max(iv.t_in, tnear);
}

void BuildInsideIntervals(AllHits* hits, const std::vector<bool>* open_instances) {
  auto& c = hits->crossings;
  std::sort(c.begin(), c.end(), [](const SurfaceCrossing& a, const SurfaceCrossing& b) {
    if (a.instance != b.instance) return a.instance < b.instance;
    if (a.t != b.t) return a.t < b.t;
    if (a.entering != b.entering) return a.entering;
    return a.primitive < b.primitive;
  });
  std::vector<SurfaceCrossing> merged;  // one per cluster and sign; on_edge = all hits on edges
  std::vector<bool> touch;              // per merged crossing: its cluster holds both signs
  merged.reserve(c.size());
  for (size_t a = 0; a < c.size();) {
    size_t b = a + 1;
    while (b < c.size() && c[b].instance == c[a].instance &&
           c[b].t - c[b - 1].t <= kMergeEps * std::max(1.f, std::abs(c[b].t)))
      ++b;
    int enter = -1, leave = -1;
    for (size_t k = a; k < b; ++k) {
      int& slot = c[k].entering ? enter : leave;
      if (slot < 0) {
        slot = static_cast<int>(merged.size());
        merged.push_back(c[k]);
      } else {
        merged[slot].on_edge = merged[slot].on_edge && c[k].on_edge;
      }
    }
    const bool both = enter >= 0 && leave >= 0;
    touch.resize(merged.size(), both);
    a = b;
  }
  hits->intervals.clear();
  hits->unbalanced_instances.clear();
  const size_t n = merged.size();
  for (size_t a = 0; a < n;) {
    const int inst = merged[a].instance;
    size_t end = a;
    while (end < n && merged[end].instance == inst) ++end;
    int count = 0;
    bool first = true, unbalanced = false;
    float t_open = 0;
    for (size_t k = a; k < end; ++k) {
      const SurfaceCrossing& x = merged[k];
      if (touch[k]) {  // both signs at one point: the ray touches the surface
        first = false;
        continue;
      }
      if (x.on_edge) {
        const bool fits = x.entering ? count == 0 : count > 0;
        size_t next = k + 1;
        while (next < end && touch[next]) ++next;
        const bool confirmed = next < end ? merged[next].entering != x.entering : !x.entering;
        if (!fits || !confirmed) continue;  // half of a silhouette graze
      }
      if (x.entering) {
        if (count++ == 0) t_open = x.t;
      } else if (count > 0) {
        if (--count == 0) hits->intervals.push_back({t_open, x.t, inst});
      } else if (first && !(open_instances && inst < static_cast<int>(open_instances->size()) &&
                              (*open_instances)[inst])) {
        hits->intervals.push_back({0.f, x.t, inst});  // the origin is inside
      } else {
        unbalanced = true;
      }
      first = false;
    }
    if (count != 0) unbalanced = true;  // an unclosed interval is dropped
    if (unbalanced) hits->unbalanced_instances.push_back(inst);
    a = end;
  }
  c.swap(merged);
}

}  // namespace gtforge
