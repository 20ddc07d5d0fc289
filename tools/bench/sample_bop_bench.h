// The pose and fruxel rows of `gtforge bench sample` (tools/bench/sample_bench.cc): a synthetic
// BOP dataset in `dir` (640x480 PNG frames, 5 box objects each with their visible masks, fruxel
// volumes 160x120x128), timed as read+decode floor of the same files, augment+encode alone and
// whole samples, on 1 thread and on `threads` threads over samples (medians of `repeats`).
#pragma once

#include <filesystem>

namespace gtforge {

void RunBopSampleBench(const std::filesystem::path& dir, int frames, int samples, int threads, int repeats,
                       bool pose, bool fruxel);

}  // namespace gtforge
