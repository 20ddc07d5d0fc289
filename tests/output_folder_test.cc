// The output policy (formats/output_folder.h): path refusals, manifests, --overwrite only over
// what gtforge wrote, staged swaps that leave the old output as it was until Commit().
#include "formats/output_folder.h"

#include <gtest/gtest.h>
#include <unistd.h>

#include <stdexcept>

#include "formats/atomic_file.h"
#include "tests/test_util.h"

namespace gtforge {
namespace {

namespace fs = std::filesystem;
using testing::ErrorOf;
using testing::Snapshot;
using testing::TempDir;

// Runs `f` with `dir` as the working folder.
template <typename F>
void InFolder(const fs::path& dir, F f) {
  const fs::path before = fs::current_path();
  fs::current_path(dir);
  try {
    f();
  } catch (...) {
    fs::current_path(before);
    throw;
  }
  fs::current_path(before);
}

// Everything in `dir` but the manifest.
std::map<std::string, std::string> UserFiles(const fs::path& dir) {
  auto files = Snapshot(dir);
  files.erase(kManifestName);
  return files;
}

TEST(OutputFolderPath, RefusesEmptyRootWorkingFolderAncestorsAndFiles) {
  TempDir dir;
  fs::create_directories(dir / "work" / "sub");
  WriteFileAtomic(dir / "work" / "thesis.tex", "x");
  InFolder(dir / "work", [&] {
    EXPECT_NE(ErrorOf([] { CheckOutputFolderPath(""); }).find("empty"), std::string::npos);
    EXPECT_NE(ErrorOf([] { CheckOutputFolderPath("/"); }).find("filesystem root"), std::string::npos);
    EXPECT_NE(ErrorOf([] { CheckOutputFolderPath("."); }).find("working folder"), std::string::npos);
    EXPECT_NE(ErrorOf([] { CheckOutputFolderPath("./"); }).find("working folder"), std::string::npos);
    EXPECT_NE(ErrorOf([] { CheckOutputFolderPath(".."); }).find("ancestors"), std::string::npos);
    EXPECT_NE(ErrorOf([] { CheckOutputFolderPath("sub/.."); }).find("working folder"), std::string::npos);
    EXPECT_NE(ErrorOf([&] { CheckOutputFolderPath(dir.path()); }).find("ancestors"), std::string::npos);
    EXPECT_NE(ErrorOf([] { CheckOutputFolderPath("thesis.tex"); }).find("not a folder"), std::string::npos);
    EXPECT_NO_THROW(CheckOutputFolderPath("sub"));
    EXPECT_NO_THROW(CheckOutputFolderPath("new/deeper/"));
    EXPECT_NE(ErrorOf([] { CheckOutputFilePath("sub"); }).find("is a folder"), std::string::npos);
    EXPECT_NE(ErrorOf([] { CheckOutputFilePath(""); }).find("empty"), std::string::npos);
    EXPECT_NE(ErrorOf([] { CheckOutputFilePath("/board.png"); }).find("filesystem root"), std::string::npos);
    EXPECT_NO_THROW(CheckOutputFilePath("board.png"));
  });
  // A symbolic link to the working folder is the working folder.
  fs::create_directory_symlink(dir / "work", dir / "link");
  InFolder(dir / "work", [&] {
    EXPECT_NE(ErrorOf([&] { CheckOutputFolderPath(dir / "link"); }).find("working folder"), std::string::npos);
  });
}

TEST(StagedFolder, WritesAManifestAndReplacesOnlyWhatItWrote) {
  TempDir dir;
  const fs::path out = dir / "out";
  {
    StagedFolder s(out, {});
    WriteFileAtomic(s.path() / "a.txt", "1");
    WriteFileAtomic(s.path() / "sub" / "b.txt", "2");
    EXPECT_FALSE(fs::exists(out)) << "nothing is visible before Commit";
    s.Commit();
  }
  EXPECT_EQ(ReadManifest(out), (std::set<std::string>{"a.txt", "sub/b.txt"}));
  EXPECT_EQ(ListOutputFiles(out), (std::vector<std::string>{"a.txt", "sub/b.txt"}));
  // Without --overwrite: refused.
  EXPECT_NE(ErrorOf([&] { StagedFolder s(out, {}); }).find("--overwrite"), std::string::npos);
  // With it: the old content goes, the new comes.
  {
    StagedFolder s(out, {true});
    WriteFileAtomic(s.path() / "c.txt", "3");
    EXPECT_EQ(ReadFileBytes(out / "a.txt"), "1") << "the old output stays until Commit";
    s.Commit();
  }
  EXPECT_EQ(UserFiles(out), (std::map<std::string, std::string>{{"c.txt", "3"}}));
  // A run that fails before Commit leaves the previous output as it was, and no staging behind.
  const auto before = Snapshot(out);
  try {
    StagedFolder s(out, {true});
    WriteFileAtomic(s.path() / "half.txt", "?");
    throw std::runtime_error("out of memory");
  } catch (const std::runtime_error&) {
  }
  EXPECT_EQ(Snapshot(out), before);
  EXPECT_EQ(testing::CountFiles(dir.path()), 2) << "only out/c.txt and its manifest";
}

TEST(StagedFolder, OverwriteRefusesFoldersHoldingFilesGtforgeDidNotWrite) {
  TempDir dir;
  const fs::path out = dir / "out";
  {
    StagedFolder s(out, {});
    WriteFileAtomic(s.path() / "camera.json", "{}");
    s.Commit();
  }
  WriteFileAtomic(out / "notes" / "thesis.tex", "mine");
  const std::string e = ErrorOf([&] { StagedFolder s(out, {true}); });
  EXPECT_NE(e.find("notes/thesis.tex is not in"), std::string::npos) << e;
  EXPECT_EQ(ReadFileBytes(out / "notes" / "thesis.tex"), "mine");
  // camera.json alone is no proof: a folder without a manifest is never replaced.
  fs::create_directories(dir / "user");
  WriteFileAtomic(dir / "user" / "camera.json", "{}");
  WriteFileAtomic(dir / "user" / "data.bin", "precious");
  const std::string e2 = ErrorOf([&] { StagedFolder s(dir / "user", {true}); });
  EXPECT_NE(e2.find("has no .gtforge-manifest.json"), std::string::npos) << e2;
  EXPECT_EQ(ReadFileBytes(dir / "user" / "data.bin"), "precious");
  // A file put there while a run works is found again at Commit.
  fs::remove_all(out / "notes");
  {
    StagedFolder s(out, {true});
    WriteFileAtomic(s.path() / "camera.json", "{\"new\": 1}");
    WriteFileAtomic(out / "late.txt", "written meanwhile");
    EXPECT_NE(ErrorOf([&] { s.Commit(); }).find("late.txt"), std::string::npos);
  }
  EXPECT_EQ(ReadFileBytes(out / "late.txt"), "written meanwhile");
  EXPECT_EQ(ReadFileBytes(out / "camera.json"), "{}");
}

TEST(StagedFolder, ResumablePartialOutlivesAFailedRun) {
  TempDir dir;
  const fs::path out = dir / "out";
  const StagedFolder::Options fresh{false, true, false}, resume{false, true, true}, discard{true, true, false};
  try {
    StagedFolder s(out, fresh);
    WriteFileAtomic(s.path() / "frame0.png", "f0");
    throw std::runtime_error("killed");
  } catch (const std::runtime_error&) {
  }
  EXPECT_TRUE(fs::exists(dir / ".out.gtforge-partial" / "frame0.png"));
  EXPECT_FALSE(fs::exists(out));
  EXPECT_NE(ErrorOf([&] { StagedFolder s(out, fresh); }).find("--resume"), std::string::npos);
  {
    StagedFolder s(out, resume);
    EXPECT_TRUE(s.resumed());
    EXPECT_EQ(ReadFileBytes(s.path() / "frame0.png"), "f0");
    WriteFileAtomic(s.path() / "frame1.png", "f1");
    s.Commit();
  }
  EXPECT_EQ(ListOutputFiles(out), (std::vector<std::string>{"frame0.png", "frame1.png"}));
  EXPECT_FALSE(fs::exists(dir / ".out.gtforge-partial"));
  // --resume over a complete output: nothing to continue.
  EXPECT_NE(ErrorOf([&] { StagedFolder s(out, resume); }).find("no interrupted gtforge run"), std::string::npos);
  // --overwrite discards a leftover partial.
  fs::create_directories(dir / ".out.gtforge-partial");
  WriteFileAtomic(dir / ".out.gtforge-partial" / "stale.png", "x");
  {
    StagedFolder s(out, discard);
    EXPECT_FALSE(s.resumed());
    EXPECT_FALSE(fs::exists(s.path() / "stale.png"));
    WriteFileAtomic(s.path() / "new.png", "n");
    s.Commit();
  }
  EXPECT_EQ(ListOutputFiles(out), (std::vector<std::string>{"new.png"}));
}

TEST(StagedParts, AddsToASharedFolderAndReplacesOnlyItsOwnParts) {
  TempDir dir;
  const fs::path out = dir / "shared";
  fs::create_directories(out);
  WriteFileAtomic(out / "readme.txt", "the user's");
  {
    StagedParts s(out, {"scene0_vert.npy", "scene0"}, false);
    WriteFileAtomic(s.path("scene0_vert.npy"), "v0");
    WriteFileAtomic(s.path("scene0") / "a.jpg", "a");
    WriteFileAtomic(s.path("scene0") / "b.jpg", "b");
    EXPECT_FALSE(fs::exists(out / "scene0_vert.npy"));
    s.Commit();
  }
  EXPECT_EQ(ReadManifest(out), (std::set<std::string>{"scene0/a.jpg", "scene0/b.jpg", "scene0_vert.npy"}));
  EXPECT_NE(ErrorOf([&] { StagedParts s(out, {"scene0_vert.npy"}, false); }).find("--overwrite"), std::string::npos);
  EXPECT_NE(ErrorOf([&] { StagedParts s(out, {"readme.txt"}, true); }).find("readme.txt"), std::string::npos);
  // A folder part is replaced whole: files of the old run that the new one does not write go.
  {
    StagedParts s(out, {"scene0", "scene1"}, true);
    WriteFileAtomic(s.path("scene0") / "a.jpg", "A");
    WriteFileAtomic(s.path("scene1") / "c.jpg", "c");
    s.Commit();
  }
  EXPECT_EQ(UserFiles(out), (std::map<std::string, std::string>{{"readme.txt", "the user's"},
                                                                  {"scene0/a.jpg", "A"},
                                                                  {"scene0_vert.npy", "v0"},
                                                                  {"scene1/c.jpg", "c"}}));
  EXPECT_EQ(ReadManifest(out), (std::set<std::string>{"scene0/a.jpg", "scene0_vert.npy", "scene1/c.jpg"}));
  // A user's file inside an own folder part blocks its replacement.
  WriteFileAtomic(out / "scene1" / "mine.jpg", "m");
  EXPECT_NE(ErrorOf([&] { StagedParts s(out, {"scene1"}, true); }).find("scene1/mine.jpg"), std::string::npos);
  // Failure before Commit: nothing changes, no staging is left, a created root goes again.
  const auto before = Snapshot(out);
  { StagedParts s(out, {"scene2"}, false); WriteFileAtomic(s.path("scene2") / "x", "x"); }
  EXPECT_EQ(Snapshot(out), before);
  EXPECT_NO_THROW(StagedParts(dir / "fresh", {"f.txt"}, false));
  EXPECT_FALSE(fs::exists(dir / "fresh"));
}

TEST(StagedFile, ReplacesOnlyAFileItWrote) {
  TempDir dir;
  WriteFileAtomic(dir / "thesis.png", "my figure");
  EXPECT_NE(ErrorOf([&] { StagedFile f(dir / "thesis.png", false); }).find("--overwrite"), std::string::npos);
  EXPECT_NE(ErrorOf([&] { StagedFile f(dir / "thesis.png", true); }).find("gtforge did not write it"),
            std::string::npos);
  EXPECT_EQ(ReadFileBytes(dir / "thesis.png"), "my figure");
  for (const char* bytes : {"board v1", "board v2"}) {
    StagedFile f(dir / "board.png", true);
    EXPECT_EQ(f.path().extension(), ".png") << "writers that look at the extension still can";
    WriteFileAtomic(f.path(), bytes);
    f.Commit();
  }
  EXPECT_EQ(ReadFileBytes(dir / "board.png"), "board v2");
  EXPECT_EQ(ReadManifest(dir.path()), (std::set<std::string>{"board.png"}));
}

TEST(StagedFolder, LeftoversOfKilledRunsAreCleanedUpThoseOfLiveOnesKept) {
  TempDir dir;
  const fs::path dead = dir / ".out.gtforge-staging-999999999-0", live = dir / (".out.gtforge-staging-" +
                                                                             std::to_string(::getpid()) + "-77");
  WriteFileAtomic(dead / "half.png", "x");
  WriteFileAtomic(live / "half.png", "x");
  {
    StagedFolder s(dir / "out", {});
    s.Commit();
  }
  EXPECT_FALSE(fs::exists(dead));
  EXPECT_TRUE(fs::exists(live)) << "a running process's staging is never touched";
}

TEST(Manifest, ACorruptManifestIsAnErrorNotAPass) {
  TempDir dir;
  WriteFileAtomic(dir / "out" / kManifestName, "{\"files\": 3}");
  WriteFileAtomic(dir / "out" / "a", "a");
  EXPECT_NE(ErrorOf([&] { StagedFolder s(dir / "out", {true}); }).find("not a gtforge manifest"), std::string::npos);
  EXPECT_EQ(ReadFileBytes(dir / "out" / "a"), "a");
}

}  // namespace
}  // namespace gtforge
