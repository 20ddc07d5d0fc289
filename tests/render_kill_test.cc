// gtforge render killed with SIGKILL at several moments of its pipelined frame loop (frame i is
// written while frame i+1 renders): after each kill every file under a final name is complete
// (equal to an uninterrupted run's), a frame's completion record exists only with all of its
// files, and --resume runs (killed again, then to the end) finish byte-identical to the
// uninterrupted run, with no temporary file left.
#include <gtest/gtest.h>
#include <signal.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <fcntl.h>

#include <chrono>
#include <functional>
#include <thread>

#include "formats/atomic_file.h"
#include "tests/test_util.h"

extern char** environ;

namespace gtforge {
namespace {

namespace fs = std::filesystem;
using testing::Q;
using testing::Snapshot;
using testing::TempDir;

// Starts `gtforge args...` with its output discarded.
pid_t Spawn(const std::vector<std::string>& args) {
  std::vector<std::string> argv{testing::GtforgeBinary().string()};
  argv.insert(argv.end(), args.begin(), args.end());
  std::vector<char*> cargv;
  for (std::string& a : argv) cargv.push_back(a.data());
  cargv.push_back(nullptr);
  posix_spawn_file_actions_t actions;
  posix_spawn_file_actions_init(&actions);
  posix_spawn_file_actions_addopen(&actions, 1, "/dev/null", O_WRONLY, 0);
  posix_spawn_file_actions_addopen(&actions, 2, "/dev/null", O_WRONLY, 0);
  pid_t pid = -1;
  const int rc = posix_spawn(&pid, cargv[0], &actions, nullptr, cargv.data(), environ);
  posix_spawn_file_actions_destroy(&actions);
  return rc == 0 ? pid : -1;
}

// Polls `moment` and kills the child with SIGKILL as soon as it holds; false if the child exited
// on its own first.
bool KillWhen(pid_t pid, const std::function<bool()>& moment) {
  for (;;) {
    int status = 0;
    if (waitpid(pid, &status, WNOHANG) == pid) return false;
    bool now = false;
    try {
      now = moment();
    } catch (const fs::filesystem_error&) {  // a file renamed away while listing
    }
    if (now) {
      kill(pid, SIGKILL);
      waitpid(pid, &status, 0);
      return true;
    }
    std::this_thread::sleep_for(std::chrono::microseconds(200));
  }
}

// PNG files below `dir` whose path contains `needle`.
int CountMatching(const fs::path& dir, const std::string& needle) {
  int n = 0;
  if (!fs::exists(dir)) return 0;
  for (const auto& e : fs::recursive_directory_iterator(dir))
    n += e.path().string().find(needle) != std::string::npos && e.path().extension() == ".png";
  return n;
}

bool IsTempName(const std::string& name) { return name.find(".tmp") != std::string::npos; }

// What a kill may leave: every file under a final name equals the complete run's, and each
// frame record comes with all of its frame's images.
void ExpectNothingPartial(const fs::path& staging, const std::map<std::string, std::string>& complete,
                          const std::string& moment) {
  SCOPED_TRACE("killed " + moment);
  int records = 0;
  for (const auto& [rel, bytes] : Snapshot(staging)) {
    const std::string name = fs::path(rel).filename().string();
    if (IsTempName(name)) continue;  // a write the kill cut short; --resume removes it
    if (rel.rfind(".gtforge_partial/", 0) == 0) {
      if (name == "run.txt") continue;
      ++records;  // .gtforge_partial/{split}/{scene}/{im}.json
      const fs::path r(rel);
      const int scene = std::stoi(r.parent_path().filename().string()), im = std::stoi(r.stem().string());
      char scene_dir[32], stem[16];
      std::snprintf(scene_dir, sizeof(scene_dir), "train_pbr/%06d/", scene);
      std::snprintf(stem, sizeof(stem), "%06d", im);
      for (const auto& [path, _] : complete) {
        const std::string file = fs::path(path).filename().string();
        if (path.rfind(scene_dir, 0) == 0 && file.rfind(stem, 0) == 0 && fs::path(path).extension() == ".png") {
          EXPECT_TRUE(fs::exists(staging / path)) << rel << " is recorded but " << path << " is missing";
        }
      }
      continue;
    }
    ASSERT_TRUE(complete.count(rel)) << rel << " is not a file of the complete dataset";
    EXPECT_TRUE(bytes == complete.at(rel)) << rel << " differs from the complete run's (partial?)";
  }
  ::testing::Test::RecordProperty("records_" + moment, records);
}

TEST(RenderKill, KilledAtSeveralMomentsResumesByteIdentical) {
  TempDir dir;
  nlohmann::json spec = testing::SmallSpec();
  spec["frames_per_scene"] = 6;
  spec["camera"] = {{"K", {300, 0, 127.5, 0, 300, 95.5, 0, 0, 1}}, {"width", 256}, {"height", 192}};
  const fs::path spec_file = dir / "spec.json";
  WriteFileAtomic(spec_file, spec.dump());
  const auto complete_run = testing::RunGtforge("render " + Q(spec_file) + " -q -j 2 -o " + Q(dir / "complete"));
  ASSERT_EQ(complete_run.exit_code, 0) << complete_run.output;
  const auto complete = Snapshot(dir / "complete");

  const fs::path out = dir / "out", staging = dir / ".out.gtforge-partial";
  const fs::path records = staging / ".gtforge_partial" / "train_pbr";
  auto count_records = [&] {
    int n = 0;
    if (fs::exists(records))
      for (const auto& e : fs::recursive_directory_iterator(records)) n += e.path().extension() == ".json";
    return n;
  };
  const std::vector<std::pair<std::string, std::function<bool()>>> moments = {
      {"at the first image, before any record", [&] { return CountMatching(staging / "train_pbr", "/rgb/") > 0; }},
      {"after 3 frame records", [&] { return count_records() >= 3; }},
      {"mid-way through scene 1's masks", [&] { return CountMatching(staging / "train_pbr" / "000001", "/mask/") >= 5; }},
      {"after 10 frame records", [&] { return count_records() >= 10; }},
  };
  bool resume = false;
  for (const auto& [name, moment] : moments) {
    std::vector<std::string> args{"render", spec_file.string(), "-q", "-j", "2", "-o", out.string()};
    if (resume) args.push_back("--resume");
    const pid_t pid = Spawn(args);
    ASSERT_GT(pid, 0);
    ASSERT_TRUE(KillWhen(pid, moment)) << "the run ended before the moment: " << name;
    EXPECT_FALSE(fs::exists(out)) << "a killed run publishes nothing";
    ExpectNothingPartial(staging, complete, name);
    resume = true;
  }
  const auto resumed = testing::RunGtforge("render " + Q(spec_file) + " -q -j 1 -o " + Q(out) + " --resume");
  ASSERT_EQ(resumed.exit_code, 0) << resumed.output;
  EXPECT_FALSE(testing::HasTempFiles(out));
  EXPECT_TRUE(Snapshot(out) == complete) << "the resumed dataset differs from the uninterrupted one";
  EXPECT_FALSE(fs::exists(staging));
}

}  // namespace
}  // namespace gtforge
