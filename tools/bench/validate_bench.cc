// gtforge bench validate: frames validated per second (every check, each GT re-rendered at its
// pose) against the render pass that wrote the same frames (`render`: shading, masks, every file
// written), in the same run, as a ratio. Goal: validating a frame costs <= 1.5x rendering it.
// Then the fruxel volumes of those frames: validate --kind fruxel against the `fruxel` pass.
#include <unistd.h>

#include <cstdio>
#include <filesystem>
#include <memory>
#include <stdexcept>
#include <vector>

#include "formats/scene_spec_json.h"
#include "libdata/parallel.h"
#include "tools/bench/bench_timing.h"
#include "tools/bench/benches.h"
#include "tools/pipelines/dataset_generator.h"
#include "tools/pipelines/fruxel_dataset.h"
#include "tools/pipelines/validate.h"

namespace gtforge {

namespace {

int BenchValidate(const std::string& spec_path, int threads, int repeats, int frames) {
  SceneSpec spec = ParseSceneSpec(spec_path);
  spec.num_scenes = 1;
  spec.frames_per_scene = frames;
  const DatasetGenerator generator(spec);
  const std::filesystem::path root =
      std::filesystem::temp_directory_path() / ("gtforge_bench_validate_" + std::to_string(::getpid()));
  struct Cleanup {
    std::filesystem::path p;
    ~Cleanup() { std::filesystem::remove_all(p); }
  } cleanup{root};
  GeneratorOptions g;
  g.output = root / "dataset";
  g.threads = threads;
  g.overwrite = true;
  ValidateOptions v;
  v.dataset = g.output;
  v.threads = threads;
  long long findings = 0;
  const auto [render_s, validate_s] = MedianSecondsInterleaved(
      repeats, [&] { generator.Run(g); },
      [&] { findings = static_cast<long long>(RunValidate(v).sink.findings().size()); });
  const ValidationReport r = RunValidate(v);
  long long gts = r.sink.tallies().count("pose_mask") ? r.sink.tallies().at("pose_mask").items : 0;
  std::printf("spec: %s scene 0, %d frame(s) of %dx%d, %lld GT re-renders, %d thread(s), median of %d\n",
              spec_path.c_str(), frames, spec.camera.width, spec.camera.height, gts, threads, repeats);
  std::printf("render (shaded frame, masks, all files written): %8.2f frames/s  (%.2f ms/frame)\n", frames / render_s,
              render_s * 1e3 / frames);
  std::printf("validate (all checks, GT re-rendered):           %8.2f frames/s  (%.2f ms/frame)\n", frames / validate_s,
              validate_s * 1e3 / frames);
  std::printf("ratio validate / render per frame:               %8.3f  (goal <= 1.5)\n", validate_s / render_s);
  if (findings != 0) std::printf("note: validate reported %lld finding(s) on the rendered dataset\n", findings);
  // The fruxel volumes of the same frames (gtforge fruxel, defaults) against validate --kind fruxel.
  FruxelDatasetOptions f;
  f.dataset = g.output;
  f.slicer.threads = threads;
  f.overwrite = true;
  v.kind = "fruxel";
  const auto [fruxel_s, check_s] = MedianSecondsInterleaved(
      repeats, [&] { RunFruxelDataset(f); }, [&] { findings = RunValidate(v).sink.errors(); });
  std::printf("fruxel pass (%d slices, downsample %d):           %8.2f volumes/s\n", f.slices, f.downsample,
              frames / fruxel_s);
  std::printf("validate --kind fruxel (masks, depth compared):  %8.2f volumes/s  ratio validate / fruxel pass %.3f%s\n",
              frames / check_s, check_s / fruxel_s, findings ? " (it found problems: a bug)" : "");
  return 0;
}

}  // namespace

void AddValidateBench(CLI::App& bench, int& exit_code) {
  auto* cmd = bench.add_subcommand("validate", "frames validated/s (GT re-rendered) vs the render pass of the same frames");
  struct Args {
    std::string spec = "samples/scene.json";
    int threads = DefaultThreadCount(), repeats = 3, frames = 8;
  };
  auto args = std::make_shared<Args>();
  cmd->add_option("--spec", args->spec, "scene spec whose scene 0 is rendered and validated")->check(CLI::ExistingFile);
  cmd->add_option("-j,--threads", args->threads, "threads for both passes")->check(CLI::PositiveNumber);
  cmd->add_option("--repeats", args->repeats, "timed repetitions (the median is reported)")->check(CLI::PositiveNumber);
  cmd->add_option("--frames", args->frames, "frames rendered and validated")->check(CLI::PositiveNumber);
  cmd->callback([args, &exit_code] { exit_code = BenchValidate(args->spec, args->threads, args->repeats, args->frames); });
}

}  // namespace gtforge
