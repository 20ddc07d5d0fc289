// gtforge merge OUT: the shards of `gtforge render SPEC -o OUT --shard I/N` (or of scannet
// export / images --shard I/N) joined into one output (tools/pipelines/merge_shards.h).
#include <cstdio>

#include "tools/cli/cli.h"
#include "tools/cli/progress_bar.h"
#include "tools/pipelines/merge_shards.h"

namespace gtforge {

void AddMergeCommand(CLI::App& app, int& exit_code) {
  auto* cmd = app.add_subcommand(
      "merge",
      "Join the shards of a sharded job (OUT/shards/shard-IIII-of-NNNN from `gtforge render SPEC -o OUT --shard "
      "I/N`, `gtforge scannet export|images ... -o OUT --shard I/N`) into OUT, byte-identical to the unsharded run.");
  cmd->footer(
      "Checks before it writes anything: every shard 0..N-1 finished, all from the same job, inputs and options (the\n"
      "fingerprint render --resume checks; for scannet: the scan list and options), each holding exactly the files\n"
      "its manifest lists. A missing, unfinished\n"
      "or foreign shard is refused, naming the command that fixes it (an unfinished one: its render with --resume).\n"
      "Scene folders are hard-linked from the shards (no second copy of the images), camera.json and models/ must be\n"
      "the same in every shard, test_targets_bop19.json is the union of the shards' lists in (scene_id, im_id,\n"
      "obj_id) order. The merged dataset replaces OUT in one rename: a failed merge leaves the shards untouched.\n"
      "Examples:\n"
      "  for i in 0 1 2; do gtforge render samples/scene.json -o out/big --shard $i/3; done\n"
      "  gtforge merge out/big\n"
      "  for i in 0 1; do gtforge scannet export samples/scannet/scene0000_00 samples/scannet/scene0001_00 \\\n"
      "      -o out/scannet --shard $i/2; done && gtforge merge out/scannet\n"
      "Exit codes: 0 ok, 1 a shard missing, unfinished or foreign, or another error (nothing is changed), 2 usage error.");
  auto output = std::make_shared<std::string>();
  auto quiet = std::make_shared<bool>(false);
  cmd->add_option("output", *output, "the folder given as -o to every shard")->required();
  cmd->add_flag("-q,--quiet", *quiet, "no progress output");
  cmd->callback([output, quiet, &exit_code] {
    ProgressBar progress("merge", *quiet);
    const MergeSummary s = MergeShards(*output, progress);
    std::printf("merged %d shard(s) into %s: %d scene(s) or scan(s), %lld file(s) (%lld hard-linked, %lld copied), %.2f s\n",
                s.shards, output->c_str(), s.scenes, s.files, s.linked, s.copied, s.seconds);
    exit_code = 0;
  });
}

}  // namespace gtforge
