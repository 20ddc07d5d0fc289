// gtforge bench boxes: per-instance boxes (annotate/instance_boxes.h) of a ScanNet-sized
// labelled cloud, per box kind, against OpenCV's cv::minAreaRect as the reference for the upright
// rectangles, measured in the same run.
#pragma once

#include <CLI/CLI.hpp>

namespace gtforge {

// Adds "boxes" under the existing "bench" subcommand of `app` (AddBenchCommand must have run
// first); without one, adds it as `gtforge boxes-bench`.
void AddBoxesBench(CLI::App& app, int& exit_code);

}  // namespace gtforge
