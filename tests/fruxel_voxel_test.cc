// Fruxel <-> Cartesian voxel conversion (libdata/fruxel_voxel.h): a known box against the analytic
// box, and fruxel -> voxel -> fruxel round trips of sliced meshes at equal resolution.
#include "libdata/fruxel_voxel.h"

#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <cmath>
#include <cstdio>

#include "render/fruxel_slicer.h"

namespace gtforge {
namespace {

// 320 x 240 image, f = 400 px, downsample 2: 160 x 120 columns. near 0.42, far 0.98, 160 slices:
// s_z = 3.5 mm, and the lateral column size at mid depth 0.7 m is 2 * 0.7 / 400 = 3.5 mm too,
// so voxels of 3.5 mm match the fruxel cells in x, y and z in the middle of the grid, where the
// test objects are.
FruxelGrid TestGrid() {
  FruxelGrid g;
  g.camera = PinholeCamera::FromK((Eigen::Matrix3d() << 400, 0, 159.5, 0, 400, 119.5, 0, 0, 1).finished(), 320, 240);
  g.downsample = 2;
  g.z_near = 0.42;
  g.z_far = 0.98;
  g.slices = 160;
  return g;
}

// An oriented box in the camera frame.
struct Box {
  Eigen::Matrix3d R = Eigen::AngleAxisd(0.5, Eigen::Vector3d(1, 2, 0.5).normalized()).toRotationMatrix();
  Eigen::Vector3d centre{0.0213, -0.0117, 0.7031}, half{0.041, 0.032, 0.026};
  Eigen::Vector3d Local(const Eigen::Vector3d& p) const { return R.transpose() * (p - centre); }
  bool Inside(const Eigen::Vector3d& p) const { return (Local(p).cwiseAbs() - half).maxCoeff() < 0; }
  double SurfaceDistance(const Eigen::Vector3d& p) const {
    const Eigen::Vector3d d = Local(p).cwiseAbs() - half;
    return d.maxCoeff() < 0 ? -d.maxCoeff() : d.cwiseMax(0).norm();
  }
  double Volume() const { return 8 * half.prod(); }
};

FruxelVolume AnalyticFruxels(const FruxelGrid& g, const Box& box) {
  FruxelVolume v;
  v.grid = g;
  v.labels.assign(g.cell_count(), 0);
  for (int j = 0; j < g.height(); ++j)
    for (int i = 0; i < g.width(); ++i)
      for (int k = 0; k < g.slices; ++k) v.at(i, j, k) = box.Inside(g.CellCentre(i, j, k));
  return v;
}

// Half the diagonal of the fruxel cell at depth z (a bound on |cell centre - any point of it|,
// with the cell's lateral size taken at its far face).
double HalfCellDiagonal(const FruxelGrid& g, double z) {
  const double a = FruxelColumnSize(g, z + g.slice_thickness());
  return 0.5 * std::sqrt(2 * a * a + g.slice_thickness() * g.slice_thickness());
}

TEST(FruxelVoxelTest, SliceScaleIsThePapersKAndItsCompoundingDrifts) {
  const FruxelGrid g = TestGrid();
  const double k = g.z_near / (g.z_near + g.slice_thickness());
  EXPECT_DOUBLE_EQ(FruxelSliceScale(g, 1), k);
  // Exact per-slice scales multiply to z_n / (z_n + n s_z); the constant k^n does not.
  double product = 1;
  for (int n = 1; n <= g.slices; ++n) product *= FruxelSliceScale(g, n);
  EXPECT_NEAR(product, g.z_near / g.z_far, 1e-12);
  const FruxelGrid paper = FruxelGrid::FromFov(2, 12, 128, 40 * M_PI / 180, 128);
  const double kp = FruxelSliceScale(paper, 1);
  EXPECT_NEAR(std::pow(kp, 128), 0.0075, 5e-4);
  double exact = 1;
  for (int n = 1; n <= 128; ++n) exact *= FruxelSliceScale(paper, n);
  EXPECT_NEAR(exact, 2.0 / 12.0, 1e-12);
  EXPECT_NEAR(DefaultVoxelSize(g), 0.0035, 1e-12);
}

TEST(FruxelVoxelTest, FrustumGridHoldsTheFrustum) {
  const FruxelGrid g = TestGrid();
  const VoxelGrid v = FrustumVoxelGrid(g, 0.007);  // any size: the box holds the frustum
  // Far corners of the image: (-0.5 - 159.5) / 400 * 0.98 = -0.392 .. +0.392 in x, +-0.294 in y.
  EXPECT_LE(v.origin.x(), -0.392);
  EXPECT_GE(v.origin.x() + v.nx * v.size, 0.392);
  EXPECT_LE(v.origin.y(), -0.294);
  EXPECT_GE(v.origin.y() + v.ny * v.size, 0.294);
  EXPECT_LE(v.origin.z(), 0.42);
  EXPECT_GE(v.origin.z() + v.nz * v.size, 0.98);
  EXPECT_LT(v.nx * v.size, 0.784 + 2 * 0.007 + 1e-9);
  int x, y, z;
  EXPECT_TRUE(v.Locate(Eigen::Vector3d(0, 0, 0.7), &x, &y, &z));
  EXPECT_FALSE(v.Locate(Eigen::Vector3d(0, 0, 5), &x, &y, &z));
  VoxelGrid bad = v;
  bad.size = 0;
  EXPECT_THROW(bad.Check(), std::invalid_argument);
  bad = v;
  bad.nz = 0;
  EXPECT_THROW(bad.Check(), std::invalid_argument);
}

TEST(FruxelVoxelTest, VoxelGridOfAKnownBoxMatchesTheAnalyticBox) {
  const FruxelGrid g = TestGrid();
  const Box box;
  const FruxelVolume f = AnalyticFruxels(g, box);
  for (double size : {0.0035, 0.0025, 0.005}) {
    const VoxelVolume v = FruxelToVoxels(f, FrustumVoxelGrid(g, size));
    long long on = 0, truth = 0, both = 0, either = 0, wrong = 0, wrong_far = 0;
    for (int y = 0; y < v.grid.ny; ++y)
      for (int x = 0; x < v.grid.nx; ++x)
        for (int z = 0; z < v.grid.nz; ++z) {
          const Eigen::Vector3d p = v.grid.Centre(x, y, z);
          const bool got = v.at(x, y, z) != 0, ref = box.Inside(p);
          on += got;
          truth += ref;
          both += got && ref;
          either += got || ref;
          if (got != ref) {
            ++wrong;
            // The voxel took the label of the fruxel cell holding its centre, whose own centre
            // is within half a cell diagonal: a disagreement means the box surface lies between.
            wrong_far += box.SurfaceDistance(p) > HalfCellDiagonal(g, p.z()) + 1e-9;
          }
        }
    const double iou = double(both) / either, volume = on * std::pow(size, 3);
    std::printf("voxel size %.4f m: %lld voxels occupied (analytic %lld), IoU %.4f, volume %.3e m^3 (box %.3e), "
                "%lld disagree, all within half a fruxel cell of the surface: %s\n",
                size, on, truth, iou, volume, box.Volume(), wrong, wrong_far == 0 ? "yes" : "no");
    EXPECT_EQ(wrong_far, 0) << size;
    EXPECT_GT(iou, 0.85) << size;
    EXPECT_NEAR(volume / box.Volume(), 1.0, 0.05) << size;
  }
}

TEST(FruxelVoxelTest, FruxelsOfAKnownVoxelBoxMatchTheAnalyticBox) {
  const FruxelGrid g = TestGrid();
  const Box box;
  VoxelVolume v;
  v.grid = FrustumVoxelGrid(g, 0.003);
  v.labels.assign(v.grid.voxel_count(), 0);
  for (int y = 0; y < v.grid.ny; ++y)
    for (int x = 0; x < v.grid.nx; ++x)
      for (int z = 0; z < v.grid.nz; ++z) v.labels[v.grid.Index(x, y, z)] = box.Inside(v.grid.Centre(x, y, z)) ? 7 : 0;
  const FruxelVolume f = VoxelsToFruxel(v, g);
  const double half_voxel_diagonal = 0.5 * std::sqrt(3.0) * v.grid.size;
  long long wrong = 0, wrong_far = 0, on = 0;
  for (int j = 0; j < g.height(); ++j)
    for (int i = 0; i < g.width(); ++i)
      for (int k = 0; k < g.slices; ++k) {
        const Eigen::Vector3d p = g.CellCentre(i, j, k);
        const uint16_t l = f.at(i, j, k);
        EXPECT_TRUE(l == 0 || l == 7);
        on += l != 0;
        if ((l != 0) != box.Inside(p)) {
          ++wrong;
          wrong_far += box.SurfaceDistance(p) > half_voxel_diagonal + 1e-9;
        }
      }
  EXPECT_GT(on, 1000);
  EXPECT_EQ(wrong_far, 0) << wrong << " cells disagree";
}

struct RoundTrip {
  long long occupied = 0, kept = 0, added = 0;
};

RoundTrip RoundTripCells(const FruxelVolume& f, double voxel_size) {
  const VoxelVolume v = FruxelToVoxels(f, FrustumVoxelGrid(f.grid, voxel_size));
  const FruxelVolume back = VoxelsToFruxel(v, f.grid);
  RoundTrip r;
  for (size_t c = 0; c < f.labels.size(); ++c) {
    r.occupied += f.labels[c] != 0;
    r.kept += f.labels[c] != 0 && back.labels[c] == f.labels[c];
    r.added += f.labels[c] == 0 && back.labels[c] != 0;
  }
  return r;
}

TEST(FruxelVoxelTest, SlicedMeshesSurviveFruxelVoxelFruxelAtEqualResolution) {
  const FruxelGrid g = TestGrid();
  const MeshLibrary library({MakeUvSphere(0.05f, 32, 64), MakeSubdividedBox(Eigen::Vector3f(0.08f, 0.06f, 0.05f), 4),
                             MakeTorus(0.04f, 0.015f, 48, 24)});
  const Eigen::Matrix3d r = Eigen::AngleAxisd(0.7, Eigen::Vector3d(1, 1, 0.3).normalized()).toRotationMatrix();
  const RayScene scene(library, {MeshInstance{0, Rigid3(Eigen::Matrix3d::Identity(), Eigen::Vector3d(-0.08, 0.01, 0.68))},
                                 MeshInstance{1, Rigid3(r, Eigen::Vector3d(0.07, -0.03, 0.74))},
                                 MeshInstance{2, Rigid3(r.transpose(), Eigen::Vector3d(0.0, 0.09, 0.70))}});
  const AllHitsScene all(scene);
  FruxelOptions o;
  o.labels = FruxelLabels::kInstance;
  o.threads = 2;
  const FruxelVolume f = SliceFruxels(all, g, o);
  // Voxels of the fruxel cell size at mid depth (3.5 mm in x, y and z): cells nearer than mid
  // depth are smaller than the voxels, so a few boundary cells there are lost; cells farther
  // away are larger and come back exactly.
  const RoundTrip mid = RoundTripCells(f, DefaultVoxelSize(g));
  // Voxels no larger than the smallest cell the objects occupy (lateral 2 * 0.63 / 400 = 3.15 mm
  // at the nearest object surface): exact.
  const RoundTrip fine = RoundTripCells(f, 0.0028);
  std::printf("fruxel -> voxel (3.5 mm) -> fruxel: %lld of %lld occupied cells kept with their label (%.4f), %lld added\n",
              mid.kept, mid.occupied, double(mid.kept) / mid.occupied, mid.added);
  std::printf("fruxel -> voxel (2.8 mm) -> fruxel: %lld of %lld occupied cells kept with their label (%.4f), %lld added\n",
              fine.kept, fine.occupied, double(fine.kept) / fine.occupied, fine.added);
  ASSERT_GT(mid.occupied, 20000);
  EXPECT_GE(double(mid.kept) / mid.occupied, 0.99);
  EXPECT_EQ(fine.kept, fine.occupied);
  EXPECT_EQ(fine.added, 0);
}

TEST(FruxelVoxelTest, PointsOutsideTheFrustumAreEmpty) {
  const FruxelGrid g = TestGrid();
  FruxelVolume f;
  f.grid = g;
  f.labels.assign(g.cell_count(), 1);  // everything occupied
  VoxelGrid vg = FrustumVoxelGrid(g, 0.02);  // coarse: only the frustum's edges matter
  const VoxelVolume v = FruxelToVoxels(f, vg);
  long long on = 0, inside = 0;
  for (int y = 0; y < vg.ny; ++y)
    for (int x = 0; x < vg.nx; ++x)
      for (int z = 0; z < vg.nz; ++z) {
        int i, j, k;
        const bool in = LocateFruxel(g, vg.Centre(x, y, z), &i, &j, &k);
        inside += in;
        on += v.at(x, y, z) != 0;
        EXPECT_EQ(v.at(x, y, z) != 0, in);
      }
  EXPECT_GT(inside, 0);
  EXPECT_LT(on, static_cast<long long>(vg.voxel_count()));  // the box's corners lie outside the frustum
  FruxelVolume wrong = f;
  wrong.labels.pop_back();
  EXPECT_THROW(FruxelToVoxels(wrong, vg), std::invalid_argument);
}

}  // namespace
}  // namespace gtforge
