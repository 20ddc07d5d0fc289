// `gtforge aruco` on good and bad input: the board command's files, objects annotated in one
// frame, and the errors (unknown dictionary, a board that matches no marker, missing intrinsics,
// a model that does not load, unsafe output folders) with nothing partial written.
#include <gtest/gtest.h>

#include <fstream>
#include <nlohmann/json.hpp>
#include <opencv2/imgproc.hpp>
#include <opencv2/videoio.hpp>

#include "formats/aruco_io.h"
#include "formats/atomic_file.h"
#include "formats/bop_io.h"
#include "formats/dataset_paths.h"
#include "formats/image_io.h"
#include "test_util.h"

namespace gtforge {
namespace {

using testing::CountFiles;
using testing::RunGtforge;
using testing::SourceDir;
using testing::TempDir;
namespace fs = std::filesystem;

std::string Samples() { return (SourceDir() / "samples" / "aruco").string(); }

// A short simulated capture shared by the tests of this file (one process per test under CTest,
// so each makes its own: 4 frames).
void Simulate(const TempDir& dir) {
  const auto r = RunGtforge("aruco simulate --board " + Samples() + "/board.json --objects " + Samples() +
                            "/objects.json -o " + (dir / "capture").string() + " --frames 4 -q");
  ASSERT_EQ(r.exit_code, 0) << r.output;
}

TEST(ArucoCli, BoardWritesAnExactScalePngAndASpecTheOtherCommandsRead) {
  TempDir dir;
  const auto r = RunGtforge("aruco board -o " + (dir / "b.png").string() +
                            " --markers 3x4 --marker-length-mm 30 --separation-mm 6 --first-id 5 --dpi 254 --margin-mm 5");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  const ArucoBoardSpec b = ReadBoardSpec(dir / "b.json");
  EXPECT_EQ(b.markers_x, 3);
  EXPECT_EQ(b.markers_y, 4);
  EXPECT_EQ(b.first_id, 5);
  EXPECT_NEAR(b.marker_length, 0.030, 1e-12);
  EXPECT_NEAR(b.marker_separation, 0.006, 1e-12);
  const Image8 img = ReadPng8(dir / "b.png");
  // 254 DPI = 10 px/mm: (3 * 30 + 2 * 6) mm + 2 * 5 mm margins.
  EXPECT_EQ(img.width, 1020 + 100);
  EXPECT_EQ(img.height, 1380 + 100);
  EXPECT_NE(r.output.find("30.00 mm = 300.00 px"), std::string::npos) << "marker size in px reported: " << r.output;
  // Existing files are kept without --overwrite.
  EXPECT_EQ(RunGtforge("aruco board -o " + (dir / "b.png").string()).exit_code, 1);
}

TEST(ArucoCli, UnknownDictionaryIsRefusedAndNothingIsWritten) {
  TempDir dir;
  const auto r = RunGtforge("aruco board -o " + (dir / "b.png").string() + " --dictionary DICT_4X4_55");
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_NE(r.output.find("unknown dictionary \"DICT_4X4_55\""), std::string::npos) << r.output;
  EXPECT_EQ(CountFiles(dir.path()), 0);
  std::ofstream(dir / "bad_board.json") << R"({"dictionary": "DICT_4X4_50", "markers_x": 5, "markers_y": 7,
      "marker_length_mm": 40, "marker_seperation_mm": 10})";
  const auto t = RunGtforge("aruco track " + dir.path().string() + " --camera x.json --board " +
                            (dir / "bad_board.json").string() + " -o " + (dir / "t.json").string());
  EXPECT_EQ(t.exit_code, 1);
  EXPECT_NE(t.output.find("marker_seperation_mm: unknown key (did you mean \"marker_separation_mm\"?)"), std::string::npos)
      << t.output;
}

TEST(ArucoCli, ABoardThatMatchesNoMarkerIsAnErrorNamingTheBoard) {
  TempDir dir;
  ASSERT_NO_FATAL_FAILURE(Simulate(dir));
  // The capture shows ids 0..34; this board is ids 40..43 of the same dictionary.
  std::ofstream(dir / "other.json") << R"({"dictionary": "DICT_4X4_50", "markers_x": 2, "markers_y": 2,
      "marker_length_mm": 40, "marker_separation_mm": 10, "first_id": 40})";
  const std::string cap = (dir / "capture").string();
  const auto r = RunGtforge("aruco track " + cap + "/rgb --camera " + cap + "/camera.json --board " +
                            (dir / "other.json").string() + " -o " + (dir / "t.json").string() + " --overlays " +
                            (dir / "ov").string() + " -q");
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_NE(r.output.find("no frame shows a marker of the board"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("ids 40..43"), std::string::npos) << r.output;
  EXPECT_FALSE(fs::exists(dir / "t.json"));
  EXPECT_FALSE(fs::exists(dir / "ov"));
}

