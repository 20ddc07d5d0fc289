#include "formats/shard_record.h"

#include <nlohmann/json.hpp>

#include "formats/atomic_file.h"
#include "formats/json_reader.h"

namespace gtforge {

namespace {

constexpr char kRenderPartition[] = "scene_id mod shards";
constexpr char kListPartition[] = "scan index mod shards";  // the scans in the order given

}  // namespace

void WriteShardRecord(const std::filesystem::path& folder, const ShardRecord& r) {
  const bool render = r.job == kRenderJob;
  nlohmann::ordered_json j;
  j["gtforge_shard"] = 1;
  if (!render) j["job"] = r.job;
  j["shard"] = r.index;
  j["shards"] = r.count;
  j["partition"] = render ? kRenderPartition : kListPartition;
  j["fingerprint"] = r.fingerprint;
  if (render) {
    j["spec"] = r.spec;
    j["layout"] = r.layout;
    j["rgb_format"] = r.rgb_format;
  } else {
    j["command"] = r.command;
  }
  j["num_scenes"] = r.num_scenes;
  j["scenes"] = r.scenes;
  WriteFileAtomic(folder / kShardRecordName, j.dump(1) + "\n");
}

ShardRecord ReadShardRecord(const std::filesystem::path& folder) {
  const std::filesystem::path path = folder / kShardRecordName;
  const nlohmann::json doc = ParseJsonFile(path);
  const JsonRef root(doc, path.string());
  ShardRecord r;
  if (root.Has("job")) {
    r.job = root["job"].String();
    if (r.job != "scannet export" && r.job != "scannet images")
      root["job"].Fail("expected \"scannet export\" or \"scannet images\" (a render record has no job), got \"" +
                       r.job + "\"");
  }
  const bool render = r.job == kRenderJob;
  if (render)
    root.ExpectKeys({"gtforge_shard", "shard", "shards", "partition", "fingerprint", "spec", "layout", "rgb_format",
                     "num_scenes", "scenes"});
  else
    root.ExpectKeys({"gtforge_shard", "job", "shard", "shards", "partition", "fingerprint", "command", "num_scenes",
                     "scenes"});
  if (root["gtforge_shard"].Int() != 1) root["gtforge_shard"].Fail("expected version 1");
  const std::string partition = render ? kRenderPartition : kListPartition;
  if (root["partition"].String() != partition)
    root["partition"].Fail("expected \"" + partition + "\", got \"" + root["partition"].String() + "\"");
  r.count = root["shards"].Int();
  if (r.count < 1) root["shards"].Fail("expected a positive count, got " + std::to_string(r.count));
  r.index = root["shard"].Int();
  if (r.index < 0 || r.index >= r.count)
    root["shard"].Fail("expected an index in [0, " + std::to_string(r.count - 1) + "], got " + std::to_string(r.index));
  r.fingerprint = root["fingerprint"].String();
  if (render) {
    r.spec = root["spec"].String();
    r.layout = root["layout"].String();
    if (r.layout != "bop" && r.layout != "sixd")
      root["layout"].Fail("expected \"bop\" or \"sixd\", got \"" + r.layout + "\"");
    r.rgb_format = root["rgb_format"].String();
  } else {
    r.command = root["command"].String();
  }
  r.num_scenes = root["num_scenes"].Int();
  if (r.num_scenes < 0) root["num_scenes"].Fail("expected a non-negative count");
  const JsonRef scenes = root["scenes"];
  for (size_t i = 0; i < scenes.ArraySize(); ++i) {
    const int s = scenes[i].Int();
    if (s < 0 || s >= r.num_scenes || (!r.scenes.empty() && s <= r.scenes.back()))
      scenes[i].Fail("expected ascending scene ids in [0, " + std::to_string(r.num_scenes) + "), got " + std::to_string(s));
    r.scenes.push_back(s);
  }
  return r;
}

}  // namespace gtforge
