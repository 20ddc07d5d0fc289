#include "tools/pipelines/merge_shards.h"

#include <algorithm>
#include <chrono>
#include <map>
#include <optional>
#include <set>
#include <stdexcept>
#include <tuple>
#include <vector>

#include "formats/atomic_file.h"
#include "formats/bop_io.h"
#include "formats/dataset_paths.h"
#include "formats/output_folder.h"
#include "formats/shard_record.h"
#include "tools/pipelines/shards.h"

namespace gtforge {

namespace fs = std::filesystem;

namespace {

struct FoundShard {
  fs::path folder;
  ShardRecord record;
  std::vector<std::string> files;  // as its manifest lists them, the record left out
};

std::string RerunCommand(const ShardRecord& r, const fs::path& output, int index, bool resume) {
  const std::string where = " -o '" + output.string() + "' --shard " + ShardText({index, r.count});
  if (r.job != kRenderJob) return r.command + where;
  std::string cmd = "gtforge render '" + r.spec + "'" + where;
  if (r.layout != "bop") cmd += " --layout " + r.layout;
  if (r.rgb_format != "png") cmd += " --rgb-format " + r.rgb_format;
  return cmd + (resume ? " --resume" : "");
}

// What made a shard, for messages: the spec and options of a render, else the command.
std::string Origin(const ShardRecord& r) {
  return r.job == kRenderJob ? r.spec + ", " + r.layout + ", " + r.rgb_format : r.command;
}

bool IsPartialOf(const fs::path& shards_dir, Shard s) {
  return fs::exists(shards_dir / ("." + ShardFolderName(s) + ".gtforge-partial"));
}

// Reads every finished shard folder of output/shards and checks each on its own.
std::vector<FoundShard> FindShards(const fs::path& output) {
  const fs::path dir = output / kShardsDir;
  if (!fs::is_directory(dir))
    throw std::runtime_error(output.string() + ": no " + kShardsDir + "/ folder, so nothing to merge (write shards with "
                             "`gtforge render SPEC -o " + output.string() + " --shard I/N` (or scannet export / images "
                             "--shard I/N) first)");
  std::vector<FoundShard> found;
  for (const auto& e : fs::directory_iterator(dir)) {
    const std::string name = e.path().filename().string();
    if (name.front() == '.' && name.find(".gtforge-") != std::string::npos) continue;  // staging of a running task
    Shard s;
    if (!e.is_directory() || !ParseShardFolderName(name, s))
      throw std::runtime_error(e.path().string() + ": not a gtforge shard (expected only shard-IIII-of-NNNN folders in " +
                               dir.string() + ")");
    if (!fs::exists(e.path() / kShardRecordName))
      throw std::runtime_error(e.path().string() + ": has no " + kShardRecordName + ", so it is not a finished shard");
    FoundShard f{e.path(), ReadShardRecord(e.path()), {}};
    if (f.record.index != s.index || f.record.count != s.count)
      throw std::runtime_error((e.path() / kShardRecordName).string() + ": says shard " +
                               ShardText({f.record.index, f.record.count}) + ", its folder " + ShardText(s));
    if (f.record.scenes != ShardScenes(f.record.num_scenes, s))
      throw std::runtime_error((e.path() / kShardRecordName).string() + ": scenes: not the scenes s mod " +
                               std::to_string(s.count) + " == " + std::to_string(s.index) + " of " +
                               std::to_string(f.record.num_scenes));
    const std::set<std::string> manifest = ReadManifest(e.path());
    for (const std::string& file : ListOutputFiles(e.path())) {
      if (!manifest.count(file))
        throw std::runtime_error((e.path() / file).string() + ": not in the shard's manifest, so gtforge did not write it");
    }
    for (const std::string& file : manifest) {
      if (!fs::exists(e.path() / file))
        throw std::runtime_error((e.path() / file).string() + ": listed in the shard's manifest but missing");
      if (file != kShardRecordName) f.files.push_back(file);
    }
    found.push_back(std::move(f));
  }
  if (found.empty())
    throw std::runtime_error(dir.string() + ": no finished shard (a shard is finished when its folder "
                             "shard-IIII-of-NNNN holds " + kShardRecordName + ")");
  std::sort(found.begin(), found.end(), [](const FoundShard& a, const FoundShard& b) { return a.record.index < b.record.index; });
  return found;
}

// Throws unless `found` are the shards 0..N-1 of one job.
void CheckComplete(const fs::path& output, const std::vector<FoundShard>& found) {
  const ShardRecord& first = found.front().record;
  for (const FoundShard& f : found) {
    const ShardRecord& r = f.record;
    if (r.count != first.count)
      throw std::runtime_error(f.folder.string() + ": a shard of " + std::to_string(r.count) + ", but " +
                               found.front().folder.string() + " is one of " + std::to_string(first.count) +
                               ": shards of two different runs (remove the stale ones)");
    if (r.job != first.job || r.fingerprint != first.fingerprint || r.num_scenes != first.num_scenes ||
        r.layout != first.layout || r.rgb_format != first.rgb_format)
      throw std::runtime_error(f.folder.string() + ": written by another " + r.job + " job (" + Origin(r) +
                               ", other inputs or options) than " + found.front().folder.string() + " (" +
                               Origin(first) + "): write it again with " + RerunCommand(first, output, r.index, false) +
                               " --overwrite");
  }
  std::string missing;
  std::string fix;
  size_t next = 0;
  for (int i = 0; i < first.count; ++i) {
    if (next < found.size() && found[next].record.index == i) {
      ++next;
      continue;
    }
    const bool partial = IsPartialOf(output / kShardsDir, {i, first.count});
    missing += (missing.empty() ? "" : ", ") + ShardText({i, first.count}) + (partial ? " (did not finish, or still runs)" : " (missing)");
    if (fix.empty()) fix = RerunCommand(first, output, i, partial);
  }
  if (!missing.empty())
    throw std::runtime_error(output.string() + ": cannot merge: shard " + missing + "; run " + fix +
                             " (and the same for any other), then merge again; nothing was changed");
}

void LinkOrCopy(const fs::path& from, const fs::path& to, MergeSummary& summary) {
  fs::create_directories(to.parent_path());
  std::error_code ec;
  fs::create_hard_link(from, to, ec);
  if (!ec) {
    ++summary.linked;
    return;
  }
  fs::copy_file(from, to);  // a filesystem without hard links
  ++summary.copied;
}

}  // namespace

MergeSummary MergeShards(const fs::path& output, ProgressReporter& reporter) {
  const auto start = std::chrono::steady_clock::now();
  CheckShardRoot(output);
  const std::vector<FoundShard> shards = FindShards(output);
  CheckComplete(output, shards);
  const ShardRecord& job = shards.front().record;
  // A render's test targets list every shard's scenes: the one file merged by content.
  const DatasetPaths any(fs::path(), job.layout == "sixd" ? DatasetLayout::kSixd : DatasetLayout::kBop);
  const std::string targets_name = job.job == kRenderJob ? any.TestTargetsPath().generic_string() : "";
  // Every file under OUT is a shard's, and so gtforge's: say so in OUT's manifest, which lets
  // the merged dataset replace OUT under the output policy (DESIGN.md §2).
  std::set<std::string> all;
  for (std::string& f : ListOutputFiles(output)) all.insert(std::move(f));
  WriteManifest(output, all);

  MergeSummary summary;
  StagedFolder merged(output, {/*overwrite=*/true});
  long long total = 0;
  for (const FoundShard& s : shards) total += static_cast<long long>(s.files.size());
  ProgressTask progress(reporter, "merge", total);
  std::map<std::string, const FoundShard*> placed;  // file -> the shard it came from
  std::vector<TestTarget> targets;
  for (const FoundShard& s : shards) {
    for (const std::string& file : s.files) {
      progress.Advance();
      if (file == targets_name) {
        for (const TestTarget& t : ReadTestTargets(s.folder / file)) {
          if (!std::binary_search(s.record.scenes.begin(), s.record.scenes.end(), t.scene_id))
            throw std::runtime_error((s.folder / file).string() + ": a target of scene " + std::to_string(t.scene_id) +
                                     ", which is not one of this shard's scenes");
          targets.push_back(t);
        }
        continue;
      }
      const auto [it, first] = placed.emplace(file, &s);
      if (first) {
        LinkOrCopy(s.folder / file, merged.path() / file, summary);
      } else if (ReadFileBytes(s.folder / file) != ReadFileBytes(it->second->folder / file)) {
        throw std::runtime_error((s.folder / file).string() + ": differs from " + (it->second->folder / file).string() +
                                 " (a file that several shards write must be the same in all); nothing was changed");
      }
    }
  }
  if (!targets_name.empty()) {
    std::stable_sort(targets.begin(), targets.end(), [](const TestTarget& a, const TestTarget& b) {
      return std::tie(a.scene_id, a.im_id, a.obj_id) < std::tie(b.scene_id, b.im_id, b.obj_id);
    });
    WriteTestTargets(merged.path() / targets_name, targets);
  }
  progress.Finish();
  summary.files = static_cast<long long>(placed.size()) + (targets_name.empty() ? 0 : 1);
  merged.Commit();
  summary.shards = job.count;
  summary.scenes = job.num_scenes;
  summary.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return summary;
}

}  // namespace gtforge