TEST(ArucoCli, MissingOrIncompleteIntrinsicsAreErrorsNamingTheFile) {
  TempDir dir;
  ASSERT_NO_FATAL_FAILURE(Simulate(dir));
  const std::string cap = (dir / "capture").string();
  auto r = RunGtforge("aruco track " + cap + "/rgb --camera " + (dir / "none.json").string() + " --board " + Samples() +
                      "/board.json -o " + (dir / "t.json").string());
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_NE(r.output.find("none.json"), std::string::npos) << r.output;
  std::ofstream(dir / "k.json") << R"({"K": [615, 0, 319.5, 0, 615, 239.5, 0, 0, 1], "width": 640})";
  r = RunGtforge("aruco track " + cap + "/rgb --camera " + (dir / "k.json").string() + " --board " + Samples() +
                 "/board.json -o " + (dir / "t.json").string());
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_NE(r.output.find("k.json: missing field \"height\""), std::string::npos) << r.output;
  // The wrong image size for the camera is caught per frame.
  std::ofstream(dir / "k2.json") << R"({"K": [615, 0, 319.5, 0, 615, 239.5, 0, 0, 1], "width": 1280, "height": 960})";
  r = RunGtforge("aruco track " + cap + "/rgb --camera " + (dir / "k2.json").string() + " --board " + Samples() +
                 "/board.json -o " + (dir / "t.json").string() + " -q");
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_NE(r.output.find(".png: image is 640x480, the camera"), std::string::npos) << r.output;
  EXPECT_FALSE(fs::exists(dir / "t.json"));
}

class ArucoLabel : public ::testing::Test {
 protected:
  void SetUp() override {
    ASSERT_NO_FATAL_FAILURE(Simulate(dir_));
    cap_ = (dir_ / "capture").string();
    const auto r = RunGtforge("aruco track " + cap_ + "/rgb --camera " + cap_ + "/camera.json --board " + Samples() +
                              "/board.json -o " + (dir_ / "track.json").string() + " -q");
    ASSERT_EQ(r.exit_code, 0) << r.output;
  }
  testing::CommandResult Label(const std::string& objects, const std::string& out, const std::string& extra = "") {
    return RunGtforge("aruco label --track " + (dir_ / "track.json").string() + " --objects " + objects + " -o " + out +
                      " -q " + extra);
  }
  TempDir dir_;
  std::string cap_;
};

TEST_F(ArucoLabel, AModelThatDoesNotLoadIsAnErrorAndNothingIsWritten) {
  nlohmann::json objects = nlohmann::json::parse(ReadFileBytes(fs::path(Samples()) / "objects.json"));
  for (auto& o : objects["objects"]) o["model"] = (fs::path(Samples()) / o["model"].get<std::string>()).string();
  objects["objects"][1]["model"] = (dir_ / "missing_model.ply").string();
  WriteFileAtomic(dir_ / "objects.json", objects.dump());
  const auto r = Label((dir_ / "objects.json").string(), (dir_ / "out").string());
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_NE(r.output.find("missing_model.ply"), std::string::npos) << r.output;
  EXPECT_FALSE(fs::exists(dir_ / "out"));
  for (const auto& e : fs::directory_iterator(dir_.path()))
    EXPECT_EQ(e.path().filename().string().find("staging"), std::string::npos) << e.path();
}

TEST_F(ArucoLabel, ExistingFoldersAreReplacedOnlyWhenTheyHoldADataset) {
  fs::create_directories(dir_ / "notes");
  std::ofstream(dir_ / "notes" / "todo.txt") << "keep me";
  const std::string objects = Samples() + "/objects.json";
  auto r = Label(objects, (dir_ / "notes").string());
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_NE(r.output.find("exists and is not empty"), std::string::npos) << r.output;
  r = Label(objects, (dir_ / "notes").string(), "--overwrite");
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_NE(r.output.find("has no .gtforge-manifest.json"), std::string::npos) << r.output;
  EXPECT_TRUE(fs::exists(dir_ / "notes" / "todo.txt"));
  ASSERT_EQ(Label(objects, (dir_ / "bop").string()).exit_code, 0);
  EXPECT_EQ(Label(objects, (dir_ / "bop").string(), "--overwrite").exit_code, 0);
}

