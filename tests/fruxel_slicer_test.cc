// Fruxel slicing against independent references: CGAL point-in-mesh at the cell centres, the
// renderer's depth and instance maps at the column centres.
#include "render/fruxel_slicer.h"

#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <cstdio>

#include "annotate/mesh_closure.h"
#include "formats/mesh_io.h"
#include "libdata/fruxel_convert.h"
#include "render/renderer.h"
#include "test_util.h"

namespace gtforge {
namespace {

FruxelGrid SampleGrid(int downsample, int slices) {
  FruxelGrid g;
  g.camera = PinholeCamera::FromK((Eigen::Matrix3d() << 572.4, 0, 319.5, 0, 572.4, 239.5, 0, 0, 1).finished(), 640, 480);
  g.z_near = 0.3;
  g.z_far = 1.5;
  g.slices = slices;
  g.downsample = downsample;
  return g;
}

Rigid3 Pose(double angle, const Eigen::Vector3d& axis, const Eigen::Vector3d& t) {
  return Rigid3(Eigen::AngleAxisd(angle, axis.normalized()).toRotationMatrix(), t);
}

// Scales `m` so that its largest extent is `size` metres (the sample meshes are a few cm).
TriangleMesh Sized(TriangleMesh m, float size) {
  m.Scale(size / (m.Max() - m.Min()).maxCoeff());
  return m;
}

struct Agreement {
  long long cells = 0, agree = 0, occupied_ref = 0, occupied = 0, missed = 0;  // missed: ref && !got
  double fraction() const { return double(agree) / cells; }
};

Agreement CompareWithCgal(const TriangleMesh& mesh, const Rigid3& cam_from_model, const FruxelGrid& grid,
                          FruxelOptions::ZTest z) {
  const MeshLibrary library({mesh});
  const RayScene scene(library, {MeshInstance{0, cam_from_model}});
  const AllHitsScene all(scene);
  FruxelOptions o;
  o.z_test = z;
  o.threads = 2;
  FruxelStats stats;
  const FruxelVolume v = SliceFruxels(all, grid, o, &stats);
  EXPECT_EQ(stats.unbalanced_rays.at(0), 0) << mesh.name;
  const PointInMesh inside(mesh);
  const Rigid3 model_from_cam = Inverse(cam_from_model);
  Agreement a;
  for (int j = 0; j < grid.height(); ++j)
    for (int i = 0; i < grid.width(); ++i)
      for (int k = 0; k < grid.slices; ++k) {
        const bool ref = inside.Inside(model_from_cam * grid.CellCentre(i, j, k));
        const bool got = v.at(i, j, k) != 0;
        ++a.cells;
        a.agree += ref == got;
        a.occupied_ref += ref;
        a.occupied += got;
        a.missed += ref && !got;
      }
  std::printf("%s z-test %s: %lld/%lld cells agree (%.5f), occupied ref %lld got %lld\n", mesh.name.c_str(),
              z == FruxelOptions::ZTest::kOverlap ? "overlap" : "midpoint", a.agree, a.cells, a.fraction(),
              a.occupied_ref, a.occupied);
  return a;
}

std::vector<TriangleMesh> TestMeshes() {
  const auto dir = testing::SourceDir() / "samples" / "models";
  std::vector<TriangleMesh> m;
  m.push_back(Sized(MakeSubdividedBox(Eigen::Vector3f(0.2f, 0.15f, 0.1f), 4), 0.3f));
  for (const char* name : {"torus.ply", "sphere.ply", "cone.ply", "box.obj"})
    m.push_back(Sized(LoadMesh(dir / name), 0.3f));
  return m;
}

TEST(FruxelSlicerTest, MatchesCgalPointInMeshAtCellCentres) {
  const FruxelGrid grid = SampleGrid(8, 64);  // 80 x 60 x 64
  const Rigid3 pose = Pose(0.6, {1, -2, 0.5}, {0.02, -0.01, 0.8});
  for (const TriangleMesh& m : TestMeshes()) {
    ASSERT_TRUE(CheckMeshClosure(m).bounds_volume) << m.name << ": " << CheckMeshClosure(m).reason;
    const Agreement mid = CompareWithCgal(m, pose, grid, FruxelOptions::ZTest::kMidpoint);
    EXPECT_GE(mid.fraction(), 0.9999) << m.name;
    EXPECT_GT(mid.occupied_ref, 1000) << m.name << ": the test object must fill many cells";
    // The overlap rule also marks the partly filled cells where a surface crosses a slice, which
    // the centre test calls empty: about 2 cells per column crossing the object (0.1-0.2% of all
    // cells here). It must miss no inside centre.
    const Agreement overlap = CompareWithCgal(m, pose, grid, FruxelOptions::ZTest::kOverlap);
    EXPECT_GE(overlap.fraction(), 0.995) << m.name;
    EXPECT_LE(overlap.missed, overlap.cells / 100000) << m.name;
    EXPECT_GE(overlap.occupied, mid.occupied) << m.name << ": overlap marks a superset";
  }
}

TEST(FruxelSlicerTest, SubdividedCubeThroughVerticesMatchesCgal) {
  // Downsample 1 on a 40 x 40 square camera whose column rays pass exactly through the cube's
  // front-face grid vertices and edges (cube face at z = 0.5, grid step 0.025 m, 0.5 px).
  FruxelGrid g;
  g.camera.fx = g.camera.fy = 20.0;  // u - cx = 20 x / z: at z = 0.5, 1 px = 0.025 m = one grid step
  g.camera.cx = g.camera.cy = 19.0;
  g.camera.width = g.camera.height = 40;
  g.z_near = 0.4;
  g.z_far = 0.8;
  g.slices = 40;
  const TriangleMesh cube = MakeSubdividedBox(Eigen::Vector3f::Constant(0.2f), 8);
  const Rigid3 pose(Eigen::Matrix3d::Identity(), Eigen::Vector3d(0, 0, 0.6));
  const Agreement mid = CompareWithCgal(cube, pose, g, FruxelOptions::ZTest::kMidpoint);
  EXPECT_GE(mid.fraction(), 0.999);
  EXPECT_GT(mid.occupied_ref, 0);
}

struct SampleScene {
  MeshLibrary library;
  RayScene scene;
  AllHitsScene all;
  explicit SampleScene(std::vector<TriangleMesh> meshes)
      : library(std::move(meshes)),
        scene(library, {MeshInstance{0, Pose(0.3, {1, 0, 0}, {-0.15, -0.05, 0.7})},
                        MeshInstance{1, Pose(1.0, {0, 1, 1}, {0.12, 0.08, 0.9})},
                        MeshInstance{2, Pose(-0.4, {1, 1, 0}, {0.05, -0.1, 0.6})},
                        MeshInstance{3, Pose(2.0, {0, 0, 1}, {0.0, 0.12, 1.1})},
                        MeshInstance{4, Pose(0.2, {0, 1, 0}, {-0.2, 0.15, 1.0})}}),
        all(scene) {}
};

std::vector<TriangleMesh> SceneMeshes() {
  auto m = TestMeshes();
  for (auto& x : m) x = Sized(std::move(x), 0.15f);
  return m;
}

TEST(FruxelSlicerTest, DepthAndSilhouetteMatchRenderer) {
  const SampleScene s(SceneMeshes());
  for (int f : {4, 5}) {
    const FruxelGrid grid = SampleGrid(f, 128);
    FruxelOptions o;
    o.labels = FruxelLabels::kInstance;
    o.threads = 2;
    const FruxelVolume v = SliceFruxels(s.all, grid, o);
    RenderOptions ro;
    ro.rgb = false;
    const FrameBuffers fb = RenderFrame(s.scene, grid.ColumnCamera(), Rigid3(), ro);
    const ImageF depth = FruxelDepth(v);
    const Image8 sil = FruxelSilhouette(v);
    const ImageI front = FruxelFrontLabel(v);
    long long cols = 0, depth_ok = 0, sil_ok = 0, label_ok = 0, hit = 0;
    for (int j = 0; j < grid.height(); ++j)
      for (int i = 0; i < grid.width(); ++i) {
        ++cols;
        const bool r = fb.instance.at(i, j) >= 0;
        hit += r;
        sil_ok += sil.at(i, j) == (r ? 1 : 0);
        label_ok += front.at(i, j) == fb.instance.at(i, j) + 1;
        depth_ok += r ? std::abs(depth.at(i, j) - fb.depth.at(i, j)) <= grid.slice_thickness() : depth.at(i, j) == 0;
      }
    std::printf("downsample %d: %lld columns, %lld hit; depth ok %lld, silhouette ok %lld, front label ok %lld\n", f,
                cols, hit, depth_ok, sil_ok, label_ok);
    EXPECT_GT(hit, cols / 20);
    EXPECT_GE(depth_ok, 0.995 * cols);
    EXPECT_GE(sil_ok, cols - 2) << "silhouette must equal the rendered mask (2 grazing columns tolerated)";
    EXPECT_GE(label_ok, cols - 2);
  }
}

TEST(FruxelSlicerTest, DeterministicOverThreadsAndSupersampleRules) {
  const SampleScene s(SceneMeshes());
  const FruxelGrid grid = SampleGrid(8, 64);
  FruxelOptions o;
  o.labels = FruxelLabels::kInstance;
  o.threads = 1;
  const FruxelVolume a = SliceFruxels(s.all, grid, o);
  o.threads = 3;
  EXPECT_EQ(SliceFruxels(s.all, grid, o).labels, a.labels);
  // Supersample with S = 1 is the centre rule only for odd downsample (same ray); S x S fractions
  // are 0 or 255 where all sub-rays agree and the thresholded labels are a close match.
  o.rule = FruxelOptions::Rule::kSupersample;
  o.samples = 3;
  const FruxelVolume ss = SliceFruxels(s.all, grid, o);
  o.store_fraction = true;
  const FruxelVolume fr = SliceFruxels(s.all, grid, o);
  EXPECT_EQ(fr.kind, FruxelLabels::kFraction);
  long long differ = 0, occupied = 0, partial = 0;
  for (size_t c = 0; c < a.labels.size(); ++c) {
    differ += (a.labels[c] != 0) != (ss.labels[c] != 0);
    occupied += a.labels[c] != 0;
    partial += fr.labels[c] > 0 && fr.labels[c] < 255;
    EXPECT_EQ(ss.labels[c] != 0, fr.labels[c] >= 128) << "threshold 0.5 = fraction >= 4.5 / 9";
    if (HasFailure()) break;
  }
  EXPECT_GT(partial, 0);
  EXPECT_LT(differ, occupied / 10);
}

TEST(FruxelSlicerTest, RejectsBadGrids) {
  const SampleScene s(SceneMeshes());
  FruxelGrid g = SampleGrid(4, 16);
  g.z_near = 1.5;
  EXPECT_THROW(SliceFruxels(s.all, g, {}), std::invalid_argument);
  g = SampleGrid(4, 16);
  g.slices = 0;
  EXPECT_THROW(SliceFruxels(s.all, g, {}), std::invalid_argument);
  g = SampleGrid(7, 16);
  try {
    SliceFruxels(s.all, g, {});
    ADD_FAILURE() << "downsample 7 of 640x480 must fail";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("does not divide"), std::string::npos) << e.what();
  }
}

TEST(FruxelSlicerTest, OpenMeshIsReportedByName) {
  const auto path = testing::AssimpModelsDir() / "STL" / "sphereWithHole.stl";
  ASSERT_TRUE(std::filesystem::exists(path)) << path << ": scripts/install-deps.sh installs assimp-testmodels";
  const TriangleMesh m = LoadMesh(path);
  const MeshClosure c = CheckMeshClosure(m);
  EXPECT_FALSE(c.bounds_volume);
  EXPECT_NE(c.reason.find("open"), std::string::npos) << c.reason;
  for (const TriangleMesh& closed : TestMeshes()) EXPECT_TRUE(CheckMeshClosure(closed).bounds_volume) << closed.name;
}

}  // namespace
}  // namespace gtforge
