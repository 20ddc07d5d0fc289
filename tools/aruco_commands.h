// The `gtforge aruco` subcommands, one file each (tools/aruco_*_command.cc); AddArucoCommand
// (tools/cli.h) adds the group and calls these.
#pragma once

#include <CLI/CLI.hpp>
#include <functional>

#include "formats/image_sequence.h"

namespace gtforge {

void AddArucoBoardCommand(CLI::App& aruco, int& exit_code);
void AddArucoTrackCommand(CLI::App& aruco, int& exit_code);
void AddArucoLabelCommand(CLI::App& aruco, int& exit_code);
void AddArucoSimulateCommand(CLI::App& aruco, int& exit_code);

// Adds "aruco" under the existing "bench" subcommand (AddBenchCommand must have run first).
void AddArucoBench(CLI::App& app, int& exit_code);

// "dir/000012.png" for a folder frame, "video.mp4: frame 12" for a video frame (for messages).
std::string FrameWhere(const ImageSequence& sequence, int i);

// Calls fn(i, frame i) for every frame, `threads` at a time: folder frames are decoded on the
// worker threads, video frames in order on the calling thread (batches of 4 * threads).
void ForEachFrameBatch(const ImageSequence& sequence, int threads, const std::function<void(int, const Image8&)>& fn);

}  // namespace gtforge
