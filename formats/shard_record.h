// The record a finished shard of a sharded job leaves in its folder (`.gtforge-shard.json`):
// which shard of how many, the fingerprint of everything that determines the output (spec bytes
// and options, as render --resume checks), and the scenes it holds. `gtforge merge` reads it to
// prove that every shard finished and that all come from the same job.
#pragma once

#include <filesystem>
#include <string>
#include <vector>

namespace gtforge {

inline constexpr char kShardRecordName[] = ".gtforge-shard.json";

struct ShardRecord {
  int index = 0, count = 1;        // shard `index` of `count`
  std::string fingerprint;         // of the spec and the options that shape the output
  std::string spec;                // the spec file as given (for the re-run command in messages)
  std::string layout = "bop";      // bop | sixd
  std::string rgb_format = "png";  // png | jpg
  int num_scenes = 0;              // scenes of the whole job
  std::vector<int> scenes;         // scene ids this shard holds, ascending
};

// Writes folder/.gtforge-shard.json atomically.
void WriteShardRecord(const std::filesystem::path& folder, const ShardRecord& record);
// Reads and checks folder/.gtforge-shard.json (known version, 0 <= index < count, scene ids in
// [0, num_scenes) ascending); throws std::runtime_error naming the file and the field.
ShardRecord ReadShardRecord(const std::filesystem::path& folder);

}  // namespace gtforge
