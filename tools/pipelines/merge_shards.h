// `gtforge merge OUT`: the shards of a sharded job (render, scannet export, scannet images;
// tools/pipelines/shards.h) joined into the output the unsharded run writes, byte for byte.
//
// Checks first, writing nothing: OUT holds only shards/; every shard 0..N-1 finished (has its
// .gtforge-shard.json) and holds exactly the files its manifest lists; all records name the same
// N, the same fingerprint (spec bytes and options) and the partition's scenes. A missing,
// unfinished, foreign (other spec or options) or stray shard is refused with the command that
// fixes it. Then the dataset is staged beside OUT (StagedFolder): scene folders are hard-linked
// from the shards (copied where the filesystem cannot link), dataset-wide files that every shard
// writes (camera, models, models_info) must be byte-identical and are taken once, and
// test_targets_bop19.json is the union of the shards' lists in (scene_id, im_id, obj_id) order,
// the order of the unsharded run (scannet shards hold per-scene files only, so their merge is
// the union). The staged dataset replaces OUT in one rename; until then a
// failure leaves the shards as they were.
#pragma once

#include <filesystem>

#include "tools/pipelines/progress.h"

namespace gtforge {

struct MergeSummary {
  int shards = 0, scenes = 0;
  long long files = 0, linked = 0, copied = 0;  // files of the merged dataset, how they got there
  double seconds = 0;
};

MergeSummary MergeShards(const std::filesystem::path& output, ProgressReporter& progress = SilentProgress());

}  // namespace gtforge
