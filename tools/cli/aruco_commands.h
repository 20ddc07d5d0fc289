// The `gtforge aruco` subcommands, one file each (tools/cli/aruco_*_command.cc); AddArucoCommand
// (tools/cli/cli.h) adds the group and calls these.
#pragma once

#include <CLI/CLI.hpp>

namespace gtforge {

void AddArucoBoardCommand(CLI::App& aruco, int& exit_code);
void AddArucoTrackCommand(CLI::App& aruco, int& exit_code);
void AddArucoLabelCommand(CLI::App& aruco, int& exit_code);
void AddArucoSimulateCommand(CLI::App& aruco, int& exit_code);
void AddArucoCalibrateCommand(CLI::App& aruco, int& exit_code);

}  // namespace gtforge
