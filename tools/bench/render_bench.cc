// gtforge bench render: throughput of the ground-truth pass against raw Embree on the same
// scene, thread scaling, the per-stage breakdown of a full BOP frame, full frames per second with
// every output written, peak RSS against the number of frames (child processes), and the same on
// a heavier scene (1M triangles, 20 objects, 1280x960).
#include <unistd.h>

#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "formats/atomic_file.h"
#include "formats/ply_writer.h"
#include "formats/scene_spec_json.h"
#include "libdata/parallel.h"
#include "render/raw_trace.h"
#include "tools/bench/bench_timing.h"
#include "tools/bench/benches.h"
#include "tools/bench/render_stages.h"
#include "tools/pipelines/dataset_generator.h"

namespace gtforge {

namespace {

namespace fs = std::filesystem;

struct RenderBenchArgs {
  std::string spec = "samples/scene.json";
  int threads = DefaultThreadCount(), repeats = 9, frames = 32, runs = 3;
  std::vector<int> rss_frames{16, 160, 1600};
  bool heavy = false;
  int heavy_frames = 8;
  int rss_child = 0;  // internal: run one scene of this many frames, print peak RSS
};

fs::path TempDir(const std::string& what) {
  return fs::temp_directory_path() / ("gtforge_bench_" + what + "_" + std::to_string(::getpid()));
}

void PrintRawRatio(const DatasetGenerator& gen, int threads, int repeats) {
  const ScenePlan plan = gen.PlanScene(0);
  const RayScene scene(gen.library(), plan.instances);
  const PinholeCamera& cam = gen.spec().camera;
  const Rigid3& pose = plan.cam_from_world.at(0);
  const double rays = static_cast<double>(cam.width) * cam.height;
  RenderOptions gt_only;
  gt_only.rgb = false;
  auto measure = [&](int t) {  // raw Embree and the GT pass on the same frame, interleaved
    return MedianSecondsInterleaved(
        repeats, [&] { TraceRawPrimaryRays(scene, cam, pose, t); },
        [&] {
          gt_only.threads = t;
          RenderFrame(scene, cam, pose, gt_only);
        });
  };
  const auto [raw_s, gt_s] = measure(threads);
  const auto [raw_1, gt_1] = measure(1);
  std::printf("raw Embree primary rays (16-ray packets): %8.2f Mrays/s  (%.2f ms/frame)\n", rays / raw_s / 1e6, raw_s * 1e3);
  std::printf("gtforge depth+instance pass:              %8.2f Mrays/s  (%.2f ms/frame)\n", rays / gt_s / 1e6, gt_s * 1e3);
  std::printf("ratio GT pass / raw Embree:               %8.3f  (target >= 0.7)\n", raw_s / gt_s);
  std::printf("GT pass thread scaling 1 -> %d threads:    %8.2fx (raw Embree: %.2fx)\n", threads, gt_1 / gt_s, raw_1 / raw_s);
}

// One scene of `frames` frames through DatasetGenerator::Run, every file written.
GenerationSummary RunFrames(const SceneSpec& base, int frames, int threads) {
  SceneSpec spec = base;
  spec.num_scenes = 1;
  spec.frames_per_scene = frames;
  const DatasetGenerator gen(spec);
  GeneratorOptions o;
  o.output = TempDir("run");
  o.threads = threads;
  const GenerationSummary s = gen.Run(o);
  fs::remove_all(o.output);
  return s;
}

void PrintFramesPerSecond(const SceneSpec& spec, int frames, int runs, int threads, StageSums stages) {
  std::vector<double> fps, cpu;
  for (int r = 0; r < runs; ++r) {
    const double cpu0 = ProcessCpuSeconds();
    const GenerationSummary s = RunFrames(spec, frames, threads);
    fps.push_back(s.frames / s.seconds);
    cpu.push_back((ProcessCpuSeconds() - cpu0) / s.frames);
  }
  const double median = Median(fps), cpu_per_frame = Median(cpu);
  std::printf("full BOP frames written (rgb, depth, masks, JSON), pipelined, %d thread(s): %.2f frames/s wall "
              "(median of %d runs of %d frames; %.2fx the stages one after another); CPU %.1f ms/frame (stages: "
              "%.1f), i.e. %.1f frames/s on %d idle cores if CPU-bound\n",
              threads, median, runs, frames, median * stages.wall, cpu_per_frame * 1e3, stages.cpu * 1e3,
              threads / cpu_per_frame, threads);
}

// Peak RSS of child processes that each render one scene of N frames.
void PrintPeakRss(const RenderBenchArgs& a) {
  if (a.rss_frames.empty()) return;
  std::printf("peak RSS (VmHWM of a child process rendering one scene of N frames, every file written):\n");
  std::vector<long> rss;
  const fs::path self = fs::read_symlink("/proc/self/exe");  // this binary (the shell's own is /proc/self/exe there)
  for (const int n : a.rss_frames) {
    const std::string cmd = "'" + self.string() + "' bench render --spec '" + a.spec + "' -j " +
                            std::to_string(a.threads) + " --rss-child " + std::to_string(n);
    FILE* pipe = popen(cmd.c_str(), "r");
    long kib = -1;
    double fps = 0;
    if (pipe) {
      if (std::fscanf(pipe, "rss_kib %ld fps %lf", &kib, &fps) != 2) kib = -1;
      if (pclose(pipe) != 0) kib = -1;
    }
    if (kib < 0) throw std::runtime_error("bench render: the peak-RSS child for " + std::to_string(n) + " frames failed");
    rss.push_back(kib);
    std::printf("  %5d frames: %8.1f MiB  (%.2f frames/s)\n", n, kib / 1024.0, fps);
  }
  const auto [lo, hi] = std::minmax_element(rss.begin(), rss.end());
  std::printf("  spread (max - min) / min: %.1f %%  (target <= 10 %%)\n", 100.0 * (*hi - *lo) / *lo);
}

// The heavier scene: 20 annotated objects of ~50k triangles each (1M in all), 1280x960.
fs::path WriteHeavySpec(const std::string& demo_spec, const fs::path& dir) {
  fs::create_directories(dir);
  WritePly(dir / "torus.ply", MakeTorus(0.05f, 0.018f, 250, 100), 1.0);
  WritePly(dir / "ring.ply", MakeTorus(0.04f, 0.008f, 250, 100), 1.0);
  WritePly(dir / "sphere.ply", MakeUvSphere(0.035f, 125, 200), 1.0);
  nlohmann::json spec = nlohmann::json::parse(ReadFileBytes(demo_spec));
  spec["camera"] = {{"K", {1144.8, 0, 639.5, 0, 1144.8, 479.5, 0, 0, 1}}, {"width", 1280}, {"height", 960}};
  spec["models"] = nlohmann::json::array();
  int id = 1;
  for (const char* name : {"torus.ply", "ring.ply", "sphere.ply"})
    spec["models"].push_back({{"obj_id", id++}, {"path", (dir / name).string()}, {"scale", 1.0}});
  spec["distractors"] = nlohmann::json::array();
  spec.erase("objects");
  spec["placement"] = {{"count", 20}, {"obj_ids", {1, 2, 3}}, {"num_distractors", 0}, {"area", {0.7, 0.7}},
                       {"min_gap", 0.005}, {"max_tries", 5000}};
  spec["support"]["size"] = {1.4, 1.4};
  const fs::path path = dir / "heavy_scene.json";
  WriteFileAtomic(path, spec.dump(2));
  return path;
}

void BenchScene(const std::string& spec_path, const RenderBenchArgs& a, int frames) {
  const SceneSpec spec = ParseSceneSpec(spec_path);
  const DatasetGenerator gen(spec);
  const ScenePlan plan = gen.PlanScene(0);
  const RayScene scene(gen.library(), plan.instances);
  std::printf("scene: %s scene 0, %zu triangles in %zu instances (%zu annotated), %dx%d, supersample %d, "
              "%zu light(s), %d thread(s), median of %d\n",
              spec_path.c_str(), scene.triangle_count(), plan.instances.size(), plan.annotated.size(),
              spec.camera.width, spec.camera.height, spec.render.supersample, spec.lights.size(), a.threads,
              a.repeats);
  PrintRawRatio(gen, a.threads, a.repeats);
  const StageSums stage_sum = PrintFrameStages(gen, a.threads, a.repeats);
  PrintFramesPerSecond(spec, frames, a.runs, a.threads, stage_sum);
}

int BenchRender(const RenderBenchArgs& a) {
  if (a.rss_child > 0) {
    const GenerationSummary s = RunFrames(ParseSceneSpec(a.spec), a.rss_child, a.threads);
    std::printf("rss_kib %ld fps %f\n", PeakRssKib(), s.frames / s.seconds);
    return 0;
  }
  BenchScene(a.spec, a, a.frames);
  PrintPeakRss(a);
  if (a.heavy) {
    const fs::path dir = TempDir("heavy");
    std::printf("\n");
    BenchScene(WriteHeavySpec(a.spec, dir).string(), a, a.heavy_frames);
    fs::remove_all(dir);
  }
  return 0;
}

}  // namespace

void AddRenderBench(CLI::App& bench, int& exit_code) {
  auto* render = bench.add_subcommand(
      "render", "GT pass vs raw Embree rays, per-stage breakdown of a full frame, full frames/s, peak RSS");
  auto args = std::make_shared<RenderBenchArgs>();
  render->add_option("--spec", args->spec, "scene spec whose scene 0 is measured")->check(CLI::ExistingFile);
  render->add_option("-j,--threads", args->threads, "threads for the all-threads figures")->check(CLI::PositiveNumber);
  render->add_option("--repeats", args->repeats, "timed repetitions (the median is reported)")->check(CLI::PositiveNumber);
  render->add_option("--frames", args->frames, "frames written for the frames/s figure")->check(CLI::PositiveNumber);
  render->add_option("--runs", args->runs, "runs of --frames frames (the median frames/s is reported)")
      ->check(CLI::PositiveNumber);
  render->add_option("--rss-frames", args->rss_frames,
                     "frame counts whose peak RSS is measured, one child process each (none: --rss-frames 0)")
      ->delimiter(',')
      ->check(CLI::NonNegativeNumber);
  render->add_flag("--heavy", args->heavy, "also measure a heavier scene: 20 objects, 1M triangles, 1280x960");
  render->add_option("--heavy-frames", args->heavy_frames, "frames written for the heavy scene's frames/s")
      ->check(CLI::PositiveNumber);
  render->add_option("--rss-child", args->rss_child, "internal: one scene of N frames, print peak RSS")->group("");
  render->callback([args, &exit_code] {
    args->rss_frames.erase(std::remove(args->rss_frames.begin(), args->rss_frames.end(), 0), args->rss_frames.end());
    exit_code = BenchRender(*args);
  });
}

}  // namespace gtforge
