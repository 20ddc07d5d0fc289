// gtforge eval voxel: IoU per label by hand, surface cells and distances against brute force, and
// the pipeline on npy files (thresholds, folders, refusals).
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <random>
#include <string>
#include <vector>

#include "formats/npy.h"
#include "libdata/volume_eval.h"
#include "tests/test_util.h"
#include "tools/pipelines/eval_voxel.h"
#include "tools/pipelines/usage_error.h"

namespace gtforge {
namespace {

namespace fs = std::filesystem;
using testing::ErrorOf;
using testing::TempDir;

FruxelGrid SmallGrid(int w, int h, int d) {
  FruxelGrid g;
  g.z_near = 0.5;
  g.z_far = 1.0;
  g.slices = d;
  g.camera = PinholeCamera::FromK((Eigen::Matrix3d() << 50, 0, (w - 1) / 2.0, 0, 50, (h - 1) / 2.0, 0, 0, 1).finished(), w, h);
  return g;
}

TEST(VolumeEval, PerLabelIouByHand) {
  const std::vector<uint16_t> gt{0, 1, 1, 2, 2, 0, 3};
  const std::vector<uint16_t> pred{1, 1, 0, 2, 0, 2, 0};
  const auto r = PerLabelIou(gt, pred);
  ASSERT_EQ(r.size(), 3u);
  EXPECT_EQ(r[0].label, 1);
  EXPECT_EQ(r[0].intersection, 1);
  EXPECT_EQ(r[0].union_cells, 3);
  EXPECT_DOUBLE_EQ(r[0].iou, 1.0 / 3);
  EXPECT_DOUBLE_EQ(r[1].iou, 1.0 / 3);
  EXPECT_EQ(r[2].label, 3);  // in the GT only: IoU 0
  EXPECT_EQ(r[2].gt_cells, 1);
  EXPECT_DOUBLE_EQ(r[2].iou, 0);
}

TEST(VolumeEval, SurfaceCellsOfASolidBlockAreAllButItsInterior) {
  const FruxelGrid g = SmallGrid(5, 5, 5);
  std::vector<uint8_t> occ(g.cell_count(), 0);
  for (int j = 1; j < 4; ++j)
    for (int i = 1; i < 4; ++i)
      for (int k = 1; k < 4; ++k) occ[g.Index(i, j, k)] = 1;
  const auto s = SurfaceCellCentres(g, occ);
  EXPECT_EQ(s.size(), 26u);  // 27 cells, the centre one has six occupied neighbours
  for (const auto& p : s) EXPECT_GT((p - g.CellCentre(2, 2, 2)).norm(), 1e-9);
  // A block touching the grid's border: its cells on the border are surface too.
  std::vector<uint8_t> full(g.cell_count(), 1);
  EXPECT_EQ(SurfaceCellCentres(g, full).size(), 125u - 27u);
}

TEST(VolumeEval, SurfaceDistanceMatchesBruteForce) {
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> u(-1, 1);
  std::vector<Eigen::Vector3d> a(300), b(200);
  for (auto& p : a) p = {u(rng), u(rng), u(rng)};
  for (auto& p : b) p = {u(rng) + 0.3, u(rng), u(rng)};
  const auto mean_nearest = [](const std::vector<Eigen::Vector3d>& from, const std::vector<Eigen::Vector3d>& to) {
    double sum = 0;
    for (const auto& p : from) {
      double best = INFINITY;
      for (const auto& q : to) best = std::min(best, (p - q).norm());
      sum += best;
    }
    return sum / from.size();
  };
  const SurfaceDistance d = MeanSurfaceDistance(a, b);
  EXPECT_NEAR(d.pred_to_gt, mean_nearest(a, b), 1e-12);
  EXPECT_NEAR(d.gt_to_pred, mean_nearest(b, a), 1e-12);
  EXPECT_NEAR(d.symmetric, 0.5 * (d.pred_to_gt + d.gt_to_pred), 1e-15);
  EXPECT_TRUE(std::isnan(MeanSurfaceDistance({}, b).symmetric));
}

// A slab of slices [k0, k1) over every column, as '|u1'.
std::vector<uint8_t> Slab(const FruxelGrid& g, int k0, int k1) {
  std::vector<uint8_t> v(g.cell_count(), 0);
  for (int j = 0; j < g.height(); ++j)
    for (int i = 0; i < g.width(); ++i)
      for (int k = k0; k < k1; ++k) v[g.Index(i, j, k)] = 1;
  return v;
}

TEST(EvalVoxel, ThresholdsProbabilitiesAndMeasuresTheShiftedSlab) {
  TempDir dir;
  const FruxelGrid g = SmallGrid(8, 6, 20);
  const std::vector<uint8_t> gt = Slab(g, 5, 10);
  // Prediction: the slab one slice deeper, as probabilities 0.9 inside, 0.3 outside, 0.5 exactly
  // on slice 15 (occupied at threshold 0.5: p >= t).
  const std::vector<uint8_t> deeper = Slab(g, 6, 11);
  std::vector<float> p(g.cell_count());
  for (size_t c = 0; c < p.size(); ++c) p[c] = deeper[c] ? 0.9f : 0.3f;
  for (int j = 0; j < g.height(); ++j)
    for (int i = 0; i < g.width(); ++i) p[g.Index(i, j, 15)] = 0.5f;
  const std::vector<size_t> shape{size_t(g.height()), size_t(g.width()), size_t(g.slices)};
  WriteNpy(dir / "gt.npy", NpyDtype::kU1, shape, gt.data(), gt.size());
  WriteNpy(dir / "pred.npy", NpyDtype::kF4, shape, p.data(), p.size() * 4);
  EvalVoxelOptions o;
  o.gt = dir / "gt.npy";
  o.pred = dir / "pred.npy";
  o.grid.K = {50, 50, 3.5, 2.5};
  o.grid.z_near = 0.5;
  o.grid.z_far = 1.0;
  o.output = dir / "out";
  const EvalVoxelReport r = RunEvalVoxel(o);
  ASSERT_EQ(r.volumes.size(), 1u);
  EXPECT_EQ(r.mode, "occupancy");
  const long long cols = 8 * 6;
  // GT 5 slices, prediction 6 (5 shifted + slice 15); overlap 4 slices.
  ASSERT_EQ(r.volumes[0].iou.size(), 1u);
  EXPECT_EQ(r.volumes[0].iou[0].intersection, 4 * cols);
  EXPECT_EQ(r.volumes[0].iou[0].union_cells, 7 * cols);
  EXPECT_DOUBLE_EQ(r.mean_iou, 4.0 / 7);
  // Surface distance against a brute force over the same surface cells.
  std::vector<uint8_t> pred_occ(p.size());
  for (size_t c = 0; c < p.size(); ++c) pred_occ[c] = p[c] >= 0.5f;
  const SurfaceDistance expect = MeanSurfaceDistance(SurfaceCellCentres(g, pred_occ), SurfaceCellCentres(g, gt));
  EXPECT_NEAR(r.volumes[0].surface.symmetric, expect.symmetric, 1e-12);
  EXPECT_GT(expect.symmetric, 0.5 * g.slice_thickness());
  EXPECT_TRUE(fs::exists(dir / "out/scores.json"));
  EXPECT_TRUE(fs::exists(dir / "out/volumes.csv"));
  // The same volumes at threshold 0.95: nothing predicted, IoU 0, no surface to measure.
  o.threshold = 0.95;
  o.output.clear();
  const EvalVoxelReport none = RunEvalVoxel(o);
  EXPECT_DOUBLE_EQ(none.mean_iou, 0);
  EXPECT_EQ(none.surface_volumes, 0);
}

TEST(EvalVoxel, LabelVolumesAreComparedLabelByLabelInFolders) {
  TempDir dir;
  const std::vector<size_t> shape{2, 2, 3};
  const std::vector<uint16_t> gt{0, 1, 1, 2, 2, 2, 0, 0, 0, 0, 3, 3};
  const std::vector<uint16_t> pred{0, 1, 2, 2, 2, 0, 0, 0, 0, 0, 3, 3};
  fs::create_directories(dir / "gt/s0");
  fs::create_directories(dir / "pred/s0");
  WriteNpy(dir / "gt/s0/0.npy", NpyDtype::kU2, shape, gt.data(), gt.size() * 2);
  WriteNpy(dir / "pred/s0/0.npy", NpyDtype::kU2, shape, pred.data(), pred.size() * 2);
  EvalVoxelOptions o;
  o.gt = dir / "gt";
  o.pred = dir / "pred";
  o.surface = false;
  const EvalVoxelReport r = RunEvalVoxel(o);
  EXPECT_EQ(r.mode, "labels");
  ASSERT_EQ(r.label_mean_iou.size(), 3u);
  EXPECT_DOUBLE_EQ(r.label_mean_iou.at(1), 0.5);      // {1, 2} vs {1}
  EXPECT_DOUBLE_EQ(r.label_mean_iou.at(2), 2.0 / 4);  // {3, 4, 5} vs {2, 3, 4}
  EXPECT_DOUBLE_EQ(r.label_mean_iou.at(3), 1.0);
  EXPECT_DOUBLE_EQ(r.mean_iou, (0.5 + 0.5 + 1.0) / 3);
  // A GT volume without its prediction, and a shape mismatch: named errors.
  WriteNpy(dir / "gt/s0/1.npy", NpyDtype::kU2, shape, gt.data(), gt.size() * 2);
  EXPECT_NE(ErrorOf([&] { RunEvalVoxel(o); }).find((dir / "pred/s0/1.npy").string() + ": missing"), std::string::npos);
  WriteNpy(dir / "pred/s0/1.npy", NpyDtype::kU2, {2, 3, 2}, pred.data(), pred.size() * 2);
  const std::string msg = ErrorOf([&] { RunEvalVoxel(o); });
  EXPECT_NE(msg.find("shape (2, 3, 2) differs from the ground truth's (2, 2, 3)"), std::string::npos) << msg;
  // The surface distance of volumes outside a scene folder needs the grid's camera.
  fs::remove(dir / "gt/s0/1.npy");
  o.surface = true;
  EXPECT_THROW(RunEvalVoxel(o), UsageError);
  EXPECT_NE(ErrorOf([&] { RunEvalVoxel(o); }).find("or --no-surface for IoU only"), std::string::npos);
}

}  // namespace
}  // namespace gtforge
