// `gtforge aruco calibrate` (issue 12): photos of the board simulated through a known lens with
// distortion (annotate/board_photo_sim.h), one of them through a different lens: the calibration
// recovers fx, fy, cx, cy within 0.5 % and k1 within 0.01, drops the odd photo as an outlier, and
// `aruco track` with the written camera JSON puts new photos within 1 mm of the truth.
#include <gtest/gtest.h>

#include <cmath>
#include <nlohmann/json.hpp>

#include "annotate/board_photo_sim.h"
#include "formats/atomic_file.h"
#include "formats/aruco_io.h"
#include "formats/image_io.h"
#include "test_util.h"

namespace gtforge {
namespace {

using testing::RunGtforge;
using testing::SourceDir;
using testing::TempDir;
namespace fs = std::filesystem;

std::string BoardPath() { return (SourceDir() / "samples" / "aruco" / "board.json").string(); }

CaptureCamera TrueLens() {
  CaptureCamera c;
  c.pinhole = {600, 606, 324.5, 236.0, 640, 480};
  c.distortion = {-0.16, 0.07, 0.0012, -0.0008, 0};
  return c;
}

// Writes photos name_0000.png ... of random views through `lens`; returns their poses.
std::vector<Rigid3> WritePhotos(const fs::path& dir, const std::string& name, const CaptureCamera& lens, int first,
                                int count, uint64_t seed) {
  BoardPhotoOptions o;
  o.board = ReadBoardSpec(BoardPath());
  o.camera = lens;
  const BoardPhotoSimulator sim(o);
  RandomViewOptions views;
  views.min_distance = 0.42, views.max_distance = 0.65, views.offset_fraction = 0.3;
  fs::create_directories(dir);
  std::vector<Rigid3> poses;
  for (int i = first; i < first + count; ++i) {
    poses.push_back(RandomBoardView(o.board, views, seed, i));
    char file[64];
    std::snprintf(file, sizeof(file), "%s_%04d.png", name.c_str(), i);
    WritePng(dir / file, sim.Render(poses.back(), PhotoDefect::kNone, seed, i), 1);
  }
  return poses;
}

TEST(ArucoCalibrate, RecoversAKnownLensAndDropsAnOddPhoto) {
  TempDir dir;
  const CaptureCamera lens = TrueLens();
  WritePhotos(dir / "photos", "shot", lens, 0, 20, 7);
  CaptureCamera other = lens;  // a different lens: strong pincushion instead of barrel
  other.distortion = {0.25, 0.0, 0, 0, 0};
  WritePhotos(dir / "photos", "shot", other, 20, 1, 7);
  const auto r = RunGtforge("aruco calibrate " + (dir / "photos").string() + " --board " + BoardPath() + " -o " +
                            (dir / "camera.json").string() + " -j 2 -q");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  std::printf("%s", r.output.c_str());
  const CaptureCamera c = ReadCaptureCamera(dir / "camera.json");
  const PinholeCamera& p = c.pinhole, &t = lens.pinhole;
  EXPECT_EQ(p.width, 640);
  EXPECT_EQ(p.height, 480);
  EXPECT_NEAR(p.fx, t.fx, 0.005 * t.fx);
  EXPECT_NEAR(p.fy, t.fy, 0.005 * t.fy);
  EXPECT_NEAR(p.cx, t.cx, 0.005 * t.cx);
  EXPECT_NEAR(p.cy, t.cy, 0.005 * t.cy);
  ASSERT_EQ(c.distortion.size(), 5u);
  EXPECT_NEAR(c.distortion[0], lens.distortion[0], 0.01);
  std::printf("fx %.3f%%  fy %.3f%%  cx %.3f%%  cy %.3f%% off; k1 %.4f (true %.4f), k2 %.4f (true %.4f)\n",
              100 * (p.fx / t.fx - 1), 100 * (p.fy / t.fy - 1), 100 * (p.cx / t.cx - 1), 100 * (p.cy / t.cy - 1),
              c.distortion[0], lens.distortion[0], c.distortion[1], lens.distortion[1]);
  // Per photo errors in the file; the odd photo is the one left out, as an outlier.
  const auto doc = nlohmann::json::parse(ReadFileBytes(dir / "camera.json"));
  const auto& images = doc.at("calibration").at("images");
  ASSERT_EQ(images.size(), 21u);
  for (size_t i = 0; i < images.size(); ++i) {
    EXPECT_EQ(images[i].at("used").get<bool>(), i != 20) << images[i].dump();
    EXPECT_GT(images[i].at("rms_px").get<double>(), 0) << images[i].dump();
  }
  EXPECT_NE(images[20].at("reason").get<std::string>().find("outlier"), std::string::npos);

  // New photos through the same lens, tracked with the calibrated camera.
  const std::vector<Rigid3> truth = WritePhotos(dir / "new", "new", lens, 100, 10, 8);
  const auto tr = RunGtforge("aruco track " + (dir / "new").string() + " --camera " + (dir / "camera.json").string() +
                             " --board " + BoardPath() + " -o " + (dir / "track.json").string() + " -j 2 -q");
  ASSERT_EQ(tr.exit_code, 0) << tr.output;
  const TrackResult track = ReadTrackResult(dir / "track.json");
  double worst = 0, sum = 0;
  int n = 0;
  for (size_t i = 0; i < truth.size(); ++i) {
    if (!track.frames[i].accepted()) continue;
    const double e = (track.frames[i].cam_from_board->translation - truth[i].translation).norm();
    worst = std::max(worst, e), sum += e, ++n;
  }
  std::printf("tracked with the calibrated camera: %d of %zu accepted, error mean %.3f mm, max %.3f mm\n", n,
              truth.size(), sum / n * 1000, worst * 1000);
  EXPECT_GE(n, 9);
  EXPECT_LT(worst, 0.001);
}

TEST(ArucoCalibrate, MixedImageSizesAreRefusedNamingTheFirstOddFile) {
  TempDir dir;
  CaptureCamera landscape;  // pinhole: the sizes are what matters here
  landscape.pinhole = {600, 600, 319.5, 239.5, 640, 480};
  WritePhotos(dir / "photos", "a", landscape, 0, 3, 3);
  CaptureCamera portrait;
  portrait.pinhole = {600, 600, 239.5, 319.5, 480, 640};
  WritePhotos(dir / "photos", "b", portrait, 3, 2, 3);
  const auto r = RunGtforge("aruco calibrate " + (dir / "photos").string() + " --board " + BoardPath() + " -o " +
                            (dir / "camera.json").string() + " -q");
  EXPECT_EQ(r.exit_code, 1) << r.output;
  EXPECT_NE(r.output.find("b_0003.png: image is 480x640, but a_0000.png (the first image) is 640x480"),
            std::string::npos)
      << r.output;
  EXPECT_FALSE(fs::exists(dir / "camera.json"));
}

}  // namespace
}  // namespace gtforge
