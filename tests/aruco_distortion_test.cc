// Lens distortion: frames of the simulated capture warped through an OpenCV distortion model are
// tracked with that model as accurately as the pinhole frames, and UndistortColor maps them back.
#include <gtest/gtest.h>

#include <opencv2/calib3d.hpp>
#include <opencv2/imgproc.hpp>

#include "annotate/aruco.h"
#include "annotate/board_capture_sim.h"
#include "annotate/model_info.h"
#include "formats/mesh_io.h"
#include "test_util.h"

namespace fs = std::filesystem;

namespace gtforge {
namespace {

// The image a lens with `dist` would record of the pinhole view `img` (same K): each distorted
// pixel samples the pinhole image where its undistorted ray lands.
Image8 Distort(const Image8& img, const CaptureCamera& cam) {
  const Eigen::Matrix3d k = cam.pinhole.K();
  cv::Mat K(3, 3, CV_64F), D(1, static_cast<int>(cam.distortion.size()), CV_64F);
  for (int r = 0; r < 3; ++r)
    for (int c = 0; c < 3; ++c) K.at<double>(r, c) = k(r, c);
  for (size_t i = 0; i < cam.distortion.size(); ++i) D.at<double>(0, static_cast<int>(i)) = cam.distortion[i];
  std::vector<cv::Point2f> pixels;
  for (int y = 0; y < img.height; ++y)
    for (int x = 0; x < img.width; ++x) pixels.emplace_back(static_cast<float>(x), static_cast<float>(y));
  std::vector<cv::Point2f> undistorted;
  cv::undistortPoints(pixels, undistorted, K, D, cv::noArray(), K);
  cv::Mat map_x(img.height, img.width, CV_32F), map_y(img.height, img.width, CV_32F);
  for (int i = 0; i < img.width * img.height; ++i) {
    map_x.at<float>(i / img.width, i % img.width) = undistorted[i].x;
    map_y.at<float>(i / img.width, i % img.width) = undistorted[i].y;
  }
  const cv::Mat in(img.height, img.width, CV_8UC3, const_cast<uint8_t*>(img.data.data()));
  Image8 out(img.width, img.height, 3);
  cv::Mat dst(img.height, img.width, CV_8UC3, out.data.data());
  cv::remap(in, dst, map_x, map_y, cv::INTER_LINEAR, cv::BORDER_CONSTANT);
  return out;
}

TEST(ArucoDistortion, DistortedFramesTrackAsWellAndUndistortBack) {
  BoardCaptureOptions o;
  o.board.markers_x = 5, o.board.markers_y = 7;
  o.frames = 8;
  o.threads = 2;
  const fs::path models = testing::SourceDir() / "samples" / "models";
  TriangleMesh box = Centred(LoadMesh(models / "box.obj", 0.6));
  const Rigid3 on_board(Eigen::Vector3d(1, -1, -1).asDiagonal(), Eigen::Vector3d(0.07, 0.1, -0.015));
  const BoardCaptureSimulator sim(o, {{box, on_board}});
  CaptureCamera pinhole, lens;
  pinhole.pinhole = lens.pinhole = o.camera;
  lens.distortion = {-0.12, 0.05, 0.001, -0.0005, 0};
  const BoardTracker track_pinhole(o.board, pinhole, TrackOptions{}), track_lens(o.board, lens, TrackOptions{});
  double err_pinhole = 0, err_lens = 0, undistort_diff = 0;
  int n = 0;
  for (int i = 0; i < o.frames; ++i) {
    const BoardCaptureFrame f = sim.Render(i);
    const Image8 distorted = Distort(f.rgb, lens);
    const BoardDetection a = track_pinhole.Track(f.rgb), b = track_lens.Track(distorted);
    ASSERT_TRUE(a.track.accepted()) << i << ": " << a.track.reason;
    ASSERT_TRUE(b.track.accepted()) << i << ": " << b.track.reason;
    err_pinhole += (a.track.cam_from_board->translation - f.cam_from_board.translation).norm();
    err_lens += (b.track.cam_from_board->translation - f.cam_from_board.translation).norm();
    // Undistorting brings the frame back to the pinhole view (away from the border that the
    // warp could not fill).
    const Image8 back = UndistortColor(distorted, lens);
    double sum = 0;
    int count = 0;
    for (int y = 60; y < back.height - 60; ++y)
      for (int x = 80; x < back.width - 80; ++x, ++count) sum += std::abs(back.at(x, y, 1) - f.rgb.at(x, y, 1));
    undistort_diff += sum / count;
    ++n;
  }
  std::printf("translation error: pinhole frames %.3f mm, distorted frames %.3f mm; undistorted vs pinhole: "
              "%.2f grey levels\n", err_pinhole / n * 1000, err_lens / n * 1000, undistort_diff / n);
  EXPECT_LT(err_lens / n, 0.001);
  EXPECT_LT(err_lens / n, 2 * err_pinhole / n + 0.0002);
  EXPECT_LT(undistort_diff / n, 6.0);
  // Without the model, the same frames track worse: the distortion is real.
  const Image8 distorted = Distort(sim.Render(0).rgb, lens);
  const BoardDetection ignored = track_pinhole.Track(distorted), modelled = track_lens.Track(distorted);
  ASSERT_TRUE(ignored.track.cam_from_board.has_value());
  EXPECT_GT(ignored.track.rms_px, 3 * modelled.track.rms_px);
}

}  // namespace
}  // namespace gtforge
