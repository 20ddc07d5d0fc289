// The `gtforge eval` subcommands beyond `eval det` (tools/cli/eval_command.cc), one file each;
// AddEvalCommand adds the group and calls these.
#pragma once

#include <CLI/CLI.hpp>

namespace gtforge {

void AddEvalPoseCommand(CLI::App& eval, int& exit_code);
void AddEvalVoxelCommand(CLI::App& eval, int& exit_code);
void AddEvalMaskCommand(CLI::App& eval, int& exit_code);

}  // namespace gtforge
