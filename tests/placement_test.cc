// Stable poses, random placement on z = 0 and camera views.
#include "annotate/placement.h"

#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>

#include "annotate/camera_views.h"

namespace gtforge {
namespace {

using Eigen::Vector2d;
using Eigen::Vector3d;
using Polygon = std::vector<Vector2d>;

double MinZ(const TriangleMesh& m, const Rigid3& pose) {
  double z = 1e300;
  for (const auto& v : m.vertices) z = std::min(z, (pose * v.cast<double>()).z());
  return z;
}

// Long prism along z over the obtuse triangle (0,0), (1,0), (0.9,0.1) (x 0.1 m): the side on the
// short edge (1,0)-(0.9,0.1) is unstable, the other two sides and both caps are stable.
TriangleMesh ObtusePrism() {
  TriangleMesh m;
  m.name = "prism";
  const float L = 0.3f;
  const Eigen::Vector2f t[3] = {{0, 0}, {0.1f, 0}, {0.09f, 0.01f}};
  for (float z : {0.0f, L})
    for (const auto& p : t) m.vertices.emplace_back(p.x(), p.y(), z);
  m.faces = {{0, 2, 1}, {3, 4, 5}};
  for (int i = 0; i < 3; ++i) {
    const int j = (i + 1) % 3;
    m.faces.emplace_back(i, j, j + 3);
    m.faces.emplace_back(i, j + 3, i + 3);
  }
  return m;
}

// The model direction that a pose turns to face down.
Vector3d DownInModel(const StablePose& p) { return p.support_from_model.rotation.transpose() * -Vector3d::UnitZ(); }

TEST(StablePoses, BoxHasSixFlatPoses) {
  const TriangleMesh box = MakeBox({0.1f, 0.2f, 0.3f});
  const auto poses = StablePoses(box);
  ASSERT_EQ(poses.size(), 6u);
  double sum = 0;
  for (size_t i = 0; i < poses.size(); ++i) {
    const auto& p = poses[i];
    sum += p.probability;
    if (i > 0) {
      EXPECT_GE(poses[i - 1].probability, p.probability);
    }
    EXPECT_LT(RotationError(p.support_from_model.rotation), 1e-12);
    EXPECT_NEAR(MinZ(box, p.support_from_model), 0, 1e-12);
    // Flat: 4 distinct corners on the plane, and a box axis pointing straight down.
    int on_plane = 0;
    std::vector<Vector3d> seen;
    for (const auto& v : box.vertices) {
      const Vector3d q = p.support_from_model * v.cast<double>();
      if (std::abs(q.z()) < 1e-9 &&
          std::none_of(seen.begin(), seen.end(), [&](const Vector3d& s) { return (s - q).norm() < 1e-9; })) {
        seen.push_back(q);
        ++on_plane;
      }
    }
    EXPECT_EQ(on_plane, 4);
    EXPECT_NEAR(DownInModel(p).cwiseAbs().maxCoeff(), 1.0, 1e-12);
    // Centre of mass (the box centre) above the origin.
    EXPECT_NEAR((p.support_from_model * Vector3d::Zero()).head<2>().norm(), 0, 1e-12);
  }
  EXPECT_NEAR(sum, 1.0, 1e-12);
  // The largest faces (0.2 x 0.3, normal +-x) are the most probable, the smallest the least.
  EXPECT_NEAR(std::abs(DownInModel(poses[0]).x()), 1.0, 1e-12);
  EXPECT_NEAR(std::abs(DownInModel(poses[5]).z()), 1.0, 1e-12);
  EXPECT_NEAR(poses[0].probability, poses[1].probability, 1e-12);
}

TEST(StablePoses, CubeIsUniformAndFilterRenormalises) {
  const auto cube = StablePoses(MakeSubdividedBox({0.1f, 0.1f, 0.1f}, 3));  // coplanar triangles merge
  ASSERT_EQ(cube.size(), 6u);
  for (const auto& p : cube) EXPECT_NEAR(p.probability, 1.0 / 6, 1e-9);
  const auto box = StablePoses(MakeBox({0.1f, 0.2f, 0.3f}), 0.2);
  ASSERT_EQ(box.size(), 2u);  // only the two large faces reach 20 %
  EXPECT_NEAR(box[0].probability + box[1].probability, 1.0, 1e-12);
}

TEST(StablePoses, ObtusePrismHasOneUnstableSide) {
  const TriangleMesh prism = ObtusePrism();
  const Vector3d com = CenterOfMass(prism);
  EXPECT_NEAR(com.x(), 0.19 / 3, 1e-7);
  EXPECT_NEAR(com.y(), 0.01 / 3, 1e-7);
  EXPECT_NEAR(com.z(), 0.15, 1e-7);
  const auto poses = StablePoses(prism);
  ASSERT_EQ(poses.size(), 4u);
  const Vector3d unstable = Vector3d(0.01, 0.01, 0).normalized();  // outward normal of the short side
  double sum = 0;
  for (const auto& p : poses) {
    sum += p.probability;
    EXPECT_LT(DownInModel(p).dot(unstable), 0.99);
    EXPECT_NEAR(MinZ(prism, p.support_from_model), 0, 1e-12);
  }
  EXPECT_NEAR(sum, 1.0, 1e-12);
  // Lying on a long side is far more likely than standing on an end.
  EXPECT_NEAR(std::abs(DownInModel(poses.back()).z()), 1.0, 1e-9);
}

// Square pyramid, base 0.1 x 0.1 at z = 0, apex at z = 0.1: volume centroid z = h/4, vertex
// centroid z = h/5.
TriangleMesh Pyramid(bool closed) {
  TriangleMesh m;
  m.name = "pyramid";
  m.vertices = {{-0.05f, -0.05f, 0}, {0.05f, -0.05f, 0}, {0.05f, 0.05f, 0}, {-0.05f, 0.05f, 0}, {0, 0, 0.1f}};
  m.faces = {{0, 1, 4}, {1, 2, 4}, {2, 3, 4}, {3, 0, 4}};
  if (closed) m.faces.insert(m.faces.end(), {{0, 2, 1}, {0, 3, 2}});
  return m;
}

TEST(StablePoses, CentreOfMassVolumeOrVertexCentroid) {
  EXPECT_LT((CenterOfMass(Pyramid(true)) - Vector3d(0, 0, 0.025)).norm(), 1e-7);
  EXPECT_LT((CenterOfMass(Pyramid(false)) - Vector3d(0, 0, 0.02)).norm(), 1e-7);
  // A box with one vertex per face corner (24) still counts as closed after welding.
  TriangleMesh box = MakeBox({0.1f, 0.2f, 0.3f});
  box.Translate({1, 2, 3});
  EXPECT_LT((CenterOfMass(box) - Vector3d(1, 2, 3)).norm(), 1e-6);
  EXPECT_THROW(StablePoses(MakePlane(1, 1)), std::invalid_argument);
}

// --- placement -----------------------------------------------------------------------------

double Cross(const Vector2d& a, const Vector2d& b) { return a.x() * b.y() - a.y() * b.x(); }

// Gift wrapping, independent of the library's hull.
Polygon Hull(const std::vector<Vector2d>& pts) {
  size_t start = 0;
  for (size_t i = 1; i < pts.size(); ++i)
    if (pts[i].x() < pts[start].x() || (pts[i].x() == pts[start].x() && pts[i].y() < pts[start].y())) start = i;
  Polygon h;
  size_t cur = start;
  do {
    h.push_back(pts[cur]);
    size_t next = (cur + 1) % pts.size();
    for (size_t i = 0; i < pts.size(); ++i) {
      const double c = Cross(pts[next] - pts[cur], pts[i] - pts[cur]);
      if (c < 0 || (c == 0 && (pts[i] - pts[cur]).norm() > (pts[next] - pts[cur]).norm())) next = i;
    }
    cur = next;
  } while (cur != start && h.size() <= pts.size());
  return h;
}

Polygon Footprint(const TriangleMesh& m, const Rigid3& pose) {
  std::vector<Vector2d> xy;
  for (const auto& v : m.vertices) xy.push_back((pose * v.cast<double>()).head<2>());
  return Hull(xy);
}

bool Inside(const Vector2d& p, const Polygon& poly) {
  for (size_t i = 0; i < poly.size(); ++i)
    if (Cross(poly[(i + 1) % poly.size()] - poly[i], p - poly[i]) < 0) return false;
  return true;
}

double SegmentDistance(const Vector2d& p, const Vector2d& a, const Vector2d& b) {
  const double t = std::clamp((p - a).dot(b - a) / (b - a).squaredNorm(), 0.0, 1.0);
  return (a + t * (b - a) - p).norm();
}

// Distance between two convex polygons; 0 when they overlap.
double PolygonDistance(const Polygon& a, const Polygon& b) {
  for (const auto& p : a) if (Inside(p, b)) return 0;
  for (const auto& p : b) if (Inside(p, a)) return 0;
  double d = 1e300;
  for (int pass = 0; pass < 2; ++pass) {
    const Polygon& p = pass ? b : a;
    const Polygon& q = pass ? a : b;
    for (const auto& v : p)
      for (size_t i = 0; i < q.size(); ++i) d = std::min(d, SegmentDistance(v, q[i], q[(i + 1) % q.size()]));
  }
  // Crossing edges with no vertex inside the other: treat as overlap.
  for (size_t i = 0; i < a.size(); ++i)
    for (size_t k = 0; k < b.size(); ++k) {
      const Vector2d a0 = a[i], a1 = a[(i + 1) % a.size()], b0 = b[k], b1 = b[(k + 1) % b.size()];
      if (Cross(a1 - a0, b0 - a0) * Cross(a1 - a0, b1 - a0) < 0 && Cross(b1 - b0, a0 - b0) * Cross(b1 - b0, a1 - b0) < 0)
        return 0;
    }
  return d;
}

struct Scene {
  TriangleMesh box = MakeBox({0.05f, 0.08f, 0.03f});
  TriangleMesh sphere = MakeUvSphere(0.03f, 12, 16);
  TriangleMesh torus = MakeTorus(0.04f, 0.012f, 16, 12);
  TriangleMesh prism = ObtusePrism();
  std::vector<PlacementObject> objects;
  Scene() {
    prism.Scale(0.5f);
    const TriangleMesh* meshes[] = {&box, &sphere, &torus, &prism};
    for (int i = 0; i < 12; ++i) objects.push_back({meshes[i % 4], i % 4 + 1});
  }
};

void ExpectValidLayout(const std::vector<PlacementObject>& objects, const std::vector<Rigid3>& poses,
                       const PlacementSpec& spec, const std::vector<PlacementObstacle>& obstacles = {}) {
  ASSERT_EQ(poses.size(), objects.size());
  std::vector<Polygon> fps;
  for (size_t i = 0; i < poses.size(); ++i) {
    const TriangleMesh& m = *objects[i].mesh;
    EXPECT_NEAR(MinZ(m, poses[i]), 0, 1e-9) << "object " << i;
    EXPECT_LT(RotationError(poses[i].rotation), 1e-9);
    fps.push_back(Footprint(m, poses[i]));
    for (const auto& p : fps.back()) {
      EXPECT_LE(std::abs(p.x()), 0.5 * spec.area.x() + 1e-9) << "object " << i;
      EXPECT_LE(std::abs(p.y()), 0.5 * spec.area.y() + 1e-9) << "object " << i;
    }
    // Resting in one of its stable poses: world_from_model = yaw * support_from_model.
    bool stable = false;
    for (const auto& s : StablePoses(m)) {
      const Eigen::Matrix3d rz = poses[i].rotation * s.support_from_model.rotation.transpose();
      stable |= std::abs(rz(2, 2) - 1) < 1e-9;
    }
    EXPECT_TRUE(stable) << "object " << i;
  }
  for (const auto& o : obstacles) fps.push_back(Footprint(*o.mesh, o.world_from_model));
  for (size_t i = 0; i < poses.size(); ++i)
    for (size_t k = i + 1; k < fps.size(); ++k)
      EXPECT_GE(PolygonDistance(fps[i], fps[k]), spec.min_gap - 1e-9) << "objects " << i << " and " << k;
}

TEST(PlaceObjects, RestOnPlaneWithoutOverlap) {
  const Scene s;
  PlacementSpec spec;
  spec.area = {0.7, 0.6};
  spec.min_gap = 0.01;
  Random rng(42);
  const auto poses = PlaceObjects(s.objects, spec, rng);
  ExpectValidLayout(s.objects, poses, spec);
}

TEST(PlaceObjects, KeepsClearOfExplicitObjects) {
  const Scene s;
  PlacementSpec spec;
  spec.area = {0.7, 0.7};
  const TriangleMesh big = MakeBox({0.2f, 0.2f, 0.1f});
  const std::vector<PlacementObstacle> obstacles = {{&big, Rigid3(Eigen::Matrix3d::Identity(), {0, 0, 0.05})}};
  for (uint64_t seed = 0; seed < 5; ++seed) {
    Random rng(seed);
    const auto poses = PlaceObjects(s.objects, spec, rng, obstacles);
    ExpectValidLayout(s.objects, poses, spec, obstacles);
  }
}

TEST(PlaceObjects, DeterministicPerSeed) {
  const Scene s;
  PlacementSpec spec;
  Random a(7), b(7), c(8);
  const auto pa = PlaceObjects(s.objects, spec, a), pb = PlaceObjects(s.objects, spec, b),
             pc = PlaceObjects(s.objects, spec, c);
  bool differs = false;
  for (size_t i = 0; i < pa.size(); ++i) {
    EXPECT_EQ(pa[i].Matrix(), pb[i].Matrix());
    differs |= (pa[i].Matrix() - pc[i].Matrix()).norm() > 1e-6;
  }
  EXPECT_TRUE(differs);
}

TEST(PlaceObjects, TooCrowdedNamesTheObject) {
  const TriangleMesh sphere = MakeUvSphere(0.05f, 8, 12);
  std::vector<PlacementObject> objects(20, PlacementObject{&sphere, 3});
  PlacementSpec spec;
  spec.area = {0.25, 0.25};
  spec.max_tries = 50;
  Random rng(1);
  try {
    PlaceObjects(objects, spec, rng);
    FAIL() << "expected too crowded";
  } catch (const std::runtime_error& e) {
    const std::string msg = e.what();
    EXPECT_NE(msg.find("could not place object"), std::string::npos) << msg;
    EXPECT_NE(msg.find("obj_id 3"), std::string::npos) << msg;
    EXPECT_NE(msg.find("after 50 tries"), std::string::npos) << msg;
  }
}

TEST(PlaceScene, DrawsModelsAndDistractorsAroundExplicitObjects) {
  const Scene s;
  SceneSpec spec;
  spec.models = {{1, "box", 1, "", {}}, {2, "sphere", 1, "", {}}, {5, "torus", 1, "", {}}};
  spec.distractors = {{"prism", 1, {}}};
  spec.objects = {{2, Rigid3(Eigen::Matrix3d::Identity(), {0, 0, 0.03})}};
  spec.placement.count = 6;
  spec.placement.obj_ids = {1, 5};
  spec.placement.num_distractors = 2;
  Random rng(3);
  const auto objs = PlaceScene(spec, {&s.box, &s.sphere, &s.torus}, {&s.prism}, rng);
  ASSERT_EQ(objs.size(), 9u);
  EXPECT_EQ(objs[0].obj_id, 2);
  std::vector<PlacementObject> placed;
  std::vector<Rigid3> poses;
  for (size_t i = 1; i < objs.size(); ++i) {
    if (i <= 6) {
      EXPECT_TRUE(objs[i].obj_id == 1 || objs[i].obj_id == 5);
      EXPECT_EQ(objs[i].distractor, -1);
      placed.push_back({objs[i].obj_id == 1 ? &s.box : &s.torus, objs[i].obj_id});
    } else {
      EXPECT_EQ(objs[i].obj_id, 0);
      EXPECT_EQ(objs[i].distractor, 0);
      placed.push_back({&s.prism, 0});
    }
    poses.push_back(objs[i].world_from_model);
  }
  ExpectValidLayout(placed, poses, spec.placement, {{&s.sphere, objs[0].world_from_model}});
}

// --- camera views --------------------------------------------------------------------------

const PinholeCamera kCam = PinholeCamera::FromHorizontalFov(60 * M_PI / 180, 640, 480);

Vector3d Eye(const Rigid3& cam_from_world) { return Inverse(cam_from_world).translation; }

void ExpectLooksAt(const Rigid3& pose, const Vector3d& target) {
  const Vector3d p = pose * target;
  ASSERT_GT(p.z(), 0);
  const Vector2d uv = kCam.Project(p);
  EXPECT_NEAR(uv.x(), kCam.cx, 1e-6);
  EXPECT_NEAR(uv.y(), kCam.cy, 1e-6);
  EXPECT_LT(RotationError(pose.rotation), 1e-9);
  // World +z points up in the image (negative image y).
  EXPECT_LT((pose.rotation * Vector3d::UnitZ()).y(), 0);
}

TEST(CameraViews, OrbitEquallySpacedAroundTarget) {
  CameraSpec spec;
  spec.mode = CameraMode::kOrbit;
  spec.target = {0.1, -0.05, 0.02};
  spec.radius = 0.8;
  spec.elevation_deg = 35;
  Random rng(1);
  const auto views = CameraViews(spec, 12, rng);
  ASSERT_EQ(views.size(), 12u);
  for (int i = 0; i < 12; ++i) {
    ExpectLooksAt(views[i], spec.target);
    const Vector3d d = Eye(views[i]) - spec.target;
    EXPECT_NEAR(d.norm(), 0.8, 1e-9);
    EXPECT_NEAR(std::asin(d.z() / d.norm()) * 180 / M_PI, 35, 1e-9);
    const double az = std::atan2(d.y(), d.x());
    EXPECT_NEAR(std::remainder(az - 2 * M_PI * i / 12, 2 * M_PI), 0, 1e-9);
  }
}

TEST(CameraViews, HemisphereWithinRanges) {
  CameraSpec spec;
  spec.mode = CameraMode::kHemisphere;
  spec.target = {0, 0.1, 0.05};
  spec.distance = {0.5, 0.9};
  spec.elevation_range_deg = {20, 60};
  Random rng(5);
  const auto views = CameraViews(spec, 200, rng);
  ASSERT_EQ(views.size(), 200u);
  int quadrant[4] = {0, 0, 0, 0};
  double lo = 1e9, hi = -1e9;
  for (const auto& v : views) {
    ExpectLooksAt(v, spec.target);
    const Vector3d d = Eye(v) - spec.target;
    EXPECT_GE(d.norm(), 0.5 - 1e-9);
    EXPECT_LE(d.norm(), 0.9 + 1e-9);
    const double el = std::asin(d.z() / d.norm()) * 180 / M_PI;
    EXPECT_GE(el, 20 - 1e-9);
    EXPECT_LE(el, 60 + 1e-9);
    lo = std::min(lo, el), hi = std::max(hi, el);
    ++quadrant[(d.x() >= 0) + 2 * (d.y() >= 0)];
  }
  for (int q : quadrant) EXPECT_GT(q, 20);
  EXPECT_LT(lo, 25);
  EXPECT_GT(hi, 55);
  Random again(5);
  const auto same = CameraViews(spec, 200, again);
  for (size_t i = 0; i < views.size(); ++i) EXPECT_EQ(views[i].Matrix(), same[i].Matrix());
}

TEST(CameraViews, JitterTiltsWithinCone) {
  CameraSpec spec;
  spec.mode = CameraMode::kOrbit;
  spec.jitter_deg = 4;
  Random rng(9);
  double largest = 0;
  for (const auto& v : CameraViews(spec, 100, rng)) {
    const Vector3d view = v.rotation.transpose() * Vector3d::UnitZ();
    const Vector3d to_target = (spec.target - Eye(v)).normalized();
    const double angle = std::acos(std::clamp(view.dot(to_target), -1.0, 1.0)) * 180 / M_PI;
    EXPECT_LE(angle, 4 + 1e-6);
    largest = std::max(largest, angle);
    EXPECT_NEAR((Eye(v) - spec.target).norm(), spec.radius, 1e-9);
  }
  EXPECT_GT(largest, 2);
}

TEST(CameraViews, ExplicitAsGiven) {
  CameraSpec spec;
  spec.mode = CameraMode::kExplicit;
  spec.cam_from_world = {LookAt({1, 0, 1}, {0, 0, 0}), LookAt({0, 1, 1}, {0, 0, 0})};
  Random rng(0);
  const auto views = CameraViews(spec, 2, rng);
  ASSERT_EQ(views.size(), 2u);
  EXPECT_EQ(views[1].Matrix(), spec.cam_from_world[1].Matrix());
  EXPECT_THROW(CameraViews(spec, 3, rng), std::invalid_argument);
}

}  // namespace
}  // namespace gtforge
