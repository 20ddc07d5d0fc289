// Sharded render and merge (issue 14): the partition, byte identity of merged shards with the
// unsharded run, and the merge's refusals (missing, unfinished, foreign, stray). The Slurm
// cluster test is tests/slurm_cluster_test.sh.
#include <gtest/gtest.h>

#include <algorithm>
#include <cstdlib>

#include <nlohmann/json.hpp>

#include "formats/atomic_file.h"
#include "formats/bop_io.h"
#include "tests/test_util.h"
#include "tools/pipelines/shards.h"
#include "tools/pipelines/slurm_jobs.h"
#include "tools/pipelines/usage_error.h"

namespace gtforge {
namespace {

namespace fs = std::filesystem;
using testing::Q;
using testing::RunGtforge;
using testing::Snapshot;
using testing::SmallSpec;
using testing::TempDir;

TEST(Shards, PartitionCoversEverySceneExactlyOnce) {
  for (int scenes : {0, 1, 2, 7, 23}) {
    for (int n = 1; n <= 9; ++n) {
      std::vector<int> times_seen(scenes, 0);
      size_t smallest = SIZE_MAX, largest = 0;
      for (int i = 0; i < n; ++i) {
        const std::vector<int> mine = ShardScenes(scenes, {i, n});
        EXPECT_TRUE(std::is_sorted(mine.begin(), mine.end()));
        for (int s : mine) {
          ASSERT_GE(s, 0);
          ASSERT_LT(s, scenes);
          EXPECT_EQ(s % n, i) << "scene " << s << " in shard " << i << "/" << n;
          ++times_seen[s];
        }
        smallest = std::min(smallest, mine.size());
        largest = std::max(largest, mine.size());
      }
      for (int s = 0; s < scenes; ++s) EXPECT_EQ(times_seen[s], 1) << "scene " << s << ", N=" << n;
      EXPECT_LE(largest - smallest, 1u) << "round robin balances to within one scene";
    }
  }
}

TEST(Shards, ParsesShardsAndFolderNames) {
  const Shard s = ParseShard("3/4");
  EXPECT_EQ(s.index, 3);
  EXPECT_EQ(s.count, 4);
  EXPECT_EQ(ShardText(s), "3/4");
  for (const char* bad : {"4/4", "-1/2", "1/0", "a/2", "1/2x", "", "1", "/3", "1/", " 1/2"})
    EXPECT_THROW(ParseShard(bad), UsageError) << bad;
  EXPECT_EQ(ShardFolderName({3, 12}), "shard-0003-of-0012");
  Shard back;
  ASSERT_TRUE(ParseShardFolderName("shard-0003-of-0012", back));
  EXPECT_EQ(back.index, 3);
  EXPECT_EQ(back.count, 12);
  for (const char* bad : {"shard-3-of-12", "shard-0012-of-0012", "shard-0001-of-0002x", "x-0001-of-0002"})
    EXPECT_FALSE(ParseShardFolderName(bad, back)) << bad;
}

fs::path WriteSpec(const TempDir& dir, nlohmann::json spec, const std::string& name) {
  const fs::path p = dir / name;
  WriteFileAtomic(p, spec.dump(2));
  return p;
}

std::string Render(const fs::path& spec, const fs::path& out, const std::string& extra = "") {
  return "render " + Q(spec) + " -q -j 2 -o " + Q(out) + " " + extra;
}

// The names in `dir` (hidden ones too): no staging folder may be left beside an output.
std::vector<std::string> Entries(const fs::path& dir) {
  std::vector<std::string> names;
  for (const auto& e : fs::directory_iterator(dir)) names.push_back(e.path().filename().string());
  std::sort(names.begin(), names.end());
  return names;
}

TEST(Shards, MergedShardsAreByteIdenticalToTheUnshardedRun) {
  TempDir dir;
  nlohmann::json spec = SmallSpec();
  spec["scenes"] = 5;
  spec["frames_per_scene"] = 1;
  spec["placement"]["count"] = 3;  // so that every one of the 5 scenes can be placed
  spec["placement"]["area"] = {0.4, 0.4};
  const fs::path spec_file = WriteSpec(dir, spec, "spec.json");
  const auto single = RunGtforge(Render(spec_file, dir / "whole"));
  ASSERT_EQ(single.exit_code, 0) << single.output;
  const auto whole = Snapshot(dir / "whole");
  ASSERT_GT(whole.size(), 20u);
  ASSERT_EQ(ReadTestTargets(dir / "whole" / "test_targets_bop19.json").size() > 5, true)
      << "targets of several scenes, so their order is tested";
  for (int n : {1, 2, 3, 5}) {
    const fs::path out = dir / ("n" + std::to_string(n));
    for (int i = n - 1; i >= 0; --i) {  // any order of the tasks
      const auto r = RunGtforge(Render(spec_file, out, "--shard " + std::to_string(i) + "/" + std::to_string(n)));
      ASSERT_EQ(r.exit_code, 0) << r.output;
      EXPECT_TRUE(fs::exists(out / "shards" / ShardFolderName({i, n}) / ".gtforge-shard.json"));
    }
    const auto merged = RunGtforge("merge -q " + Q(out));
    ASSERT_EQ(merged.exit_code, 0) << merged.output;
    EXPECT_NE(merged.output.find("merged " + std::to_string(n) + " shard(s)"), std::string::npos) << merged.output;
    EXPECT_EQ(Snapshot(out), whole) << "N=" << n;
  }
  EXPECT_EQ(Entries(dir.path()), (std::vector<std::string>{"n1", "n2", "n3", "n5", "spec.json", "whole"}));
}

TEST(Shards, MergeRefusesMissingUnfinishedForeignAndStrayShards) {
  TempDir dir;
  nlohmann::json spec = SmallSpec();  // 2 scenes x 3 frames
  spec["scenes"] = 3;
  spec["frames_per_scene"] = 2;
  const fs::path a = WriteSpec(dir, spec, "a.json");
  spec["seed"] = 12;
  const fs::path b = WriteSpec(dir, spec, "b.json");
  const fs::path out = dir / "out";
  ASSERT_EQ(RunGtforge(Render(a, out, "--shard 0/3")).exit_code, 0);
  ASSERT_EQ(RunGtforge(Render(a, out, "--shard 1/3")).exit_code, 0);
  auto before = Snapshot(out);
  auto r = RunGtforge("merge " + Q(out));
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_NE(r.output.find("shard 2/3 (missing)"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("--shard 2/3"), std::string::npos) << "names the command that renders it: " << r.output;
  EXPECT_EQ(Snapshot(out), before) << "a refused merge changes nothing";

  // Task 2 killed after one frame: unfinished, then resumed.
  EXPECT_EQ(RunGtforge(Render(a, out, "--shard 2/3 --stop-after-frames 1")).exit_code, 75);
  r = RunGtforge("merge " + Q(out));
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_NE(r.output.find("shard 2/3 (did not finish, or still runs)"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("--shard 2/3 --resume"), std::string::npos) << r.output;
  r = RunGtforge(Render(a, out, "--shard 2/3"));
  EXPECT_EQ(r.exit_code, 1) << "an interrupted shard needs --resume or --overwrite: " << r.output;
  r = RunGtforge(Render(a, out, "--shard 2/3 --resume"));
  ASSERT_EQ(r.exit_code, 0) << r.output;
  EXPECT_NE(r.output.find("(1 resumed)"), std::string::npos) << r.output;

  // A shard of another spec in its place.
  ASSERT_EQ(RunGtforge(Render(b, dir / "other", "--shard 1/3")).exit_code, 0);
  const fs::path one = out / "shards" / "shard-0001-of-0003";
  fs::rename(one, dir / "a-shard-1");
  fs::rename(dir / "other" / "shards" / "shard-0001-of-0003", one);
  before = Snapshot(out);
  r = RunGtforge("merge " + Q(out));
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_NE(r.output.find("shard-0001-of-0003: written by another render job"), std::string::npos)
      << r.output;
  EXPECT_EQ(Snapshot(out), before);
  fs::remove_all(one);
  fs::rename(dir / "a-shard-1", one);

  // A stale shard of a run with another N.
  ASSERT_EQ(RunGtforge(Render(a, out, "--shard 1/2")).exit_code, 0);
  r = RunGtforge("merge " + Q(out));
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_NE(r.output.find("shards of two different runs"), std::string::npos) << r.output;
  fs::remove_all(out / "shards" / "shard-0001-of-0002");

  // A file gtforge did not write: in OUT, or inside a shard.
  WriteFileAtomic(out / "notes.txt", "mine");
  r = RunGtforge("merge " + Q(out));
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_NE(r.output.find("notes.txt, so it is not a folder of shards"), std::string::npos) << r.output;
  EXPECT_EQ(RunGtforge(Render(a, out, "--shard 0/3 --overwrite")).exit_code, 1) << "shard tasks refuse it too";
  fs::remove(out / "notes.txt");
  WriteFileAtomic(one / "train_pbr" / "notes.txt", "mine");
  r = RunGtforge("merge " + Q(out));
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_NE(r.output.find("not in the shard's manifest"), std::string::npos) << r.output;
  fs::remove(one / "train_pbr" / "notes.txt");

  // Now complete and clean: the merge gives the unsharded dataset, and a second merge has no shards.
  ASSERT_EQ(RunGtforge(Render(a, dir / "whole")).exit_code, 0);
  r = RunGtforge("merge -q " + Q(out));
  ASSERT_EQ(r.exit_code, 0) << r.output;
  EXPECT_EQ(Snapshot(out), Snapshot(dir / "whole"));
  r = RunGtforge("merge " + Q(out));
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_NE(r.output.find("is not a folder of shards"), std::string::npos) << r.output;
  // A sharded render into a finished dataset is refused.
  EXPECT_EQ(RunGtforge(Render(a, dir / "whole", "--shard 0/2")).exit_code, 1);
  EXPECT_EQ(RunGtforge(Render(a, dir / "x", "--shard 2/2")).exit_code, 2) << "I must be below N";
}

// render --fruxel: the --fruxel-* options are in the fingerprint, so shards whose volumes were
// made with another grid are not merged into one dataset.
TEST(Shards, MergeRefusesShardsWithOtherFruxelOptions) {
  TempDir dir;
  nlohmann::json spec = SmallSpec();
  spec["scenes"] = 2;
  spec["frames_per_scene"] = 1;
  const fs::path a = WriteSpec(dir, spec, "a.json"), out = dir / "out";
  ASSERT_EQ(RunGtforge(Render(a, out, "--shard 0/2 --fruxel --fruxel-slices 8")).exit_code, 0);
  ASSERT_EQ(RunGtforge(Render(a, out, "--shard 1/2 --fruxel --fruxel-slices 16")).exit_code, 0);
  const auto r = RunGtforge("merge " + Q(out));
  EXPECT_EQ(r.exit_code, 1) << r.output;
  EXPECT_NE(r.output.find("shard-0001-of-0002: written by another render job"), std::string::npos) << r.output;
}

// What `command` prints (stdout and stderr), through a file.
std::string Shell(const std::string& command, const fs::path& log) {
  const int status = std::system((command + " > " + Q(log) + " 2>&1").c_str());
  return ReadFileBytes(log) + (status == 0 ? "" : "\n(exit status " + std::to_string(status) + ")");
}

// scannet export over a list of scans, sharded by scan index: merged, the files of the unsharded
// run (N = 3 leaves a shard without scans); a shard made with other options is refused.
TEST(Shards, ScannetExportShardsMergeIntoTheUnshardedExport) {
  TempDir dir;
  const fs::path samples = testing::SourceDir() / "samples" / "scannet";
  const std::string scans = Q(samples / "scene0000_00") + " " + Q(samples / "scene0001_00");
  auto Export = [&](const fs::path& out, const std::string& extra) {
    return RunGtforge("scannet export " + scans + " -q -j 2 --layout both --max-points 4000 -o " + Q(out) + " " + extra);
  };
  auto r = Export(dir / "whole", "");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  const auto whole = Snapshot(dir / "whole");
  ASSERT_EQ(whole.size(), 21u) << "2 scans x 10 files + the manifest";
  for (int n : {1, 2, 3}) {
    const fs::path out = dir / ("n" + std::to_string(n));
    for (int i = 0; i < n; ++i) {
      r = Export(out, "--shard " + std::to_string(i) + "/" + std::to_string(n));
      ASSERT_EQ(r.exit_code, 0) << r.output;
      EXPECT_NE(r.output.find("shard " + std::to_string(i) + "/" + std::to_string(n) + " into"), std::string::npos)
          << r.output;
    }
    r = RunGtforge("merge -q " + Q(out));
    ASSERT_EQ(r.exit_code, 0) << r.output;
    EXPECT_EQ(Snapshot(out), whole) << "N=" << n;
  }
  const fs::path mixed = dir / "mixed";
  ASSERT_EQ(Export(mixed, "--shard 0/2").exit_code, 0);
  r = RunGtforge("scannet export " + scans + " -q --layout both --max-points 3000 -o " + Q(mixed) + " --shard 1/2");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  r = RunGtforge("merge " + Q(mixed));
  EXPECT_EQ(r.exit_code, 1) << r.output;
  EXPECT_NE(r.output.find("shard-0001-of-0002: written by another scannet export job"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("--max-points 4000 --seed 0 -o '" + mixed.string() + "' --shard 1/2 --overwrite"),
            std::string::npos)
      << "names the command that writes the shard again: " << r.output;
  r = RunGtforge("merge " + Q(dir / "n9"));
  EXPECT_EQ(r.exit_code, 1);
}

TEST(Shards, SlurmDryRunWritesAnArrayAndADependentMergeScript) {
  TempDir dir;
  const fs::path spec = WriteSpec(dir, SmallSpec(), "spec.json");  // 2 scenes
  const fs::path out = dir / "big";
  auto r = RunGtforge("slurm render " + Q(spec) + " -o " + Q(out) +
                      " --tasks 2 --partition cpu --time 1:00:00 --cpus-per-task 4 --mem 8G --account lab "
                      "--max-running 1 --extra-sbatch=--qos=long --layout sixd --dry-run");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  EXPECT_NE(r.output.find("sbatch --dependency=afterok:$id"), std::string::npos) << r.output;
  EXPECT_FALSE(fs::exists(out)) << "nothing is rendered before the tasks run";
  const std::string render = ReadFileBytes(dir / "big.slurm" / "render.sbatch");
  const std::string merge = ReadFileBytes(dir / "big.slurm" / "merge.sbatch");
  for (const char* line : {"#SBATCH --array=0-1%1\n", "#SBATCH --partition=cpu\n", "#SBATCH --time=1:00:00\n",
                           "#SBATCH --mem=8G\n", "#SBATCH --account=lab\n", "#SBATCH --cpus-per-task=4\n",
                           "#SBATCH --qos=long\n", " --shard \"$task/2\" --layout 'sixd' -q -j \"${SLURM_CPUS_PER_TASK:-1}\""})
    EXPECT_NE(render.find(line), std::string::npos) << line << " in\n" << render;
  EXPECT_NE(merge.find(" merge " + Q(fs::absolute(out))), std::string::npos) << merge;
  EXPECT_EQ(merge.find("--array"), std::string::npos);
  EXPECT_TRUE(fs::is_directory(dir / "big.slurm" / "logs"));
  // The task's shell logic, run by bash as Slurm would (srun replaced by a stub that prints).
  const fs::path fake = dir / "bin";
  fs::create_directories(fake);
  WriteFileAtomic(fake / "srun", "#!/bin/sh\necho \"srun $*\"\n");
  fs::permissions(fake / "srun", fs::perms::owner_all);
  const std::string run = "PATH=" + Q(fake) + ":$PATH SLURM_ARRAY_TASK_ID=1 bash " + Q(dir / "big.slurm" / "render.sbatch");
  fs::create_directories(out / "shards" / ".shard-0001-of-0002.gtforge-partial");
  const std::string resumed = Shell(run, dir / "task.txt");
  EXPECT_NE(resumed.find("--shard 1/2 --layout sixd -q -j 1 --resume"), std::string::npos) << resumed;
  fs::create_directories(out / "shards" / "shard-0001-of-0002");
  WriteFileAtomic(out / "shards" / "shard-0001-of-0002" / ".gtforge-shard.json", "{}");
  EXPECT_NE(Shell(run, dir / "task.txt").find("shard-0001-of-0002 already finished"), std::string::npos);
  // Scripts are not replaced without --overwrite; more tasks than scenes is a usage error.
  r = RunGtforge("slurm render " + Q(spec) + " -o " + Q(out) + " --tasks 2 --dry-run");
  EXPECT_EQ(r.exit_code, 1) << r.output;
  r = RunGtforge("slurm render " + Q(spec) + " -o " + Q(dir / "c") + " --tasks 3 --dry-run");
  EXPECT_EQ(r.exit_code, 2) << r.output;
  EXPECT_EQ(ShellQuoted("it's"), "'it'\\''s'");
}

}  // namespace
}  // namespace gtforge
