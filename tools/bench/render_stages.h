// `gtforge bench render`'s per-stage breakdown of one full BOP frame (the stages
// DatasetGenerator::Run goes through, each timed on its own) and the peak-RSS probe.
#pragma once

#include <ctime>

#include "tools/pipelines/dataset_generator.h"

namespace gtforge {

// Prints every stage of a full frame of scene 0 in ms and as a share of their sum: primary rays,
// shading + shadow rays, per-object masks, gt_info, each encoder, JSON, file writes. Medians over
// `repeats` frames (cycling over the scene's frames), wall and CPU time. Returns the sums.
struct StageSums {
  double wall = 0, cpu = 0;  // seconds
};
StageSums PrintFrameStages(const DatasetGenerator& generator, int threads, int repeats);

// CPU seconds this process has used so far, all threads together: unlike wall time, it hardly
// moves with other load on a shared machine.
inline double ProcessCpuSeconds() {
  timespec t{};
  clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &t);
  return static_cast<double>(t.tv_sec) + 1e-9 * static_cast<double>(t.tv_nsec);
}

// Peak resident set size of this process so far (VmHWM), in KiB; -1 if unknown.
long PeakRssKib();

}  // namespace gtforge
