// Sharded jobs (render --shard I/N, then `gtforge merge`): the partition and the folders.
//
// Partition: shard I of N holds the scenes s with s mod N == I (round robin, so neighbouring
// scene ids, which cost alike, spread over the tasks; N may exceed the scene count, extra
// shards are then empty). Every scene is drawn from (seed, scene id) alone, so a shard renders
// exactly the bytes the unsharded run writes for its scenes.
//
// Folders: shard I of N writes the complete dataset of its scenes (with the dataset-wide files)
// to OUT/shards/shard-{I:04d}-of-{N:04d}/, staged as any resumable render output in
// OUT/shards/.shard-...gtforge-partial/ until it finishes, so parallel tasks never write the
// same file and a killed task continues with --resume. A finished shard holds
// .gtforge-shard.json (formats/shard_record.h); `gtforge merge OUT` then replaces OUT, which
// holds only shards/, by the merged dataset (tools/pipelines/merge_shards.h).
#pragma once

#include <filesystem>
#include <string>
#include <string_view>
#include <vector>

#include "formats/output_folder.h"
#include "formats/shard_record.h"

namespace gtforge {

struct Shard {
  int index = 0, count = 1;
};

// Parses "I/N" (0 <= I < N, N >= 1); throws std::invalid_argument saying what was expected.
Shard ParseShard(const std::string& text);
std::string ShardText(Shard shard);  // "I/N"

// The scene ids of `shard`, ascending: s in [0, num_scenes) with s mod count == index.
std::vector<int> ShardScenes(int num_scenes, Shard shard);

inline constexpr char kShardsDir[] = "shards";
std::string ShardFolderName(Shard shard);  // "shard-0003-of-0004"
// Parses a folder name ShardFolderName writes; false for any other name.
bool ParseShardFolderName(const std::string& name, Shard& shard);
std::filesystem::path ShardFolder(const std::filesystem::path& output, Shard shard);

// Before a shard task writes: `output` must pass CheckOutputFolderPath and be absent, empty or a
// shard root (holding only shards/ and a manifest); throws std::runtime_error naming what else
// it holds. Creates output/shards/ (safe when several tasks do it at once) and returns the
// shard's folder.
std::filesystem::path PrepareShardFolder(const std::filesystem::path& output, Shard shard);

// Throws std::runtime_error unless `output` holds only shards/ and gtforge's manifest.
void CheckShardRoot(const std::filesystem::path& output);

// Jobs over a list of items (scannet export / images over a split's scans): shard I of N takes
// the items at the indices i mod N == I, in the order given.
template <typename T>
std::vector<T> ShardItems(const std::vector<T>& items, Shard shard) {
  std::vector<T> mine;
  for (int i : ShardScenes(static_cast<int>(items.size()), shard)) mine.push_back(items[i]);
  return mine;
}

// The record of `shard` of a job over `num_items` items (scannet export / images).
ShardRecord ListShardRecord(const std::string& job, Shard shard, int num_items, std::string fingerprint,
                            std::string command);

// A stable digest (FNV-1a, the same on every build) of the text that determines a job's output.
std::string JobFingerprint(std::string_view canonical);

// The folder of one shard of such a job, OUT/shards/shard-IIII-of-NNNN/, staged whole beside
// it (so merge never sees a shard cut short) and swapped in with its record by Commit.
class ShardOutput {
 public:
  ShardOutput(const std::filesystem::path& output, Shard shard, bool overwrite);
  const std::filesystem::path& path() const { return folder_.path(); }  // write the shard's files here
  void Commit(const ShardRecord& record);

 private:
  StagedFolder folder_;
};

}  // namespace gtforge
