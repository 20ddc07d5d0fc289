#include "formats/shard_record.h"

#include <nlohmann/json.hpp>

#include "formats/atomic_file.h"
#include "formats/json_reader.h"

namespace gtforge {

void WriteShardRecord(const std::filesystem::path& folder, const ShardRecord& r) {
  nlohmann::ordered_json j;
  j["gtforge_shard"] = 1;
  j["shard"] = r.index;
  j["shards"] = r.count;
  j["partition"] = "scene_id mod shards";
  j["fingerprint"] = r.fingerprint;
  j["spec"] = r.spec;
  j["layout"] = r.layout;
  j["rgb_format"] = r.rgb_format;
  j["num_scenes"] = r.num_scenes;
  j["scenes"] = r.scenes;
  WriteFileAtomic(folder / kShardRecordName, j.dump(1) + "\n");
}

ShardRecord ReadShardRecord(const std::filesystem::path& folder) {
  const std::filesystem::path path = folder / kShardRecordName;
  const nlohmann::json doc = ParseJsonFile(path);
  const JsonRef root(doc, path.string());
  root.ExpectKeys({"gtforge_shard", "shard", "shards", "partition", "fingerprint", "spec", "layout", "rgb_format",
                   "num_scenes", "scenes"});
  if (root["gtforge_shard"].Int() != 1) root["gtforge_shard"].Fail("expected version 1");
  if (root["partition"].String() != "scene_id mod shards")
    root["partition"].Fail("expected \"scene_id mod shards\", got \"" + root["partition"].String() + "\"");
  ShardRecord r;
  r.count = root["shards"].Int();
  if (r.count < 1) root["shards"].Fail("expected a positive count, got " + std::to_string(r.count));
  r.index = root["shard"].Int();
  if (r.index < 0 || r.index >= r.count)
    root["shard"].Fail("expected an index in [0, " + std::to_string(r.count - 1) + "], got " + std::to_string(r.index));
  r.fingerprint = root["fingerprint"].String();
  r.spec = root["spec"].String();
  r.layout = root["layout"].String();
  if (r.layout != "bop" && r.layout != "sixd") root["layout"].Fail("expected \"bop\" or \"sixd\", got \"" + r.layout + "\"");
  r.rgb_format = root["rgb_format"].String();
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
