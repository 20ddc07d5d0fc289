// Photos as people take them (issue 12): phone JPEGs with an EXIF orientation are read as stored
// (the flag is not applied, K is the stored pixels'), a camera for the turned size is refused with
// a message that says why, and 4000x3000 photos tracked on a downscaled copy with corners refined
// at full resolution are as accurate as full-size detection.
#include <gtest/gtest.h>

#include <chrono>
#include <cmath>
#include <fstream>

#include "annotate/aruco.h"
#include "annotate/board_photo_sim.h"
#include "formats/aruco_io.h"
#include "formats/atomic_file.h"
#include "formats/image_io.h"
#include "formats/image_sequence.h"
#include "test_util.h"

namespace gtforge {
namespace {

using testing::RunGtforge;
using testing::SourceDir;
using testing::TempDir;
namespace fs = std::filesystem;

std::string BoardPath() { return (SourceDir() / "samples" / "aruco" / "board.json").string(); }

// An APP1 Exif segment (big-endian TIFF, IFD0 with one entry: Orientation = `orientation`),
// inserted right after SOI, as a phone writes it.
std::string WithExifOrientation(const std::string& jpeg, int orientation) {
  std::string tiff = std::string("MM\0\x2A\0\0\0\x08", 8) + std::string("\0\x01", 2) +  // header, 1 entry
                     std::string("\x01\x12\0\x03\0\0\0\x01", 8) +                        // tag 0x0112 SHORT x1
                     std::string(1, '\0') + std::string(1, static_cast<char>(orientation)) + std::string(2, '\0') +
                     std::string(4, '\0');  // next IFD: none
  const std::string payload = std::string("Exif\0\0", 6) + tiff;
  const size_t len = payload.size() + 2;
  const std::string app1 = std::string("\xFF\xE1", 2) + static_cast<char>(len >> 8) + static_cast<char>(len & 0xFF) + payload;
  return jpeg.substr(0, 2) + app1 + jpeg.substr(2);
}

void WriteCameraJson(const fs::path& path, const PinholeCamera& p) {
  std::ofstream(path) << "{\"K\": [" << p.fx << ", 0, " << p.cx << ", 0, " << p.fy << ", " << p.cy
                      << ", 0, 0, 1], \"width\": " << p.width << ", \"height\": " << p.height << "}\n";
}

TEST(ArucoPhotoFiles, ExifRotatedJpegsAreTrackedAsStoredAndATurnedCameraIsRefused) {
  TempDir dir;
  BoardPhotoOptions o;
  o.board = ReadBoardSpec(BoardPath());
  o.camera.pinhole = {615, 615, 319.5, 239.5, 640, 480};
  const BoardPhotoSimulator sim(o);
  fs::create_directories(dir / "phone");
  std::vector<Rigid3> truth;
  for (int i = 0; i < 3; ++i) {
    truth.push_back(RandomBoardView(o.board, {}, 5, i));
    const std::string jpeg = EncodeJpeg(sim.Render(truth.back(), PhotoDefect::kNone, 5, i), 95, "test");
    WriteFileAtomic(dir / "phone" / ("IMG_" + std::to_string(i) + ".jpg"), WithExifOrientation(jpeg, 6));
  }
  // Read as stored: 640x480 although the flag says "display turned 90 degrees".
  const ImageSequence seq(dir / "phone");
  EXPECT_EQ(seq.Info(0).exif_orientation, 6);
  EXPECT_EQ(seq.Info(0).width, 640);
  const Image8 img = seq.Read(0);
  EXPECT_EQ(img.width, 640);
  EXPECT_EQ(img.height, 480);

  WriteCameraJson(dir / "camera.json", o.camera.pinhole);
  const auto r = RunGtforge("aruco track " + (dir / "phone").string() + " --camera " + (dir / "camera.json").string() +
                            " --board " + BoardPath() + " -o " + (dir / "t.json").string());
  ASSERT_EQ(r.exit_code, 0) << r.output;
  EXPECT_NE(r.output.find("3 JPEG(s), first IMG_0.jpg, carry an EXIF orientation: tracked as stored"),
            std::string::npos) << r.output;
  const TrackResult track = ReadTrackResult(dir / "t.json");
  for (int i = 0; i < 3; ++i) {
    ASSERT_TRUE(track.frames[i].accepted()) << track.frames[i].reason;
    EXPECT_LT((track.frames[i].cam_from_board->translation - truth[i].translation).norm(), 0.002);
  }
  // K of the turned (displayed) view: refused, saying why.
  PinholeCamera turned = {615, 615, 239.5, 319.5, 480, 640};
  WriteCameraJson(dir / "turned.json", turned);
  const auto t = RunGtforge("aruco track " + (dir / "phone").string() + " --camera " + (dir / "turned.json").string() +
                            " --board " + BoardPath() + " -o " + (dir / "t2.json").string());
  EXPECT_EQ(t.exit_code, 1);
  EXPECT_NE(t.output.find("IMG_0.jpg: image is 640x480, the camera " + (dir / "turned.json").string() +
                          " says 480x640 (the same size turned: gtforge reads pixels as stored, without the EXIF"),
            std::string::npos) << t.output;
  EXPECT_FALSE(fs::exists(dir / "t2.json"));
  // Labelled, the rotated JPEGs become PNGs of the stored pixels (a reader that applies the flag
  // would turn a copied JPEG away from K and the masks).
  const auto l = RunGtforge("aruco label --track " + (dir / "t.json").string() + " --objects " +
                            (SourceDir() / "samples" / "aruco" / "objects.json").string() + " -o " +
                            (dir / "bop").string() + " -q");
  ASSERT_EQ(l.exit_code, 0) << l.output;
  const fs::path rgb = dir / "bop" / "train_real" / "000000" / "rgb";
  EXPECT_TRUE(fs::exists(rgb / "000000.png"));
  EXPECT_FALSE(fs::exists(rgb / "000000.jpg"));
  const Image8 labelled = ReadPng8(rgb / "000000.png");
  EXPECT_EQ(labelled.width, 640);
  EXPECT_EQ(labelled.height, 480);
}

TEST(ArucoPhotoFiles, LargePhotosDetectedDownscaledKeepFullSizeAccuracy) {
  BoardPhotoOptions o;
  o.board = ReadBoardSpec(BoardPath());
  o.camera.pinhole = {3000, 3000, 1999.5, 1499.5, 4000, 3000};  // a 4000x3000 camera, 62 deg wide
  o.supersample = 1;
  o.px_per_metre = 8000;
  o.blur_sigma_px = 1.2;
  const BoardPhotoSimulator sim(o);
  TrackOptions downscaled, full;
  full.detect_max_side = 0;
  const BoardTracker fast(o.board, o.camera, downscaled), slow(o.board, o.camera, full);
  RandomViewOptions views;
  views.min_distance = 0.5, views.max_distance = 0.9;
  double err_fast = 0, err_slow = 0, rot_fast = 0, s_fast = 0, s_slow = 0;
  const int n = 2;
  for (int i = 0; i < n; ++i) {
    const Rigid3 truth = RandomBoardView(o.board, views, 21, i);
    const Image8 photo = sim.Render(truth, PhotoDefect::kNone, 21, i);
    auto t0 = std::chrono::steady_clock::now();
    const BoardDetection a = fast.Track(photo);
    auto t1 = std::chrono::steady_clock::now();
    const BoardDetection b = slow.Track(photo);
    auto t2 = std::chrono::steady_clock::now();
    s_fast += std::chrono::duration<double>(t1 - t0).count(), s_slow += std::chrono::duration<double>(t2 - t1).count();
    ASSERT_TRUE(a.track.accepted()) << i << ": " << a.track.reason;
    ASSERT_TRUE(b.track.accepted()) << i << ": " << b.track.reason;
    EXPECT_LT(a.detect_scale, 0.51);
    EXPECT_EQ(a.markers.size(), b.markers.size());
    err_fast += (a.track.cam_from_board->translation - truth.translation).norm();
    err_slow += (b.track.cam_from_board->translation - truth.translation).norm();
    rot_fast += std::abs(Eigen::AngleAxisd(a.track.cam_from_board->rotation.transpose() * truth.rotation).angle());
  }
  std::printf("4000x3000: downscaled detection + full-size refinement %.3f mm (%.4f deg), %.0f ms/photo; "
              "full-size detection %.3f mm, %.0f ms/photo\n", err_fast / n * 1000, rot_fast / n * 180 / M_PI,
              s_fast / n * 1000, err_slow / n * 1000, s_slow / n * 1000);
  EXPECT_LT(err_fast / n, 0.0005);
  EXPECT_LT(err_fast / n, 1.5 * err_slow / n + 0.0001);
}

}  // namespace
}  // namespace gtforge
