// gtforge fruxel DATASET: options and summary of tools/pipelines/fruxel_dataset.h; its
// subcommands convert and show are in fruxel_convert_command.cc, the benchmark is
// `gtforge bench fruxel` (tools/bench/fruxel_bench.cc).
#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <memory>

#include "libdata/parallel.h"
#include "tools/cli/cli.h"
#include "tools/cli/fruxel_options.h"
#include "tools/cli/progress_bar.h"
#include "tools/pipelines/fruxel_dataset.h"

namespace gtforge {

namespace fs = std::filesystem;

void AddFruxelCommand(CLI::App& app, int& exit_code) {
  auto* cmd = app.add_subcommand(
      "fruxel",
      "Fruxel (frustum voxel, Z-GAN) volumes for every frame of a BOP dataset by all-hits ray casting: "
      "DATASET/{split}/{scene}/fruxel/{im_id}.npy (shape (H, W, D), slice 0 nearest) + scene_fruxel.json, "
      "and/or the Z-GAN layout ColorImages/ + FruxelModels/. Subcommands: convert, show "
      "(the benchmark is `gtforge bench fruxel`).");
  cmd->footer(
      "Examples:\n"
      "  gtforge fruxel out/demo --near 0.3 --far 1.5 --slices 128 --downsample 4\n"
      "  gtforge fruxel out/demo --zgan out/zgan --zgan-only          # Z-GAN's ColorImages/ + FruxelModels/\n"
      "  gtforge fruxel out/demo --labels instance --npz --overwrite  # compressed, gt_id + 1 per cell\n"
      "  gtforge fruxel out/demo --shard 1/4                         # task 1 of 4 (all 4 may run at once)");
  cmd->require_subcommand(0, 1);
  struct Args {
    std::string dataset, shard;
    int threads = DefaultThreadCount();
    bool quiet = false;
  };
  auto a = std::make_shared<Args>();
  auto f = std::make_shared<FruxelCliArgs>();
  cmd->add_option("dataset", a->dataset, "BOP dataset folder (camera.json, models/, {split}/{scene}/)");
  AddFruxelCliOptions(cmd, f, "--");
  cmd->add_option("-j,--threads", a->threads, "worker threads (default: all cores)")->check(CLI::PositiveNumber);
  cmd->add_flag("--overwrite", f->o.overwrite, "replace fruxel outputs gtforge wrote");
  cmd->add_option("--shard", a->shard,
                  "I/N: only the scenes at indices i mod N == I of the sorted (split, scene) list; N tasks (e.g. a "
                  "Slurm array, --shard $SLURM_ARRAY_TASK_ID/N) may run at once on one dataset and leave what the "
                  "unsharded run writes (no merge step; not with --zgan)");
  cmd->add_flag("-q,--quiet", a->quiet, "no progress output");
  AddFruxelConvertCommand(*cmd, exit_code);
  AddFruxelShowCommand(*cmd, exit_code);
  cmd->callback([cmd, a, f, &exit_code] {
    if (!cmd->get_subcommands().empty()) return;
    if (a->dataset.empty()) throw CLI::RequiredError("dataset");
    if (a->dataset == "bench" && !fs::exists(a->dataset))
      throw UsageError("fruxel: the benchmark moved: run `gtforge bench fruxel`");
    FruxelDatasetOptions o = ToFruxelDatasetOptions(*f, "--");
    o.dataset = a->dataset;
    o.slicer.threads = a->threads;
    if (!a->shard.empty()) o.shard = ParseShard(a->shard);
    ProgressBar progress("fruxel", a->quiet);
    const FruxelDatasetSummary s = RunFruxelDataset(o, progress);
    const std::string which = o.shard ? "fruxel, shard " + ShardText(*o.shard) : "fruxel";
    std::printf("%s: %d scene(s), %d frame(s), %lld rays (%lld unbalanced), %.2f s (%.1f volumes/s)\n", which.c_str(), s.scenes,
                s.frames, s.rays, s.unbalanced_rays, s.seconds, s.frames / std::max(s.seconds, 1e-9));
    exit_code = 0;
  });
}

}  // namespace gtforge
