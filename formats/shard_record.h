// The record a finished shard of a sharded job leaves in its folder (`.gtforge-shard.json`):
// which job, which shard of how many, the fingerprint of everything that determines the output
// (render: spec bytes and options, as --resume checks; scannet export/images: the scan list and
// options), and the items it holds (render: scene ids; scannet: indices into the scan list).
// `gtforge merge` reads it to prove that every shard finished and that all come from one job.
#pragma once

#include <filesystem>
#include <string>
#include <vector>

namespace gtforge {

inline constexpr char kShardRecordName[] = ".gtforge-shard.json";

inline constexpr char kRenderJob[] = "render";

struct ShardRecord {
  std::string job = kRenderJob;    // render | scannet export | scannet images
  int index = 0, count = 1;        // shard `index` of `count`
  std::string fingerprint;         // of the inputs and the options that shape the output
  // The command that re-runs a shard, without -o and --shard (for merge's messages); render
  // records build it from spec, layout and rgb_format instead.
  std::string command;
  std::string spec;                // render: the spec file as given
  std::string layout = "bop";      // render: bop | sixd
  std::string rgb_format = "png";  // render: png | jpg
  int num_scenes = 0;              // items of the whole job (render: scenes; scannet: scans)
  std::vector<int> scenes;         // items this shard holds (s mod count == index), ascending
};

// Writes folder/.gtforge-shard.json atomically.
void WriteShardRecord(const std::filesystem::path& folder, const ShardRecord& record);
// Reads and checks folder/.gtforge-shard.json (known version, 0 <= index < count, scene ids in
// [0, num_scenes) ascending); throws std::runtime_error naming the file and the field.
ShardRecord ReadShardRecord(const std::filesystem::path& folder);

}  // namespace gtforge
