#include "tools/pipelines/shards.h"

#include <cstdio>
#include <stdexcept>

#include "libdata/random.h"
#include "tools/pipelines/usage_error.h"

namespace gtforge {

namespace fs = std::filesystem;

namespace {

// A decimal integer filling all of `text`, or -1.
long long WholeNumber(const std::string& text) {
  if (text.empty() || text.size() > 9 || text.find_first_not_of("0123456789") != std::string::npos) return -1;
  return std::stoll(text);
}

}  // namespace

Shard ParseShard(const std::string& text) {
  const size_t slash = text.find('/');
  const long long i = slash == std::string::npos ? -1 : WholeNumber(text.substr(0, slash));
  const long long n = slash == std::string::npos ? -1 : WholeNumber(text.substr(slash + 1));
  if (i < 0 || n < 1 || i >= n)
    throw UsageError("--shard: expected I/N with 0 <= I < N (task I of N, counted from 0), got \"" + text +
                                "\"");
  return {static_cast<int>(i), static_cast<int>(n)};
}

std::string ShardText(Shard s) { return std::to_string(s.index) + "/" + std::to_string(s.count); }

std::vector<int> ShardScenes(int num_scenes, Shard shard) {
  std::vector<int> scenes;
  for (int s = shard.index; s < num_scenes; s += shard.count) scenes.push_back(s);
  return scenes;
}

std::string ShardFolderName(Shard s) {
  char name[64];
  std::snprintf(name, sizeof name, "shard-%04d-of-%04d", s.index, s.count);
  return name;
}

bool ParseShardFolderName(const std::string& name, Shard& shard) {
  const std::string head = "shard-", mid = "-of-";
  const size_t at = name.find(mid, head.size());
  if (name.rfind(head, 0) != 0 || at == std::string::npos) return false;
  const long long i = WholeNumber(name.substr(head.size(), at - head.size()));
  const long long n = WholeNumber(name.substr(at + mid.size()));
  if (i < 0 || n < 1 || i >= n) return false;
  shard = {static_cast<int>(i), static_cast<int>(n)};
  return ShardFolderName(shard) == name;
}

fs::path ShardFolder(const fs::path& output, Shard shard) { return output / kShardsDir / ShardFolderName(shard); }

void CheckShardRoot(const fs::path& output) {
  CheckOutputFolderPath(output);
  if (!fs::exists(output)) return;
  for (const auto& e : fs::directory_iterator(output)) {
    const std::string name = e.path().filename().string();
    if ((name == kShardsDir && e.is_directory()) || name == kManifestName) continue;
    throw std::runtime_error(output.string() + ": holds " + e.path().string() +
                             ", so it is not a folder of shards (a sharded job writes OUT/" + kShardsDir +
                             "/ only, and `gtforge merge OUT` turns it into the output); name a new folder");
  }
}

ShardRecord ListShardRecord(const std::string& job, Shard shard, int num_items, std::string fingerprint,
                            std::string command) {
  ShardRecord r;
  r.job = job;
  r.index = shard.index;
  r.count = shard.count;
  r.fingerprint = std::move(fingerprint);
  r.command = std::move(command);
  r.num_scenes = num_items;
  r.scenes = ShardScenes(num_items, shard);
  return r;
}

std::string JobFingerprint(std::string_view canonical) { return std::to_string(NameKey(canonical)); }

ShardOutput::ShardOutput(const fs::path& output, Shard shard, bool overwrite)
    : folder_(PrepareShardFolder(output, shard), {overwrite}) {}

void ShardOutput::Commit(const ShardRecord& record) {
  WriteShardRecord(folder_.path(), record);
  folder_.Commit();
}

fs::path PrepareShardFolder(const fs::path& output, Shard shard) {
  CheckShardRoot(output);
  fs::create_directories(output / kShardsDir);
  return ShardFolder(output, shard);
}

}  // namespace gtforge
