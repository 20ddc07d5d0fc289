// gtforge bench fruxel: fruxel volumes per second on the sample scene (all-hits slicing, with and
// without writing the .npy), the all-hits ray queries alone, and the baseline of one Embree
// parity ray per cell (Open3D RaycastingScene.compute_occupancy: count the hits of a ray from the
// cell centre by repeated rtcIntersect1, odd = inside), with the ratio.
#pragma once

#include <CLI/CLI.hpp>

namespace gtforge {

// Adds `fruxel` under the bench command (tools/bench_command.cc).
void AddFruxelBench(CLI::App& bench, int& exit_code);

}  // namespace gtforge
