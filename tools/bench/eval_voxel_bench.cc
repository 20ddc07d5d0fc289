// gtforge bench eval-voxel: the metrics of `gtforge eval voxel` (libdata/volume_eval.h) on a
// random fruxel volume pair, each beside a straightforward naive loop of the same metric in the
// same run: per-label IoU against one full pass per label, the symmetric mean surface distance
// (k-d tree) against brute-force nearest neighbours over every surface-cell pair.
#include <cmath>
#include <cstdio>
#include <limits>
#include <map>
#include <memory>
#include <random>

#include "libdata/volume_eval.h"
#include "tools/bench/bench_timing.h"
#include "tools/bench/benches.h"

namespace gtforge {

namespace {

struct EvalVoxelBenchArgs {
  int width = 128, height = 96, slices = 128, objects = 6, repeats = 5;
};

// GT: `objects` balls in camera space labelled 1..n; prediction: the same balls moved by up to
// 1 cm and scaled by up to 10 %.
void RandomVolumes(const EvalVoxelBenchArgs& a, const FruxelGrid& grid, std::vector<uint16_t>& gt,
                   std::vector<uint16_t>& pred) {
  std::mt19937 rng(4);
  std::uniform_real_distribution<double> u(-1, 1);
  gt.assign(grid.cell_count(), 0);
  pred.assign(grid.cell_count(), 0);
  for (int o = 1; o <= a.objects; ++o) {
    const double z = 0.6 + 0.3 * (u(rng) + 1);
    const Eigen::Vector3d c(0.25 * z * u(rng), 0.2 * z * u(rng), z), shift(0.01 * u(rng), 0.01 * u(rng), 0.01 * u(rng));
    const double r = 0.05 + 0.03 * (u(rng) + 1), rp = r * (1 + 0.1 * u(rng));
    for (int j = 0; j < grid.height(); ++j)
      for (int i = 0; i < grid.width(); ++i)
        for (int k = 0; k < grid.slices; ++k) {
          const Eigen::Vector3d p = grid.CellCentre(i, j, k);
          if ((p - c).norm() <= r) gt[grid.Index(i, j, k)] = static_cast<uint16_t>(o);
          if ((p - c - shift).norm() <= rp) pred[grid.Index(i, j, k)] = static_cast<uint16_t>(o);
        }
  }
}

double BruteMeanNearest(const std::vector<Eigen::Vector3d>& from, const std::vector<Eigen::Vector3d>& to) {
  double sum = 0;
  for (const Eigen::Vector3d& p : from) {
    double best = std::numeric_limits<double>::infinity();
    for (const Eigen::Vector3d& q : to) best = std::min(best, (p - q).squaredNorm());
    sum += std::sqrt(best);
  }
  return sum / static_cast<double>(from.size());
}

int BenchEvalVoxel(const EvalVoxelBenchArgs& a) {
  FruxelGrid grid;
  grid.camera = PinholeCamera{1.1 * a.width, 1.1 * a.width, 0.5 * (a.width - 1), 0.5 * (a.height - 1), a.width, a.height};
  grid.slices = a.slices;
  grid.z_near = 0.3;
  grid.z_far = 1.5;
  grid.Check();
  std::vector<uint16_t> gt, pred;
  RandomVolumes(a, grid, gt, pred);
  std::vector<uint8_t> gt_occ(gt.size()), pred_occ(pred.size());
  for (size_t c = 0; c < gt.size(); ++c) gt_occ[c] = gt[c] != 0, pred_occ[c] = pred[c] != 0;
  const double cells = static_cast<double>(gt.size());
  std::printf("eval voxel: (H, W, D) = (%d, %d, %d), %.1f M cells, %d labelled balls; medians of %d (one thread;\n"
              "compare the ratios, measured in the same run)\n", a.height, a.width, a.slices, cells / 1e6, a.objects,
              a.repeats);
  double sink = 0;
  const auto [iou_s, naive_iou_s] = MedianSecondsInterleaved(
      a.repeats, [&] { sink += PerLabelIou(gt, pred).size(); },
      [&] {
        for (int l = 1; l <= a.objects; ++l) {
          long long inter = 0, uni = 0;
          for (size_t c = 0; c < gt.size(); ++c) {
            inter += gt[c] == l && pred[c] == l;
            uni += gt[c] == l || pred[c] == l;
          }
          sink += uni ? static_cast<double>(inter) / uni : 0.0;
        }
      });
  std::printf("  per-label IoU: gtforge %.0f Mcells/s, one pass per label %.0f Mcells/s: %.1fx\n", cells / iou_s / 1e6,
              cells / naive_iou_s / 1e6, naive_iou_s / iou_s);
  std::vector<Eigen::Vector3d> sp, sg;
  const double cells_s = MedianSeconds(a.repeats, [&] {
    sp = SurfaceCellCentres(grid, pred_occ);
    sg = SurfaceCellCentres(grid, gt_occ);
  });
  double kd = 0, brute = 0;
  const auto [kd_s, brute_s] = MedianSecondsInterleaved(
      std::max(1, a.repeats / 2), [&] { kd = MeanSurfaceDistance(sp, sg).symmetric; },
      [&] { brute = 0.5 * (BruteMeanNearest(sp, sg) + BruteMeanNearest(sg, sp)); });
  std::printf("  surface cells (both volumes): %zu + %zu in %.3f s (%.0f Mcells/s)\n", sp.size(), sg.size(), cells_s,
              2 * cells / cells_s / 1e6);
  std::printf("  surface distance: gtforge k-d tree %.4f s, brute force %.4f s: %.0fx (%.6f vs %.6f mm, %s)\n", kd_s,
              brute_s, brute_s / kd_s, 1e3 * kd, 1e3 * brute, std::abs(kd - brute) < 1e-9 ? "agree to 1e-9 m" : "DIFFER");
  sink += kd;
  return sink == 12345.678 ? 1 : 0;  // keeps the work observable
}

}  // namespace

void AddEvalVoxelBench(CLI::App& bench, int& exit_code) {
  auto* cmd = bench.add_subcommand(
      "eval-voxel", "eval voxel's IoU and surface distance against naive loops of the same metrics, same run.");
  cmd->footer("Example:\n  gtforge bench eval-voxel --width 128 --height 96 --slices 128");
  auto a = std::make_shared<EvalVoxelBenchArgs>();
  cmd->add_option("--width", a->width, "fruxel columns across (default 128)")->check(CLI::Range(4, 2048));
  cmd->add_option("--height", a->height, "fruxel columns down (default 96)")->check(CLI::Range(4, 2048));
  cmd->add_option("--slices", a->slices, "depth slices (default 128)")->check(CLI::Range(1, 4096));
  cmd->add_option("--objects", a->objects, "labelled balls (default 6)")->check(CLI::Range(1, 1000));
  cmd->add_option("--repeats", a->repeats, "timed repeats; medians (default 5)")->check(CLI::PositiveNumber);
  cmd->callback([a, &exit_code] { exit_code = BenchEvalVoxel(*a); });
}

}  // namespace gtforge
