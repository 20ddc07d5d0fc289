// gtforge render SPEC -o OUT: a synthetic BOP dataset from a scene spec; with --fruxel, the
// fruxel dataset pass (tools/fruxel_dataset.h) then runs on the written dataset.
#include <cstdio>
#include <iostream>

#include "formats/scene_spec_json.h"
#include "libdata/parallel.h"
#include "tools/cli/cli.h"
#include "tools/pipelines/dataset_generator.h"
#include "tools/cli/fruxel_options.h"
#include "tools/cli/progress_bar.h"
#include "tools/pipelines/scannet_labels.h"
#include "tools/pipelines/scannet_render.h"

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
      "  gtforge render samples/scene.json -o out/big --shard 3/8    # task 3 of 8 (then: gtforge merge out/big)\n"
      "  gtforge render samples/scene.json -o out/sixd --layout sixd  # SIXD 2017 YAML layout\n"
      "  gtforge render samples/scene.json -o out/demo --fruxel --fruxel-slices 64 --fruxel-zgan out/zgan\n"
      "  gtforge render samples/scannet_scene.json -o out/synth --layout scannet --first-scene 1\n"
      "--layout scannet writes each scene as a raw ScanNet V2 scan, OUT/scans/scene{N:04d}_00/ (N from --first-scene):\n"
      "  {scene}_vh_clean_2.ply (all meshes and the support plane in the scan frame, vertex colours, binary),\n"
      "  {scene}_vh_clean_2.0.010000.segs.json (one segment per mesh instance), {scene}.aggregation.json (one\n"
      "  segGroup per annotated object, objectId 0..K-1, label = the model's \"scannet_label\", checked against\n"
      "  --labels), {scene}.txt (axisAlignment A, a seeded yaw + translation: A p_scan = p_world, world +z up),\n"
      "  {scene}.sens (JPEG colour, uint16 depth in mm, camera_to_world in the scan frame, the spec's K for both);\n"
      "  plus OUT/scannetv2_train.txt (scene names) and a copy of the labels tsv. Distractors and the support plane\n"
      "  are unannotated. Then: gtforge scannet export out/synth/scans/scene0001_00 -o out/synth_votenet\n"
      "Exit codes: 0 ok, 1 bad input or runtime error (nothing partial is written), 2 usage error.");
  struct Args {
    std::string spec, output, layout = "bop", rgb_format = "png", labels, shard;
    int threads = DefaultThreadCount(), first_scene = 0;
    bool resume = false, overwrite = false, quiet = false;
    int stop_after = -1;
    bool fruxel = false;
  };
  auto args = std::make_shared<Args>();
  auto fruxel = std::make_shared<FruxelCliArgs>();
  cmd->add_option("spec", args->spec, "scene spec JSON (see samples/scene.json)")->required()->check(CLI::ExistingFile);
  cmd->add_option("-o,--output", args->output, "dataset folder to create")->required();
  cmd->add_option("--layout", args->layout, "bop (BOP19 scene-wise), sixd (SIXD 2017, YAML) or scannet (raw ScanNet scans)")
      ->check(CLI::IsMember({"bop", "sixd", "scannet"}));
  auto* rgb_opt = cmd->add_option("--rgb-format", args->rgb_format, "png (lossless) or jpg (quality 95)")
      ->check(CLI::IsMember({"png", "jpg"}));
  auto* labels_opt = cmd->add_option("--labels", args->labels,
                  "--layout scannet: scannetv2-labels.combined.tsv the models' scannet_label are checked against "
                  "(default: the repository's samples/scannet copy)");
  auto* first_opt = cmd->add_option("--first-scene", args->first_scene,
                                    "--layout scannet: number of the first scene (scene{N:04d}_00)")
                        ->check(CLI::NonNegativeNumber);
  cmd->add_option("-j,--threads", args->threads, "worker threads (default: all cores)")->check(CLI::PositiveNumber);
  cmd->add_option("--shard", args->shard,
                  "I/N: render only task I of N (0 <= I < N): the scenes s with s mod N == I, into "
                  "OUT/shards/shard-IIII-of-NNNN/; once all N are done, `gtforge merge OUT` makes them the dataset "
                  "the unsharded run writes, byte for byte (`gtforge slurm render` runs it as a Slurm job array)");
  cmd->add_flag("--resume", args->resume, "continue an interrupted run in the same folder");
  cmd->add_flag("--overwrite", args->overwrite, "replace a dataset gtforge wrote (refused if the folder holds anything else; the old one stays until the new one is complete)");
  cmd->add_flag("-q,--quiet", args->quiet, "no progress output");
  cmd->add_option("--stop-after-frames", args->stop_after,
                  "testing aid: stop (exit 75) after writing N frames, as if killed")->group("");
  cmd->add_flag("--fruxel", args->fruxel,
                "after the dataset is written, compute fruxel volumes for every frame (as `gtforge fruxel OUT` with the "
                "--fruxel-* options below); the fruxel parameters and models are checked before anything is rendered");
  auto* fruxel_group = cmd->add_option_group("Fruxel pass", "with --fruxel: the options of `gtforge fruxel`");
  AddFruxelCliOptions(fruxel_group, fruxel, "--fruxel-");
  cmd->callback([args, fruxel, fruxel_group, rgb_opt, labels_opt, first_opt, &exit_code] {
    const bool scannet = args->layout == "scannet";
    if (scannet) {
      if (args->resume) throw UsageError("--resume: not supported with --layout scannet");
      if (args->fruxel) throw UsageError("--fruxel: needs --layout bop");
      if (!args->shard.empty()) throw UsageError("--shard: not supported with --layout scannet");
      if (rgb_opt->count()) throw UsageError("--rgb-format: --layout scannet always stores JPEG colour");
    } else {
      for (const CLI::Option* opt : {labels_opt, first_opt})
        if (opt->count()) throw UsageError(opt->get_name() + ": only applies to --layout scannet");
    }
    const SceneSpec spec = ParseSceneSpec(args->spec);
    const DatasetGenerator generator(spec);
    if (scannet) {
      ScannetRenderOptions so;
      so.output = args->output;
      so.labels_tsv = args->labels.empty() ? DefaultScannetLabelsTsv() : std::filesystem::path(args->labels);
      so.first_scene = args->first_scene;
      so.threads = args->threads;
      so.overwrite = args->overwrite;
      ProgressBar progress("render", args->quiet);
      const GenerationSummary s = RenderScannetScans(generator, so, progress);
      std::printf("wrote %s/scans: %d ScanNet scan(s) (%s..%s), %d frame(s), %d annotated object(s), %zu triangles "
                  "per scene at most, %.2f s (%.1f frames/s)\n",
                  args->output.c_str(), s.scenes, ScannetSceneName(args->first_scene).c_str(),
                  ScannetSceneName(args->first_scene + s.scenes - 1).c_str(), s.frames, s.annotations, s.triangles,
                  s.seconds, s.frames / std::max(s.seconds, 1e-9));
      exit_code = 0;
      return;
    }
    FruxelDatasetOptions fo;
    if (!args->fruxel) {
      for (const CLI::Option* opt : fruxel_group->get_options())
        if (opt->count()) throw UsageError(opt->get_name() + " needs --fruxel");
    } else {
      if (args->layout != "bop") throw UsageError("--fruxel needs --layout bop (the fruxel pass reads BOP datasets)");
      fo = ToFruxelDatasetOptions(*fruxel, "--fruxel-");
      fo.slicer.threads = args->threads;
      fo.overwrite = args->overwrite || args->resume;
      CheckFruxelPassOfRender(fo, generator);  // UsageError for a --fruxel-* value the grid cannot take
    }
    GeneratorOptions o;
    o.output = args->output;
    o.layout = args->layout == "sixd" ? DatasetLayout::kSixd : DatasetLayout::kBop;
    o.threads = args->threads;
    o.resume = args->resume;
    o.overwrite = args->overwrite;
    o.rgb_format = args->rgb_format == "jpg" ? RgbFormat::kJpg : RgbFormat::kPng;
    o.stop_after_frames = args->stop_after;
    if (args->fruxel) o.fingerprint_extra = FruxelOptionsText(fo);
    if (!args->shard.empty()) {
      try {
        o.shard = ParseShard(args->shard);
      } catch (const std::invalid_argument& e) {
        throw UsageError(e.what());
      }
      if (args->fruxel && !fruxel->zgan.empty())
        throw UsageError("--fruxel-zgan writes one folder for the whole dataset, so not with --shard (run `gtforge "
                         "fruxel OUT --zgan DIR` on the merged dataset)");
    }
    ProgressBar progress("render", args->quiet);
    FruxelDatasetSummary f;
    if (args->fruxel)  // on the staged dataset, so a failure there leaves the previous OUT as it was
      o.before_commit = [&](const std::filesystem::path& staged) {
        fo.dataset = staged;
        f = RunFruxelDataset(fo, progress);
      };
    const GenerationSummary s = generator.Run(o, progress);
    const std::string written = o.shard ? "shard " + ShardText(*o.shard) + " into " + ShardFolder(o.output, *o.shard).string()
                                        : args->output;
    std::printf("wrote %s: %d scene(s), %d frame(s) (%d resumed), %zu object model(s), %d annotation(s), "
                "%zu triangles per scene at most, %.2f s (%.1f frames/s)\n",
                written.c_str(), s.scenes, s.frames, s.frames_resumed, spec.models.size(),
                s.annotations, s.triangles, s.seconds, s.frames / std::max(s.seconds, 1e-9));
    if (s.rgb_noise_max >= 0)
      std::printf("path tracer: %d spp, noise (RMS standard error of the pixel means, linear) %.4f at most\n",
                  spec.render.spp, s.rgb_noise_max);
    if (args->fruxel)
      std::printf("fruxel: %d scene(s), %d frame(s), %lld rays (%lld unbalanced), %.2f s (%.1f volumes/s)\n", f.scenes,
                  f.frames, f.rays, f.unbalanced_rays, f.seconds, f.frames / std::max(f.seconds, 1e-9));
    exit_code = 0;
  });
}

}  // namespace gtforge
