// gtforge render SPEC -o OUT: a synthetic BOP dataset from a scene spec.
#include <cstdio>
#include <iostream>

#include "formats/scene_spec_json.h"
#include "libdata/parallel.h"
#include "tools/cli.h"
#include "tools/dataset_generator.h"

namespace gtforge {

void AddRenderCommand(CLI::App& app, int& exit_code) {
  auto* cmd = app.add_subcommand(
      "render",
      "Render a synthetic BOP dataset (RGB, depth, masks, 6D poses, all JSON files) from a scene "
      "spec (docs/scene_spec.md) on an Embree ray caster.");
  cmd->footer(
      "Examples:\n"
      "  gtforge render samples/scene.json -o out/demo\n"
      "  gtforge render samples/scene.json -o out/demo --resume      # after an interruption\n"
      "  gtforge render samples/scene.json -o out/sixd --layout sixd  # SIXD 2017 YAML layout\n"
      "Exit codes: 0 ok, 1 bad input or runtime error (nothing partial is written), 2 usage error.");
  struct Args {
    std::string spec, output, layout = "bop", rgb_format = "png";
    int threads = DefaultThreadCount();
    bool resume = false, overwrite = false, quiet = false;
    int stop_after = -1;
  };
  auto args = std::make_shared<Args>();
  cmd->add_option("spec", args->spec, "scene spec JSON (see samples/scene.json)")->required()->check(CLI::ExistingFile);
  cmd->add_option("-o,--output", args->output, "dataset folder to create")->required();
  cmd->add_option("--layout", args->layout, "bop (BOP19 scene-wise) or sixd (SIXD 2017, YAML)")
      ->check(CLI::IsMember({"bop", "sixd"}));
  cmd->add_option("--rgb-format", args->rgb_format, "png (lossless) or jpg (quality 95)")
      ->check(CLI::IsMember({"png", "jpg"}));
  cmd->add_option("-j,--threads", args->threads, "worker threads (default: all cores)")->check(CLI::PositiveNumber);
  cmd->add_flag("--resume", args->resume, "continue an interrupted run in the same folder");
  cmd->add_flag("--overwrite", args->overwrite, "replace an existing gtforge dataset in the folder");
  cmd->add_flag("-q,--quiet", args->quiet, "no progress output");
  cmd->add_option("--stop-after-frames", args->stop_after,
                  "testing aid: stop (exit 75) after writing N frames, as if killed")->group("");
  cmd->callback([args, &exit_code] {
    const SceneSpec spec = ParseSceneSpec(args->spec);
    const DatasetGenerator generator(spec);
    GeneratorOptions o;
    o.output = args->output;
    o.layout = args->layout == "sixd" ? DatasetLayout::kSixd : DatasetLayout::kBop;
    o.threads = args->threads;
    o.resume = args->resume;
    o.overwrite = args->overwrite;
    o.quiet = args->quiet;
    o.rgb_format = args->rgb_format;
    o.stop_after_frames = args->stop_after;
    const GenerationSummary s = generator.Run(o);
    std::printf("wrote %s: %d scene(s), %d frame(s) (%d resumed), %zu object model(s), %d annotation(s), "
                "%zu triangles per scene at most, %.2f s (%.1f frames/s)\n",
                args->output.c_str(), s.scenes, s.frames, s.frames_resumed, spec.models.size(),
                s.annotations, s.triangles, s.seconds, s.frames / std::max(s.seconds, 1e-9));
    exit_code = 0;
  });
}

}  // namespace gtforge
