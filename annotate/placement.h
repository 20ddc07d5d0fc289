// Stable resting poses of meshes on the plane z = 0 and random non-overlapping placement.
//
// Stable poses come from the convex hull (CGAL convex_hull_3): coplanar hull triangles are merged
// into one facet; a facet is stable when the centre of mass, projected along the facet normal,
// lies strictly inside the facet polygon. The centre of mass is the volume centroid for a closed,
// consistently oriented mesh and the vertex centroid otherwise (open meshes, soups). The
// probability of a pose is the solid angle its facet subtends at the centre of mass (the chance a
// random orientation lands on it), renormalised over the stable facets: the share of unstable
// facets is redistributed proportionally, a simple stand-in for their rolling basins.
//
// Placement footprints are the convex polygons of the objects' xy projections (exact for their
// convex hulls, so non-overlapping footprints mean non-intersecting objects); two footprints are
// compatible when some edge normal separates them by at least min_gap.
#pragma once

#include <Eigen/Core>
#include <vector>

#include "libdata/mesh.h"
#include "libdata/random.h"
#include "libdata/rigid3.h"
#include "libdata/scene_spec.h"

namespace gtforge {

struct StablePose {
  Rigid3 support_from_model;  // facet on z = 0, outward normal -z, centre of mass above (0, 0)
  double probability = 0;     // over the returned poses, summing to 1
};

// Centre of mass used for stability: volume centroid if closed, else the vertex centroid.
Eigen::Vector3d CenterOfMass(const TriangleMesh& mesh);

// Stable poses, most probable first; poses below min_probability are dropped and the rest
// renormalised. Throws std::invalid_argument for a flat (coplanar) or empty mesh.
std::vector<StablePose> StablePoses(const TriangleMesh& mesh, double min_probability = 0.0);

// One object to place at random.
struct PlacementObject {
  const TriangleMesh* mesh = nullptr;
  int obj_id = 0;  // for messages only; 0 for a distractor
};

// An object already in the scene (an explicit pose); placed objects keep clear of it.
struct PlacementObstacle {
  const TriangleMesh* mesh = nullptr;
  Rigid3 world_from_model;
};

// world_from_model per object, in order: a stable pose drawn by probability, yaw uniform in
// [0, 2 pi), footprint inside spec.area (centred at the origin) where it fits, lowest vertex at
// z = 0, clear of earlier objects and obstacles by spec.min_gap. Throws std::runtime_error naming
// the object that found no free spot within spec.max_tries draws. Deterministic given `rng`.
std::vector<Rigid3> PlaceObjects(const std::vector<PlacementObject>& objects,
                                 const PlacementSpec& spec, Random& rng,
                                 const std::vector<PlacementObstacle>& obstacles = {});

// One object of a scene: a model (obj_id > 0) or a distractor (distractor >= 0).
struct SceneObject {
  int obj_id = 0;
  int distractor = -1;  // index into SceneSpec::distractors
  Rigid3 world_from_model;
};

// The objects of one scene: spec.objects as given, then spec.placement.count models drawn with
// replacement from placement.obj_ids (all models if empty), then num_distractors distractors
// drawn with replacement, all placed by PlaceObjects around the explicit ones. `models` is
// parallel to spec.models, `distractors` to spec.distractors (meshes already scaled).
std::vector<SceneObject> PlaceScene(const SceneSpec& spec, const std::vector<const TriangleMesh*>& models,
                                    const std::vector<const TriangleMesh*>& distractors, Random& rng);

}  // namespace gtforge
