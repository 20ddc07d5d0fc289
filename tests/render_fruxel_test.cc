// gtforge render --fruxel: the fruxel pass runs on the dataset just written and gives the same
// files as `gtforge fruxel` on it; bad fruxel parameters are refused before anything is rendered.
#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

#include "formats/atomic_file.h"
#include "formats/npy.h"
#include "tests/test_util.h"

namespace gtforge {
namespace {

namespace fs = std::filesystem;
using testing::CountFiles;
using testing::RunGtforge;
using testing::Q;
using testing::TempDir;

// testing::SmallSpec, 1 scene x 2 frames.
void WriteOneSceneSpec(const TempDir& dir) {
  nlohmann::json spec = testing::SmallSpec();
  spec["scenes"] = 1;
  spec["frames_per_scene"] = 2;
  WriteFileAtomic(dir / "spec.json", spec.dump());
}

TEST(RenderFruxel, WritesTheFruxelPassAndMatchesGtforgeFruxel) {
  TempDir dir;
  WriteOneSceneSpec(dir);
  const std::string fruxel_args = "--near 0.1 --far 1.2 --slices 48 --downsample 4 --labels instance";
  std::string render_args;
  for (const std::string a : {"near 0.1", "far 1.2", "slices 48", "downsample 4", "labels instance"}) render_args += " --fruxel-" + a;
  auto r = RunGtforge("render " + Q(dir / "spec.json") + " -o " + Q(dir / "out") + " -q -j 2 --fruxel" + render_args +
                      " --fruxel-zgan " + Q(dir / "zgan"));
  ASSERT_EQ(r.exit_code, 0) << r.output;
  EXPECT_NE(r.output.find("fruxel: 1 scene(s), 2 frame(s)"), std::string::npos) << r.output;
  const fs::path scene = dir / "out" / "train_pbr" / "000000";
  const auto json = nlohmann::json::parse(ReadFileBytes(scene / "scene_fruxel.json"));
  EXPECT_EQ(json["slices"], 48);
  EXPECT_EQ(json["labels"], "instance");
  for (const char* im : {"000000", "000001"}) {
    const NpyArray a = ReadNpy(scene / "fruxel" / (std::string(im) + ".npy"));
    EXPECT_EQ(a.dtype, NpyDtype::kU2);
    EXPECT_EQ(a.shape, (std::vector<size_t>{24, 32, 48}));
    long long on = 0;
    for (size_t c = 0; c < a.size(); ++c) on += a.data[2 * c] != 0;
    EXPECT_GT(on, 100) << im;
    EXPECT_TRUE(fs::exists(dir / "zgan" / "FruxelModels" / ("train_pbr_000000_" + std::string(im) + ".npy")));
    EXPECT_TRUE(fs::exists(dir / "zgan" / "ColorImages" / ("train_pbr_000000_" + std::string(im) + ".png")));
  }
  // The same pass run by `gtforge fruxel` on the written dataset gives the same bytes.
  const std::string first = ReadFileBytes(scene / "fruxel" / "000001.npy");
  r = RunGtforge("fruxel " + Q(dir / "out") + " " + fruxel_args + " -q -j 1 --overwrite");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  EXPECT_EQ(ReadFileBytes(scene / "fruxel" / "000001.npy"), first);
}

TEST(RenderFruxel, BadFruxelParametersWriteNothing) {
  TempDir dir;
  WriteOneSceneSpec(dir);
  struct Case {
    std::string args, expect;
  };
  // Usage errors (exit 2): options the command line cannot combine, or values the grid rejects.
  for (const Case& c : {Case{"--fruxel --fruxel-downsample 5", "does not divide the image size 128x96"},
                        Case{"--fruxel --fruxel-near 1 --fruxel-far 0.5", "less than far"},
                        Case{"--fruxel --fruxel-slices 0", "slices must be >= 1"},
                        Case{"--fruxel --fruxel-fraction", "--fruxel-fraction needs --fruxel-rule supersample"},
                        Case{"--fruxel --fruxel-zgan-only", "--fruxel-zgan-only needs --fruxel-zgan"},
                        Case{"--fruxel --layout sixd", "--fruxel needs --layout bop"},
                        Case{"--fruxel-slices 64", "--fruxel-slices needs --fruxel"}}) {
    const auto r = RunGtforge("render " + Q(dir / "spec.json") + " -o " + Q(dir / "out") + " -q " + c.args);
    EXPECT_EQ(r.exit_code, 2) << c.args << ": " << r.output;
    EXPECT_NE(r.output.find(c.expect), std::string::npos) << c.args << ": " << r.output;
    EXPECT_EQ(std::count(r.output.begin(), r.output.end(), '\n'), 1) << "one line: " << r.output;
    EXPECT_FALSE(fs::exists(dir / "out")) << c.args << " wrote something";
  }
}

}  // namespace
}  // namespace gtforge
