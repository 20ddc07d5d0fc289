// gtforge bench render: throughput of the ground-truth pass against raw Embree on the same
// scene, thread scaling, and full BOP frames per second with every output written.
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <functional>
#include <vector>
#include <unistd.h>

#include "formats/scene_spec_json.h"
#include "libdata/parallel.h"
#include "render/raw_trace.h"
#include "tools/bench/bench_timing.h"
#include "tools/bench/benches.h"
#include "tools/pipelines/dataset_generator.h"

namespace gtforge {

namespace {

int BenchRender(const std::string& spec_path, int threads, int repeats, int frames) {
  SceneSpec spec = ParseSceneSpec(spec_path);
  const DatasetGenerator generator(spec);
  const ScenePlan plan = generator.PlanScene(0);
  const RayScene scene(generator.library(), plan.instances);
  const PinholeCamera& cam = spec.camera;
  const Rigid3& pose = plan.cam_from_world.at(0);
  const double rays = static_cast<double>(cam.width) * cam.height;
  std::printf("scene: %s scene 0, %zu triangles in %zu instances, %dx%d, %d thread(s), median of %d\n",
              spec_path.c_str(), scene.triangle_count(), plan.instances.size(), cam.width, cam.height,
              threads, repeats);

  RenderOptions gt_only;
  gt_only.rgb = false;
  // Raw Embree and the GT pass on the same frame, at all threads and at one thread.
  auto measure = [&](int t) {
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

  RenderOptions shaded = gt_only;
  shaded.rgb = true;
  shaded.threads = threads;
  for (const LightSpec& l : spec.lights) shaded.lights.push_back({l.position, l.intensity});
  const double rgb_s = MedianSeconds(repeats, [&] { RenderFrame(scene, cam, pose, shaded); });
  std::printf("depth+instance+RGB (shadows, %zu light(s)): %6.2f ms/frame\n", shaded.lights.size(), rgb_s * 1e3);

  spec.num_scenes = 1;
  spec.frames_per_scene = frames;
  const DatasetGenerator one_scene(spec);
  const std::filesystem::path out =
      std::filesystem::temp_directory_path() / ("gtforge_bench_" + std::to_string(::getpid()));
  GeneratorOptions o;
  o.output = out;
  o.threads = threads;
  const GenerationSummary s = one_scene.Run(o);
  std::filesystem::remove_all(out);
  std::printf("full BOP frames written (rgb, depth, masks, JSON): %.2f frames/s (%d frames, %.2f s)\n",
              s.frames / s.seconds, s.frames, s.seconds);
  return 0;
}

}  // namespace

void AddRenderBench(CLI::App& bench, int& exit_code) {
  auto* render = bench.add_subcommand("render", "GT pass vs raw Embree rays, thread scaling, full frames/s");
  struct Args {
    std::string spec = "samples/scene.json";
    int threads = DefaultThreadCount(), repeats = 15, frames = 10;
  };
  auto args = std::make_shared<Args>();
  render->add_option("--spec", args->spec, "scene spec whose scene 0 is measured")->check(CLI::ExistingFile);
  render->add_option("-j,--threads", args->threads, "threads for the all-threads figures")->check(CLI::PositiveNumber);
  render->add_option("--repeats", args->repeats, "timed repetitions (the median is reported)")->check(CLI::PositiveNumber);
  render->add_option("--frames", args->frames, "frames written for the frames/s figure")->check(CLI::PositiveNumber);
  render->callback([args, &exit_code] { exit_code = BenchRender(args->spec, args->threads, args->repeats, args->frames); });
}

}  // namespace gtforge
