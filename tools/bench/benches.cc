#include "tools/bench/benches.h"

namespace gtforge {

void AddBenchCommand(CLI::App& app, int& exit_code) {
  auto* bench = app.add_subcommand(
      "bench", "Benchmarks that print gtforge's figures next to a reference measured in the same run.");
  bench->require_subcommand(1);
  for (auto add : {AddRenderBench, AddFruxelBench, AddEvalDetBench, AddKeypointsBench, AddBoxesBench,
                   AddScannetBench, AddArucoBench, AddCodecsBench, AddEvalPoseBench, AddValidateBench,
                   AddPathBench, AddSampleBench, AddEvalMaskBench, AddEvalVoxelBench, AddDecodeBench})
    add(*bench, exit_code);
}

}  // namespace gtforge
