// gtforge bench keypoints: FPS time for K keypoints on a 1M-vertex mesh against a brute-force
// O(N*K^2) reference measured in the same run.
#pragma once

#include <CLI/CLI.hpp>

namespace gtforge {

// Adds "keypoints" under the existing "bench" subcommand of `app` (AddBenchCommand must have run
// first); without one, adds it as `gtforge keypoints-bench`.
void AddKeypointsBench(CLI::App& app, int& exit_code);

}  // namespace gtforge
