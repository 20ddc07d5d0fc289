// The data-loss sequences of the reliability report, run exactly as a user ran them: empty and
// dangerous -o paths, --overwrite over folders gtforge did not write, a run that dies while
// replacing a good dataset. Each must exit non-zero (or leave the old output) and lose nothing.
#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

#include "formats/atomic_file.h"
#include "formats/output_folder.h"
#include "tests/test_util.h"

namespace gtforge {
namespace {

namespace fs = std::filesystem;
using testing::Q;
using testing::RunGtforge;
using testing::RunGtforgeIn;
using testing::Snapshot;
using testing::SourceDir;
using testing::TempDir;

fs::path Samples() { return SourceDir() / "samples"; }

// A 2-frame spec on the sample models, fast to render.
fs::path TinySpec(const TempDir& dir) {
  const std::string models = (Samples() / "models").string();
  const nlohmann::json spec = nlohmann::json::parse(R"({
    "seed": 3, "scenes": 1, "frames_per_scene": 2,
    "camera": {"K": [120, 0, 47.5, 0, 120, 35.5, 0, 0, 1], "width": 96, "height": 72},
    "models": [{"obj_id": 1, "path": ")" + models + R"(/torus.ply"}],
    "placement": {"count": 1, "area": [0.2, 0.2]},
    "cameras": {"type": "hemisphere", "distance": [0.5, 0.6], "elevation_deg": [40, 60]},
    "lights": [{"position": [0.4, -0.3, 1.5], "intensity": 0.8}]
  })");
  WriteFileAtomic(dir / "spec.json", spec.dump());
  return dir / "spec.json";
}

// A user's working folder: a thesis and a subfolder of results.
fs::path UserFolder(const TempDir& dir) {
  const fs::path home = dir / "home";
  WriteFileAtomic(home / "thesis.tex", "\\chapter{Results}");
  WriteFileAtomic(home / "results" / "table.csv", "1,2,3");
  return home;
}

TEST(OutputSafety, RenderIntoEmptyPathOrWorkingFolderIsRefusedAndDeletesNothing) {
  TempDir dir;
  const fs::path spec = TinySpec(dir), home = UserFolder(dir);
  const auto before = Snapshot(home);
  auto r = RunGtforgeIn(home, "render " + Q(spec) + " -q -o ''");
  EXPECT_NE(r.exit_code, 0) << r.output;
  EXPECT_NE(r.output.find("empty"), std::string::npos) << r.output;
  r = RunGtforgeIn(home, "render " + Q(spec) + " -q -o . --overwrite");
  EXPECT_NE(r.exit_code, 0) << r.output;
  EXPECT_NE(r.output.find("working folder"), std::string::npos) << r.output;
  r = RunGtforgeIn(home / "results", "render " + Q(spec) + " -q -o .. --overwrite");
  EXPECT_NE(r.exit_code, 0) << r.output;
  EXPECT_EQ(Snapshot(home), before);
  EXPECT_EQ(std::distance(fs::directory_iterator(home), fs::directory_iterator()), 2) << "no staging left behind";
}

TEST(OutputSafety, OverwriteNeedsAManifestNotJustCameraJson) {
  TempDir dir;
  const fs::path spec = TinySpec(dir), out = dir / "out";
  WriteFileAtomic(out / "camera.json", "{}");
  WriteFileAtomic(out / "my_notes.txt", "do not lose");
  const auto before = Snapshot(out);
  const auto r = RunGtforge("render " + Q(spec) + " -q -o " + Q(out) + " --overwrite");
  EXPECT_EQ(r.exit_code, 1) << r.output;
  EXPECT_NE(r.output.find("no .gtforge-manifest.json"), std::string::npos) << r.output;
  EXPECT_EQ(Snapshot(out), before);
  // A gtforge dataset the user added a file to is refused too, naming the file.
  ASSERT_EQ(RunGtforge("render " + Q(spec) + " -q -o " + Q(dir / "ds")).exit_code, 0);
  WriteFileAtomic(dir / "ds" / "train_pbr" / "labels_by_hand.json", "[]");
  const auto r2 = RunGtforge("render " + Q(spec) + " -q -o " + Q(dir / "ds") + " --overwrite");
  EXPECT_EQ(r2.exit_code, 1);
  EXPECT_NE(r2.output.find("train_pbr/labels_by_hand.json"), std::string::npos) << r2.output;
  EXPECT_TRUE(fs::exists(dir / "ds" / "train_pbr" / "labels_by_hand.json"));
}

TEST(OutputSafety, AFailedOverwriteLeavesThePreviousDatasetAsItWas) {
  TempDir dir;
  const fs::path spec = TinySpec(dir), out = dir / "out";
  ASSERT_EQ(RunGtforge("render " + Q(spec) + " -q -o " + Q(out)).exit_code, 0);
  const auto good = Snapshot(out);
  ASSERT_TRUE(good.count("camera.json"));
  // Killed after one frame (--stop-after-frames exits as a kill would, without cleaning up).
  const auto killed = RunGtforge("render " + Q(spec) + " -q -o " + Q(out) + " --overwrite --stop-after-frames 1");
  ASSERT_EQ(killed.exit_code, 75) << killed.output;
  EXPECT_EQ(Snapshot(out), good);
  // Its partial output waits beside it; --resume --overwrite finishes and swaps in the same dataset.
  EXPECT_TRUE(fs::exists(dir / ".out.gtforge-partial"));
  const auto resumed = RunGtforge("render " + Q(spec) + " -q -o " + Q(out) + " --overwrite --resume");
  ASSERT_EQ(resumed.exit_code, 0) << resumed.output;
  EXPECT_EQ(Snapshot(out), good);
  EXPECT_FALSE(fs::exists(dir / ".out.gtforge-partial"));
}

TEST(OutputSafety, ArucoOverlaysNeverReplaceAForeignFolderOrAFile) {
  TempDir dir;
  const std::string aruco = (Samples() / "aruco").string();
  ASSERT_EQ(RunGtforge("aruco simulate --board " + aruco + "/board.json --objects " + aruco + "/objects.json -o " +
                       Q(dir / "capture") + " --frames 2 -q").exit_code, 0);
  const std::string track = "aruco track " + Q(dir / "capture" / "rgb") + " --camera " +
                            Q(dir / "capture" / "camera.json") + " --board " + aruco + "/board.json -q -o " +
                            Q(dir / "track.json") + " --overwrite --overlays ";
  WriteFileAtomic(dir / "photos" / "holiday.jpg", "jpeg");
  auto r = RunGtforge(track + Q(dir / "photos"));
  EXPECT_EQ(r.exit_code, 1) << r.output;
  EXPECT_EQ(ReadFileBytes(dir / "photos" / "holiday.jpg"), "jpeg");
  WriteFileAtomic(dir / "report.pdf", "pdf");
  r = RunGtforge(track + Q(dir / "report.pdf"));
  EXPECT_EQ(r.exit_code, 1) << r.output;
  EXPECT_NE(r.output.find("not a folder"), std::string::npos) << r.output;
  EXPECT_EQ(ReadFileBytes(dir / "report.pdf"), "pdf");
  EXPECT_FALSE(fs::exists(dir / "track.json")) << "a refused run writes nothing";
  // Its own overlays it replaces.
  ASSERT_EQ(RunGtforge(track + Q(dir / "overlays")).exit_code, 0);
  ASSERT_EQ(RunGtforge(track + Q(dir / "overlays")).exit_code, 0);
  // A foreign file named as the track result is not replaced.
  WriteFileAtomic(dir / "mine.json", "{}");
  r = RunGtforge("aruco track " + Q(dir / "capture" / "rgb") + " --camera " + Q(dir / "capture" / "camera.json") +
                 " --board " + aruco + "/board.json -q -o " + Q(dir / "mine.json") + " --overwrite");
  EXPECT_EQ(r.exit_code, 1) << r.output;
  EXPECT_EQ(ReadFileBytes(dir / "mine.json"), "{}");
}

TEST(OutputSafety, PvnetExportNeverWipesAForeignFolder) {
  TempDir dir;
  const fs::path spec = TinySpec(dir);
  ASSERT_EQ(RunGtforge("render " + Q(spec) + " -q -o " + Q(dir / "ds")).exit_code, 0);
  WriteFileAtomic(dir / "work" / "paper.tex", "tex");
  const std::string exp = "export pvnet " + Q(dir / "ds") + " --scene 0 --obj-id 1 --overwrite -o ";
  const auto r = RunGtforge(exp + Q(dir / "work"));
  EXPECT_EQ(r.exit_code, 1) << r.output;
  EXPECT_EQ(ReadFileBytes(dir / "work" / "paper.tex"), "tex");
  ASSERT_EQ(RunGtforge(exp + Q(dir / "pvnet")).exit_code, 0) << RunGtforge(exp + Q(dir / "pvnet")).output;
  EXPECT_EQ(RunGtforge(exp + Q(dir / "pvnet")).exit_code, 0) << "its own export it replaces";
}

TEST(OutputSafety, FilesystemRootAndEmptyPathsAreRefusedByEveryWriter) {
  TempDir dir;
  const fs::path scans = Samples() / "scannet";
  const std::string eval = "eval det --gt " + Q(Samples() / "eval" / "gt.json") + " --pred " +
                           Q(Samples() / "eval" / "pred.json") + " -o ";
  const std::vector<std::string> commands = {
      eval + "/",
      eval + "''",
      "keypoints " + Q(Samples() / "models" / "torus.ply") + " -o /",
      "scannet export " + Q(scans / "scene0000_00") + " -q -o /",
      "scannet images " + Q(scans / "scene0001_00") + " -q -o /",
      "scannet images " + Q(scans / "scene0001_00") + " -q -o ''",
      "render " + Q(Samples() / "scannet_scene.json") + " --layout scannet -q -o /",
  };
  for (const std::string& c : commands) {
    const auto r = RunGtforgeIn(dir.path(), c);
    EXPECT_NE(r.exit_code, 0) << c << ": " << r.output;
    EXPECT_TRUE(r.output.find("filesystem root") != std::string::npos || r.output.find("empty") != std::string::npos ||
                r.output.find("working folder") != std::string::npos)
        << c << ": " << r.output;
    EXPECT_TRUE(fs::is_empty(dir.path())) << c;
  }
  for (const char* name : {"metrics.json", "scene0000_00_vert.npy", "scene0001_00", "scans", kManifestName})
    EXPECT_FALSE(fs::exists(fs::path("/") / name)) << name;
}

}  // namespace
}  // namespace gtforge
