// All-hits ray queries on a subdivided cube: rays aimed exactly through vertices and edges must
// give balanced crossings and the exact analytic inside interval.
#include "render/all_hits.h"

#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <algorithm>
#include <map>
#include <limits>

#include "libdata/mesh.h"

namespace gtforge {
namespace {

constexpr float kHalf = 0.1f;  // cube half size [m]

// Slab intersection of the ray with the axis-aligned cube [-kHalf, kHalf]^3 in model space.
// *on_face: the ray lies in the plane of a face (either answer is right there).
bool SlabInterval(const Rigid3& world_from_model, const Eigen::Vector3d& o_w, const Eigen::Vector3d& d_w,
                  double* t0, double* t1, bool* on_face) {
  *on_face = false;
  const Rigid3 m = Inverse(world_from_model);
  const Eigen::Vector3d o = m * o_w, d = m.rotation * d_w;
  double lo = -std::numeric_limits<double>::infinity(), hi = std::numeric_limits<double>::infinity();
  for (int k = 0; k < 3; ++k) {
    if (d[k] == 0) {
      if (std::abs(o[k]) > kHalf + 1e-6) return false;
      *on_face = *on_face || std::abs(o[k]) >= kHalf - 1e-6;
      continue;
    }
    double a = (-kHalf - o[k]) / d[k], b = (kHalf - o[k]) / d[k];
    if (a > b) std::swap(a, b);
    lo = std::max(lo, a);
    hi = std::min(hi, b);
  }
  *t0 = std::max(lo, 0.0);
  *t1 = hi;
  return hi >= *t0;
}

struct CubeScene {
  Rigid3 pose;
  MeshLibrary library;
  RayScene scene;
  AllHitsScene all;
  CubeScene(const Rigid3& p, int n)
      : pose(p),
        library({MakeSubdividedBox(Eigen::Vector3f::Constant(2 * kHalf), n)}),
        scene(library, {MeshInstance{0, p}}),
        all(scene) {}
};

// What the analytic slab test says a ray does with the cube.
enum class RayKind { kMiss, kTouch, kOnFace, kThrough };

// Checks one ray: balanced, at most one interval, equal to the slab interval (or a touch), and
// returns its kind. check_even: every merged crossing must pair up (not for silhouette grazes,
// see all_hits.h).
RayKind ExpectExact(const CubeScene& s, const Eigen::Vector3d& o, const Eigen::Vector3d& d, bool check_even) {
  AllHits hits;
  s.all.Query(o.cast<float>(), d.cast<float>(), 0.f, std::numeric_limits<float>::infinity(), &hits);
  EXPECT_TRUE(hits.unbalanced_instances.empty()) << "o " << o.transpose() << " d " << d.transpose();
  int enter = 0, leave = 0;
  for (const auto& c : hits.crossings) (c.entering ? enter : leave)++;
  if (check_even) {
    EXPECT_EQ(enter, leave) << "odd crossings for o " << o.transpose() << " d " << d.transpose();
  }
  double t0, t1;
  bool on_face;
  const bool slab = SlabInterval(s.pose, o, d, &t0, &t1, &on_face);
  std::vector<InsideInterval> real;
  for (const auto& iv : hits.intervals)
    if (iv.t_out > iv.t_in) real.push_back(iv);
  if (slab && on_face) {  // nothing, or the whole face segment
    if (real.empty()) return RayKind::kOnFace;
    EXPECT_EQ(real.size(), 1u);
    EXPECT_NEAR(real[0].t_in, t0, 2e-6 * (1 + t0));
    EXPECT_NEAR(real[0].t_out, t1, 2e-6 * (1 + t1));
    return RayKind::kOnFace;
  }
  if (!slab || t1 - t0 < 1e-6) {  // miss or a touch of an edge/vertex
    for (const auto& iv : real) EXPECT_LT(iv.t_out - iv.t_in, 1e-5) << "touch gave a long interval";
    return slab ? RayKind::kTouch : RayKind::kMiss;
  }
  EXPECT_EQ(real.size(), 1u) << "o " << o.transpose() << " d " << d.transpose() << " raw hits " << hits.raw_hits;
  if (real.size() == 1) {
    EXPECT_NEAR(real[0].t_in, t0, 2e-6 * (1 + t0));
    EXPECT_NEAR(real[0].t_out, t1, 2e-6 * (1 + t1));
  }
  return RayKind::kThrough;
}

TEST(AllHitsTest, AxisRaysThroughVerticesAndEdgesOfSubdividedCube) {
  const CubeScene s(Rigid3(Eigen::Matrix3d::Identity(), Eigen::Vector3d(0, 0, 1)), 4);
  std::map<RayKind, int> kinds;
  // Grid lines at multiples of 0.05 (n = 4 over 0.2 m); 0.025 steps hit quad diagonals and edges.
  for (int a = -5; a <= 5; ++a)
    for (int b = -5; b <= 5; ++b) ++kinds[ExpectExact(s, {0.025 * a, 0.025 * b, 0}, {0, 0, 1}, true)];
  // |a|, |b| <= 3: through the cube (7 x 7); |a| or |b| = 4 (the rest of 9 x 9): along a side
  // face; |a| or |b| = 5: outside. An axis ray never merely touches the cube.
  EXPECT_EQ(kinds[RayKind::kThrough], 49);
  EXPECT_EQ(kinds[RayKind::kOnFace], 32);
  EXPECT_EQ(kinds[RayKind::kMiss], 40);
  EXPECT_EQ(kinds[RayKind::kTouch], 0);
}

TEST(AllHitsTest, PerspectiveRaysThroughEveryVertexOfRotatedCube) {
  const Eigen::Matrix3d r = Eigen::AngleAxisd(0.7, Eigen::Vector3d(1, 2, 3).normalized()).toRotationMatrix();
  const CubeScene s(Rigid3(r, Eigen::Vector3d(0.05, -0.03, 0.8)), 5);
  int touches = 0;
  auto check = [&](const Eigen::Vector3d& p) {
    touches += ExpectExact(s, Eigen::Vector3d::Zero(), p / p.z(), false) == RayKind::kTouch;
  };
  const TriangleMesh& m = s.library.mesh(0);
  for (const auto& v : m.vertices) {
    const Eigen::Vector3d p = s.pose * v.cast<double>();
    check(p);
  }
  // And through the midpoints of every triangle edge (shared edges and quad diagonals).
  for (const auto& f : m.faces) {
    for (int k = 0; k < 3; ++k) {
      const Eigen::Vector3d p = s.pose * (0.5 * (m.vertices[f[k]] + m.vertices[f[(k + 1) % 3]])).cast<double>();
      check(p);
    }
  }
  EXPECT_GT(touches, 0);  // some rays graze the silhouette: they must not open an interval
}

TEST(AllHitsTest, OriginInsideGivesIntervalFromZero) {
  const CubeScene s(Rigid3(), 4);
  AllHits hits;
  s.all.Query(Eigen::Vector3f::Zero(), Eigen::Vector3f(0.3f, 0.2f, 1.f), 0.f, 10.f, &hits);
  ASSERT_EQ(hits.intervals.size(), 1u);
  EXPECT_EQ(hits.intervals[0].t_in, 0.f);
  EXPECT_NEAR(hits.intervals[0].t_out, kHalf, 1e-6);
  EXPECT_TRUE(hits.unbalanced_instances.empty());
}

TEST(AllHitsTest, OpenSurfaceIsUnbalanced) {
  const MeshLibrary library({MakePlane(1, 1)});
  const RayScene scene(library, {MeshInstance{0, Rigid3(Eigen::Matrix3d::Identity(), Eigen::Vector3d(0, 0, 1))}});
  const AllHitsScene all(scene);
  AllHits hits;
  // From above, the plane's +z normal makes the hit an entering crossing that nothing closes.
  all.Query(Eigen::Vector3f(0, 0, 2), Eigen::Vector3f(0.1f, 0.3f, -1.f), 0.f, 10.f, &hits);  // off the diagonal
  ASSERT_EQ(hits.crossings.size(), 1u);
  EXPECT_TRUE(hits.crossings[0].entering);
  EXPECT_TRUE(hits.intervals.empty());
  ASSERT_EQ(hits.unbalanced_instances.size(), 1u);
}

TEST(AllHitsTest, TwoInstancesKeepSeparateIntervals) {
  const MeshLibrary library({MakeSubdividedBox(Eigen::Vector3f::Constant(0.2f), 4)});
  // Two overlapping cubes on the z axis: [0.9, 1.1] and [1.0, 1.2].
  const RayScene scene(library, {MeshInstance{0, Rigid3(Eigen::Matrix3d::Identity(), Eigen::Vector3d(0, 0, 1))},
                                 MeshInstance{0, Rigid3(Eigen::Matrix3d::Identity(), Eigen::Vector3d(0, 0, 1.1))}});
  const AllHitsScene all(scene);
  AllHits hits;
  all.Query(Eigen::Vector3f(0.01f, 0.02f, 0), Eigen::Vector3f::UnitZ(), 0.f, 10.f, &hits);
  ASSERT_EQ(hits.intervals.size(), 2u);
  EXPECT_EQ(hits.intervals[0].instance, 0);
  EXPECT_NEAR(hits.intervals[0].t_in, 0.9, 1e-6);
  EXPECT_NEAR(hits.intervals[0].t_out, 1.1, 1e-6);
  EXPECT_EQ(hits.intervals[1].instance, 1);
  EXPECT_NEAR(hits.intervals[1].t_in, 1.0, 1e-6);
  EXPECT_NEAR(hits.intervals[1].t_out, 1.2, 1e-6);
}

}  // namespace
}  // namespace gtforge