TEST_F(ArucoLabel, AnObjectAnnotatedInOneFrameGetsThePosesOfAnObjectGivenOnTheBoard) {
  // Give object 1 by its pose in tracked frame 2 instead of on the board: every frame's label
  // must be the same as when its board pose is given (up to the round trip of mm text).
  ASSERT_EQ(Label(Samples() + "/objects.json", (dir_ / "board_given").string()).exit_code, 0);
  const BopScene ref = ReadBopSceneFolder(dir_ / "board_given" / "train_real" / "000000");
  const TrackResult track = ReadTrackResult(dir_ / "track.json");
  ASSERT_TRUE(track.frames[2].accepted());
  nlohmann::json objects = nlohmann::json::parse(ReadFileBytes(fs::path(Samples()) / "objects.json"));
  for (auto& o : objects["objects"]) o["model"] = (fs::path(Samples()) / o["model"].get<std::string>()).string();
  auto& o = objects["objects"][0];
  Rigid3 board_from_model(Eigen::Map<const Eigen::Matrix<double, 3, 3, Eigen::RowMajor>>(
                              o["board_R_m2b"].get<std::vector<double>>().data()),
                          Eigen::Map<const Eigen::Vector3d>(o["board_t_m2b"].get<std::vector<double>>().data()) / 1000);
  const Rigid3 cam_from_model = *track.frames[2].cam_from_board * board_from_model;
  o.erase("board_R_m2b");
  o.erase("board_t_m2b");
  o["frame"] = 2;
  Eigen::Matrix<double, 3, 3, Eigen::RowMajor> rm = cam_from_model.rotation;
  o["cam_R_m2c"] = std::vector<double>(rm.data(), rm.data() + 9);
  o["cam_t_m2c"] = std::vector<double>{cam_from_model.translation.x() * 1000, cam_from_model.translation.y() * 1000,
                                       cam_from_model.translation.z() * 1000};
  WriteFileAtomic(dir_ / "objects_in_frame.json", objects.dump());
  ASSERT_EQ(Label((dir_ / "objects_in_frame.json").string(), (dir_ / "frame_given").string()).exit_code, 0);
  const BopScene got = ReadBopSceneFolder(dir_ / "frame_given" / "train_real" / "000000");
  ASSERT_EQ(got.gt.size(), ref.gt.size());
  for (const auto& [im, gts] : ref.gt) {
    const Rigid3& a = gts[0].cam_from_model;
    const Rigid3& b = got.gt.at(im)[0].cam_from_model;
    EXPECT_LT((a.translation - b.translation).norm(), 1e-6) << "im " << im;
    EXPECT_LT((a.rotation - b.rotation).cwiseAbs().maxCoeff(), 1e-6) << "im " << im;
  }
  // A frame that was rejected cannot carry the annotation.
  o["frame"] = 99;
  WriteFileAtomic(dir_ / "objects_bad_frame.json", objects.dump());
  const auto r = Label((dir_ / "objects_bad_frame.json").string(), (dir_ / "bad").string());
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_NE(r.output.find("frame 99 is not in the track result"), std::string::npos) << r.output;
}

TEST_F(ArucoLabel, AVideoTracksAndLabelsLikeItsFrames) {
  // The capture as an MJPEG video (OpenCV's built-in writer): track reads it through OpenCV,
  // label decodes the accepted frames again and writes them as PNG.
  const fs::path video = dir_ / "capture.avi";
  {
    cv::VideoWriter writer(video.string(), cv::CAP_OPENCV_MJPEG, cv::VideoWriter::fourcc('M', 'J', 'P', 'G'), 10,
                           cv::Size(640, 480));
    ASSERT_TRUE(writer.isOpened());
    for (int i = 0; i < 4; ++i) {
      const Image8 rgb = ReadPng8(fs::path(cap_) / "rgb" / (PadId(i, 6) + ".png"));
      cv::Mat bgr;
      cv::cvtColor(cv::Mat(rgb.height, rgb.width, CV_8UC3, const_cast<uint8_t*>(rgb.data.data())), bgr,
                   cv::COLOR_RGB2BGR);
      writer.write(bgr);
    }
  }
  const auto r = RunGtforge("aruco track " + video.string() + " --camera " + cap_ + "/camera.json --board " + Samples() +
                            "/board.json -o " + (dir_ / "video_track.json").string() + " -q");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  const TrackResult from_video = ReadTrackResult(dir_ / "video_track.json");
  const TrackResult from_files = ReadTrackResult(dir_ / "track.json");
  EXPECT_EQ(from_video.source.kind, "video");
  ASSERT_EQ(from_video.frames.size(), 4u);
  for (int i = 0; i < 4; ++i) {
    EXPECT_EQ(from_video.frames[i].image, "frame " + std::to_string(i));
    ASSERT_EQ(from_video.frames[i].accepted(), from_files.frames[i].accepted()) << i;
    if (!from_files.frames[i].accepted()) continue;
    // JPEG compression moves corners a little, not the pose.
    EXPECT_LT((from_video.frames[i].cam_from_board->translation - from_files.frames[i].cam_from_board->translation).norm(),
              0.002) << i;
  }
  const auto l = RunGtforge("aruco label --track " + (dir_ / "video_track.json").string() + " --objects " + Samples() +
                            "/objects.json -o " + (dir_ / "video_bop").string() + " --depth " + cap_ + "/depth -q");
  ASSERT_EQ(l.exit_code, 0) << l.output;
  EXPECT_TRUE(fs::exists(dir_ / "video_bop" / "train_real" / "000000" / "rgb" / "000000.png"));
}

}  // namespace
}  // namespace gtforge
