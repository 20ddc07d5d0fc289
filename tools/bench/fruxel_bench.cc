#include "tools/bench/benches.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <functional>
#include <unistd.h>

#include "annotate/mesh_closure.h"
#include "formats/npy.h"
#include "formats/scene_spec_json.h"
#include "libdata/parallel.h"
#include "render/fruxel_slicer.h"
#include "tools/bench/bench_timing.h"
#include "tools/pipelines/dataset_generator.h"

namespace gtforge {

namespace {

// The baseline: one parity ray per cell centre, hits counted by repeated closest-hit queries.
std::vector<uint16_t> ParityOccupancy(const RayScene& scene, const FruxelGrid& g, int threads) {
  std::vector<uint16_t> out(g.cell_count(), 0);
  const Eigen::Vector3f dir = Eigen::Vector3f(0.48f, -0.36f, 0.8f).normalized();  // no axis, no grid line
  ParallelFor(g.height(), threads, [&](int j) {
    for (int i = 0; i < g.width(); ++i)
      for (int k = 0; k < g.slices; ++k) {
        const Eigen::Vector3f p = g.CellCentre(i, j, k).cast<float>();
        int hits = 0;
        float tnear = 0;
        for (RayHit h; (h = scene.Intersect(p, dir, tnear)).instance >= 0 && hits < 1000; ++hits)
          tnear = h.t + 1e-6f * (1 + h.t);
        out[g.Index(i, j, k)] = hits & 1;
      }
  });
  return out;
}

int BenchFruxel(const std::string& spec_path, int threads, int repeats, int res, int slices) {
  const DatasetGenerator generator(ParseSceneSpec(spec_path));
  const ScenePlan plan = generator.PlanScene(0);
  const Rigid3& cam_from_world = plan.cam_from_world.at(0);
  // Camera frame; meshes that do not bound a volume (the support plane) are left out.
  std::vector<MeshInstance> instances;
  int left_out = 0;
  for (const MeshInstance& inst : plan.instances) {
    if (!CheckMeshClosure(generator.library().mesh(inst.mesh)).bounds_volume) {
      ++left_out;
      continue;
    }
    instances.push_back({inst.mesh, cam_from_world * inst.world_from_model});
  }
  const RayScene scene(generator.library(), instances);
  const AllHitsScene all(scene);
  const PinholeCamera& cam = generator.spec().camera;
  const double fov = 2 * std::atan(0.5 * cam.height / cam.fy);
  const FruxelGrid grid = FruxelGrid::FromFov(0.3, 1.5, slices, fov, res);
  std::printf("scene: %s scene 0 frame 0, %zu triangles in %zu closed instances (%d open left out), "
              "%dx%dx%d fruxels (fov %.1f deg, z 0.3..1.5 m), %d thread(s), median of %d\n",
              spec_path.c_str(), scene.triangle_count(), instances.size(), left_out, res, res, slices,
              fov * 180 / M_PI, threads, repeats);
  FruxelOptions o;
  o.threads = threads;
  o.z_test = FruxelOptions::ZTest::kMidpoint;  // the same cell-centre test as the parity baseline
  FruxelVolume vol;
  const double slice_s = MedianSeconds(repeats, [&] { vol = SliceFruxels(all, grid, o); }, 0);
  const std::filesystem::path dir =
      std::filesystem::temp_directory_path() / ("gtforge_fruxel_bench_" + std::to_string(::getpid()));
  const double write_s = MedianSeconds(repeats, [&] {
    const FruxelVolume v = SliceFruxels(all, grid, o);
    std::string b(v.labels.size(), '\0');
    for (size_t c = 0; c < b.size(); ++c) b[c] = static_cast<char>(v.labels[c]);
    WriteNpy(dir / "000000.npy", NpyDtype::kU1, {size_t(res), size_t(res), size_t(slices)}, b.data(), b.size());
  }, 0);
  std::filesystem::remove_all(dir);
  const double query_s = MedianSeconds(repeats, [&] {
    ParallelFor(grid.height(), threads, [&](int j) {
      AllHits hits;
      for (int i = 0; i < grid.width(); ++i)
        all.Query(Eigen::Vector3f::Zero(), grid.ColumnDirection(i, j).cast<float>(), 0.f,
                  std::numeric_limits<float>::infinity(), &hits);
    });
  }, 0);
  std::vector<uint16_t> parity;
  const double parity_s = MedianSeconds(std::max(1, repeats / 5), [&] { parity = ParityOccupancy(scene, grid, threads); }, 0);
  long long agree = 0, occ = 0;
  for (size_t c = 0; c < parity.size(); ++c) {
    agree += (parity[c] != 0) == (vol.labels[c] != 0);
    occ += vol.labels[c] != 0;
  }
  std::printf("all-hits fruxel slicing, midpoint z test (no writing): %9.2f volumes/s  (%.2f ms/volume, %lld occupied cells)\n",
              1 / slice_s, slice_s * 1e3, occ);
  std::printf("all-hits fruxel slicing + .npy written:                %9.2f volumes/s  (%.2f ms/volume)\n", 1 / write_s, write_s * 1e3);
  std::printf("all-hits ray queries alone:                            %9.2f volumes/s  (%.2f ms; slicing / queries = %.2f, target <= 2)\n",
              1 / query_s, query_s * 1e3, slice_s / query_s);
  std::printf("baseline, one parity ray per cell:                     %9.3f volumes/s  (%.1f ms/volume, %zu rays)\n", 1 / parity_s,
              parity_s * 1e3, parity.size());
  std::printf("ratio all-hits / parity baseline:                      %9.1fx  (target >= 50x); cells agreeing: %.5f\n",
              parity_s / slice_s, double(agree) / parity.size());
  return 0;
}

}  // namespace

void AddFruxelBench(CLI::App& bench, int& exit_code) {
  auto* cmd = bench.add_subcommand("fruxel", "Fruxel volumes/s (all-hits slicing, with and without writing) vs one "
                                              "Embree parity ray per cell (Open3D compute_occupancy) on the sample scene");
  struct Args {
    std::string spec = "samples/scene.json";
    int threads = DefaultThreadCount(), repeats = 5, res = 128, slices = 128;
  };
  auto a = std::make_shared<Args>();
  cmd->add_option("--spec", a->spec, "scene spec whose scene 0, frame 0 is measured")->check(CLI::ExistingFile);
  cmd->add_option("-j,--threads", a->threads, "threads")->check(CLI::PositiveNumber);
  cmd->add_option("--repeats", a->repeats, "timed repetitions (median reported)")->check(CLI::PositiveNumber);
  cmd->add_option("--resolution", a->res, "fruxel columns per side (square, paper fov)")->check(CLI::PositiveNumber);
  cmd->add_option("--slices", a->slices, "depth slices")->check(CLI::PositiveNumber);
  cmd->callback([a, &exit_code] { exit_code = BenchFruxel(a->spec, a->threads, a->repeats, a->res, a->slices); });
}

}  // namespace gtforge
