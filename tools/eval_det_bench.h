// gtforge bench eval-det: EvaluateDetections on a ScanNet-val-sized random problem (312 scenes x
// 1000 predictions, 18 classes), median seconds of repeats, plus reading the predictions JSON.
#pragma once

#include <CLI/CLI.hpp>
#include <string>

namespace gtforge {

// Adds "eval-det" under `parent` (the `bench` subcommand, or `eval` as `eval bench`).
void AddEvalDetBench(CLI::App& parent, const std::string& name, int& exit_code);

}  // namespace gtforge
