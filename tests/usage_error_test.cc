// Usage errors exit 2 with one line naming the option, before anything is written (DESIGN.md §2):
// option values and combinations that the pipelines reject, not only those CLI11 parses.
#include <gtest/gtest.h>

#include <filesystem>
#include <string>
#include <vector>

#include "formats/npy.h"
#include "tests/test_util.h"

namespace gtforge {
namespace {

namespace fs = std::filesystem;
using testing::Q;
using testing::RunGtforge;
using testing::SourceDir;
using testing::TempDir;

struct UsageCase {
  const char* name;
  std::string args;    // after "gtforge "
  const char* expect;  // a piece of the message
};

TEST(UsageErrors, ExitTwoWithOneLineAndWriteNothing) {
  TempDir dir;
  // A 4x3 fruxel volume of 5 slices ('|u1', shape (H, W, D)), valid in itself.
  std::vector<uint8_t> fruxel(3 * 4 * 5, 0);
  fruxel[7] = 1;
  WriteNpy(dir / "f.npy", NpyDtype::kU1, {3, 4, 5}, fruxel.data(), fruxel.size());
  const fs::path out = dir / "out";  // outputs go here; it must stay empty
  fs::create_directory(out);
  const std::string f = Q(dir / "f.npy");
  const std::string board = Q(SourceDir() / "samples/aruco/board.json");
  const std::string objects = Q(SourceDir() / "samples/aruco/objects.json");
  const std::vector<UsageCase> cases = {
      {"voxel grid as png", "fruxel convert " + f + " --to voxel --fov 60 -o " + Q(out / "v.png"),
       "a voxel grid is written as .npy or .npz"},
      {"silhouette as npy", "fruxel convert " + f + " --to silhouette -o " + Q(out / "s.npy"),
       "a silhouette is written as .png"},
      {"K and fov", "fruxel convert " + f + " --K 100,100,2,1.5 --fov 60 -o " + Q(out / "d.npy"),
       "give --K or --fov, not both"},
      {"voxel needs a camera", "fruxel convert " + f + " --to voxel -o " + Q(out / "v.npy"),
       "needs the camera: --K fx,fy,cx,cy or --fov DEG"},
      {"from-voxel without dims", "fruxel convert " + f + " --from-voxel -o " + Q(out / "x.npy"),
       "--from-voxel needs --fruxel-dims"},
      {"downsample 0", "fruxel convert " + f + " --downsample 0 -o " + Q(out / "d.npy"), "--downsample must be >= 1"},
      {"show as jpg", "fruxel show " + f + " -o " + Q(out / "s.jpg"), "fruxel show writes a .png"},
      {"keypoints of a file without -o", "keypoints " + Q(SourceDir() / "samples/models/cone.ply"),
       "-o,--output: required when the input is a mesh file"},
      {"occluded frame out of range",
       "aruco simulate --board " + board + " --objects " + objects + " --frames 4 --occluded 9 -o " + Q(out / "capture"),
       "--occluded: frame 9 is not in 0..3"},
      {"min above max distance",
       "aruco simulate --board " + board + " --objects " + objects + " --min-distance 0.9 --max-distance 0.5 -o " + Q(out / "capture"),
       "--min-distance is larger than --max-distance"},
  };
  for (const UsageCase& c : cases) {
    SCOPED_TRACE(c.name);
    const auto r = RunGtforge(c.args);
    EXPECT_EQ(r.exit_code, 2) << r.output;
    EXPECT_NE(r.output.find("gtforge: usage error: "), std::string::npos) << r.output;
    EXPECT_NE(r.output.find(c.expect), std::string::npos) << r.output;
    EXPECT_EQ(r.output.find('\n'), r.output.size() - 1) << "one line: " << r.output;
    EXPECT_TRUE(fs::is_empty(out)) << "wrote into " << out;
  }
}

}  // namespace
}  // namespace gtforge
