// Board geometry and conventions against OpenCV 4.6 contrib itself: GridBoard's object points,
// the drawn board's detected corners, and the sign of z in an estimated pose.
#include <gtest/gtest.h>

#include <opencv2/aruco.hpp>

#include <cmath>

#include "annotate/aruco.h"
#include "libdata/aruco_board.h"

namespace gtforge {
namespace {

ArucoBoardSpec TestBoard() {
  ArucoBoardSpec b;
  b.dictionary = "DICT_4X4_50";
  b.markers_x = 4;
  b.markers_y = 3;
  b.marker_length = 0.04;
  b.marker_separation = 0.01;
  b.first_id = 7;
  return b;
}

TEST(ArucoBoard, CornersEqualOpenCvGridBoardObjectPoints) {
  const ArucoBoardSpec b = TestBoard();
  const auto cv_board = cv::aruco::GridBoard::create(b.markers_x, b.markers_y, 0.04f, 0.01f,
                                                     cv::aruco::getPredefinedDictionary(cv::aruco::DICT_4X4_50), 7);
  ASSERT_EQ(static_cast<int>(cv_board->objPoints.size()), b.MarkerCount());
  for (int m = 0; m < b.MarkerCount(); ++m) {
    EXPECT_EQ(cv_board->ids[m], b.first_id + m);
    EXPECT_EQ(b.IndexOfId(cv_board->ids[m]), m);
    const auto ours = b.MarkerCorners(m);
    for (int c = 0; c < 4; ++c) {
      EXPECT_NEAR(ours[c].x(), cv_board->objPoints[m][c].x, 1e-6) << "marker " << m << " corner " << c;
      EXPECT_NEAR(ours[c].y(), cv_board->objPoints[m][c].y, 1e-6) << "marker " << m << " corner " << c;
      EXPECT_EQ(cv_board->objPoints[m][c].z, 0.f);
    }
  }
  // Pinned convention: origin at the top-left marker's top-left corner, x along a row, y down.
  EXPECT_EQ(b.MarkerCorners(0)[0], Eigen::Vector3d::Zero());
  EXPECT_NEAR(b.MarkerCorners(1)[0].x(), 0.05, 1e-12);
  EXPECT_NEAR(b.MarkerCorners(b.markers_x)[0].y(), 0.05, 1e-12);
  EXPECT_EQ(b.IndexOfId(6), -1);
  EXPECT_EQ(b.IndexOfId(7 + 12), -1);
  EXPECT_NEAR(b.Width(), 4 * 0.04 + 3 * 0.01, 1e-12);
  EXPECT_NEAR(b.Height(), 3 * 0.04 + 2 * 0.01, 1e-12);
}

TEST(ArucoBoard, DrawnBoardPutsEveryCornerWhereTheBoardFrameSays) {
  const ArucoBoardSpec b = TestBoard();
  const double ppm = 2500;  // 100 px markers
  const int margin = 40;
  const Image8 img = DrawBoard(b, ppm, margin);
  ASSERT_EQ(img.width, static_cast<int>(std::lround(b.Width() * ppm)) + 2 * margin);
  ASSERT_EQ(img.height, static_cast<int>(std::lround(b.Height() * ppm)) + 2 * margin);
  const cv::Mat mat(img.height, img.width, CV_8UC1, const_cast<uint8_t*>(img.data.data()));
  std::vector<std::vector<cv::Point2f>> corners;
  std::vector<int> ids;
  auto params = cv::aruco::DetectorParameters::create();
  params->cornerRefinementMethod = cv::aruco::CORNER_REFINE_SUBPIX;
  cv::aruco::detectMarkers(mat, cv::aruco::getPredefinedDictionary(cv::aruco::DICT_4X4_50), corners, ids, params);
  ASSERT_EQ(static_cast<int>(ids.size()), b.MarkerCount());
  for (size_t k = 0; k < ids.size(); ++k) {
    const int m = b.IndexOfId(ids[k]);
    ASSERT_GE(m, 0);
    const auto expected = b.MarkerCorners(m);
    for (int c = 0; c < 4; ++c) {
      // Board point p sits at pixel-edge coordinate margin + p * ppm, i.e. pixel-centre
      // coordinate margin + p * ppm - 0.5 (OpenCV's corners use pixel centres).
      EXPECT_NEAR(corners[k][c].x, margin + expected[c].x() * ppm - 0.5, 0.3) << "id " << ids[k] << " corner " << c;
      EXPECT_NEAR(corners[k][c].y, margin + expected[c].y() * ppm - 0.5, 0.3) << "id " << ids[k] << " corner " << c;
    }
  }
}

TEST(ArucoBoard, PoseOfAFrontalViewHasZIntoTheBoard) {
  // A camera looking straight at the drawn board (image = a fronto-parallel view): objects above
  // the board must come out with z < 0, i.e. the camera centre lies at negative board z.
  const ArucoBoardSpec b = TestBoard();
  const Image8 img = DrawBoard(b, 2500, 40);
  CaptureCamera cam;
  cam.pinhole = {1000, 1000, (img.width - 1) / 2.0, (img.height - 1) / 2.0, img.width, img.height};
  const BoardTracker tracker(b, cam, TrackOptions{});
  const BoardDetection d = tracker.Track(img);
  ASSERT_TRUE(d.track.accepted()) << d.track.reason;
  EXPECT_EQ(d.track.markers, b.MarkerCount());
  const Rigid3 board_from_cam = Inverse(*d.track.cam_from_board);
  EXPECT_LT(board_from_cam.translation.z(), 0);  // the camera is on the printed side: z < 0
  // Looking along the board's +z: the camera's optical axis is the board z axis.
  EXPECT_GT((board_from_cam.rotation * Eigen::Vector3d::UnitZ()).z(), 0.999);
  // 1000 px focal length and 2500 px/m: the board is 0.4 m away.
  EXPECT_NEAR(-board_from_cam.translation.z(), 0.4, 0.002);
}

TEST(ArucoBoard, BadBoardsAreRefusedWithTheReason) {
  ArucoBoardSpec b = TestBoard();
  b.dictionary = "DICT_4X4_51";
  try {
    CheckBoard(b);
    FAIL() << "no error";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("unknown dictionary \"DICT_4X4_51\""), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("DICT_APRILTAG_36h11"), std::string::npos) << e.what();
  }
  b = TestBoard();
  b.first_id = 40;  // 40 + 12 markers > 50
  EXPECT_THROW(CheckBoard(b), std::invalid_argument);
  b = TestBoard();
  b.marker_length = 0;
  EXPECT_THROW(CheckBoard(b), std::invalid_argument);
  EXPECT_EQ(ArucoDictionarySize("DICT_6X6_250"), 250);
  EXPECT_EQ(ArucoDictionarySize("DICT_APRILTAG_36h11"), 587);
}

}  // namespace
}  // namespace gtforge
