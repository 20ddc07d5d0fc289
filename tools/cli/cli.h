// The gtforge command line: one binary, one CLI11 subcommand per domain (tools/cli/*_command.cc);
// `gtforge bench` comes from tools/bench/benches.h.
#pragma once

#include <CLI/CLI.hpp>
#include <functional>
#include <stdexcept>

#include "tools/pipelines/usage_error.h"

namespace gtforge {

// Parses argv, runs the chosen subcommand, and turns exceptions into one-line messages.
// Exit codes (DESIGN.md §2): 0 ok, 1 runtime or input error, 2 usage error, 3 validation problems.
int RunCli(int argc, char** argv);

// Each domain file defines one of these; it adds its subcommand and sets its callback. The
// callback returns the exit code through `exit_code`.
void AddRenderCommand(CLI::App& app, int& exit_code);
void AddFruxelCommand(CLI::App& app, int& exit_code);
void AddEvalCommand(CLI::App& app, int& exit_code);
void AddKeypointsCommand(CLI::App& app, int& exit_code);
void AddExportCommand(CLI::App& app, int& exit_code);
void AddScannetCommand(CLI::App& app, int& exit_code);
void AddBoxesCommand(CLI::App& app, int& exit_code);
void AddSampleCommand(CLI::App& app, int& exit_code);
// `scannet images` under the `scannet` command (AddScannetCommand calls it).
void AddScannetImagesCommand(CLI::App& scannet, int& exit_code);
void AddArucoCommand(CLI::App& app, int& exit_code);
void AddMergeCommand(CLI::App& app, int& exit_code);  // tools/cli/merge_command.cc
void AddSlurmCommand(CLI::App& app, int& exit_code);  // tools/cli/slurm_command.cc
void AddValidateCommand(CLI::App& app, int& exit_code);
void AddDecodeCommand(CLI::App& app, int& exit_code);  // tools/cli/decode_command.cc

}  // namespace gtforge
