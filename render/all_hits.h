// All-hits ray queries: every surface crossing along a ray, classified as entering or leaving,
// and the inside intervals per instance they bound (DESIGN.md §3.2).
//
// Embree (RTC_SCENE_FLAG_ROBUST, so rays through edges and vertices are not lost) reports every
// hit to a context filter that records (t, instance, primitive, sign of Ng . dir) and rejects it,
// so traversal continues to the end of the ray. The hits are sorted by (instance, t); hits of
// one instance at nearly equal t (|dt| <= 1e-5 (1 + t)) with the same sign are one crossing (a
// ray through a shared edge or vertex reports it once per triangle) and are merged. The walk per
// instance keeps a crossing count: an interval opens when it goes 0 -> 1 and closes when it goes
// 1 -> 0. A cluster holding both signs is a touch (no change). A cluster made only of hits on
// triangle edges/vertices may be half of a silhouette graze (float rounding lets one of the two
// triangles at a silhouette edge report it): such an ambiguous crossing is dropped when its sign
// is wrong for the current state, or when the next crossing has the same sign (or, for an
// entering one, when no crossing follows). An unambiguous leaving crossing as
// an instance's first crossing means the origin is inside: the interval starts at t = 0.
// Anything else that does not balance (a leaving crossing at count 0 later on, or a count > 0 at
// the end of the ray) marks the ray as unbalanced for that instance: the mesh is open or
// inconsistently oriented there. An unclosed interval at the end is dropped.
#pragma once

#include <Eigen/Core>
#include <memory>
#include <vector>

#include "render/ray_scene.h"

namespace gtforge {

struct SurfaceCrossing {
  float t = 0;          // ray parameter (camera depth for rays (x, y, 1))
  int instance = -1;    // RayScene instance index
  int primitive = -1;   // triangle index (of the first of merged duplicates)
  bool entering = false;  // dot(Ng_world, dir) < 0 for outward (CCW) faces
  bool on_edge = false;   // within 1e-4 (barycentric) of the triangle's boundary
};

struct InsideInterval {
  float t_in = 0, t_out = 0;
  int instance = -1;
};

// The result of one all-hits query; reused between queries to avoid allocation.
struct AllHits {
  std::vector<SurfaceCrossing> crossings;  // merged, sorted by (instance, t)
  std::vector<InsideInterval> intervals;   // sorted by (instance, t_in)
  std::vector<int> unbalanced_instances;   // instances whose crossings did not balance
  int raw_hits = 0;                        // hits Embree reported, before merging
};

// Filter-enabled copies of a MeshLibrary's prototype BVHs (Embree only calls a context filter
// inside scenes built with RTC_SCENE_FLAG_CONTEXT_FILTER_FUNCTION; the MeshLibrary's own
// prototypes are left alone). Build once per run, like the MeshLibrary.
class AllHitsLibrary {
 public:
  explicit AllHitsLibrary(const MeshLibrary& library);
  ~AllHitsLibrary();

  struct Impl;
  const Impl& impl() const { return *impl_; }

 private:
  std::shared_ptr<Impl> impl_;
};

// The instances of a RayScene over an AllHitsLibrary: its own top-level BVH (the RayScene is
// not modified). Queries are thread-safe.
class AllHitsScene {
 public:
  AllHitsScene(const AllHitsLibrary& library, const RayScene& scene);
  explicit AllHitsScene(const RayScene& scene);  // builds a private AllHitsLibrary
  ~AllHitsScene();
  const RayScene& ray_scene() const { return scene_; }
  // Every crossing of the ray origin + t direction, t in [tnear, tfar], and its intervals.
  // Instances flagged in `open_instances` (meshes that bound no volume) never read a leading
  // leaving crossing as "the origin is inside": a ray that enters through a hole would fill
  // everything in front of the object otherwise.
  void Query(const Eigen::Vector3f& origin, const Eigen::Vector3f& direction, float tnear,
             float tfar, AllHits* out, const std::vector<bool>* open_instances = nullptr) const;

  struct Impl;

 private:
  RayScene scene_;
  std::unique_ptr<Impl> impl_;
};

// Sorts and merges `hits->crossings` and fills intervals and unbalanced_instances (exposed for
// tests; Query calls it).
void BuildInsideIntervals(AllHits* hits, const std::vector<bool>* open_instances = nullptr);

}  // namespace gtforge
