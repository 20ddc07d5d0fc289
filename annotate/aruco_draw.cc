// Pictures and undistortion of annotate/aruco.h: the tracking overlay, cv::undistort-equivalent
// remaps for colour and depth.
#include <opencv2/aruco.hpp>
#include <opencv2/imgproc.hpp>

#include <cstdio>

#include "annotate/aruco.h"
#include "annotate/aruco_cv_internal.h"

namespace gtforge {

using namespace aruco_internal;

Image8 DrawTrackOverlay(const Image8& image, const BoardDetection& detection, const ArucoBoardSpec& board,
                        const CaptureCamera& camera) {
  cv::Mat canvas;
  if (image.channels == 1) cv::cvtColor(AsMat(image), canvas, cv::COLOR_GRAY2RGB);
  else canvas = AsMat(image).clone();
  std::vector<std::vector<cv::Point2f>> corners;
  std::vector<int> ids;
  for (const MarkerDetection& m : detection.markers) {
    std::vector<cv::Point2f> c;
    for (const Eigen::Vector2d& p : m.corners) c.emplace_back(static_cast<float>(p.x()), static_cast<float>(p.y()));
    corners.push_back(c);
    ids.push_back(m.id);
  }
  if (!ids.empty()) cv::aruco::drawDetectedMarkers(canvas, corners, ids, cv::Scalar(0, 255, 0));
  const FrameTrack& t = detection.track;
  if (t.cam_from_board) {
    cv::Mat rvec, tvec;
    RvecTvecFromPose(*t.cam_from_board, rvec, tvec);
    const cv::Mat k = CameraMatrix(camera), dist = DistortionVector(camera);
    std::vector<cv::Point3d> all;
    for (int i = 0; i < board.MarkerCount(); ++i)
      for (const cv::Point3d& p : BoardCorners(board, i)) all.push_back(p);
    std::vector<cv::Point2d> projected;
    cv::projectPoints(all, rvec, tvec, k, dist, projected);
    for (const cv::Point2d& p : projected) cv::circle(canvas, p, 3, cv::Scalar(255, 0, 255), 1, cv::LINE_AA);
    // drawFrameAxes colours x, y, z as BGR red, green, blue; on this RGB canvas swap the order.
    std::vector<cv::Point3d> axes = {{0, 0, 0}, {board.marker_length, 0, 0}, {0, board.marker_length, 0},
                                     {0, 0, board.marker_length}};
    std::vector<cv::Point2d> a;
    cv::projectPoints(axes, rvec, tvec, k, dist, a);
    cv::line(canvas, a[0], a[1], cv::Scalar(255, 0, 0), 2, cv::LINE_AA);
    cv::line(canvas, a[0], a[2], cv::Scalar(0, 255, 0), 2, cv::LINE_AA);
    cv::line(canvas, a[0], a[3], cv::Scalar(0, 0, 255), 2, cv::LINE_AA);
  }
  char text[200];
  std::snprintf(text, sizeof(text), "%s  markers %d  rms %.2f px", TrackVerdictName(t.verdict), t.markers, t.rms_px);
  const cv::Scalar colour = t.accepted() ? cv::Scalar(0, 200, 0) : cv::Scalar(230, 0, 0);
  cv::putText(canvas, text, cv::Point(8, 22), cv::FONT_HERSHEY_SIMPLEX, 0.6, cv::Scalar(0, 0, 0), 3, cv::LINE_AA);
  cv::putText(canvas, text, cv::Point(8, 22), cv::FONT_HERSHEY_SIMPLEX, 0.6, colour, 1, cv::LINE_AA);
  return FromMat(canvas);
}

namespace {

void UndistortMaps(const CaptureCamera& camera, int width, int height, cv::Mat& map1, cv::Mat& map2) {
  const cv::Mat k = CameraMatrix(camera);
  cv::initUndistortRectifyMap(k, DistortionVector(camera), cv::Mat(), k, cv::Size(width, height), CV_32FC1, map1,
                              map2);
}

}  // namespace

Image8 UndistortColor(const Image8& image, const CaptureCamera& camera) {
  if (camera.distortion.empty()) return image;
  cv::Mat map1, map2, out;
  UndistortMaps(camera, image.width, image.height, map1, map2);
  cv::remap(AsMat(image), out, map1, map2, cv::INTER_LINEAR, cv::BORDER_CONSTANT);
  return FromMat(out);
}

Image16 UndistortDepth(const Image16& depth, const CaptureCamera& camera) {
  if (camera.distortion.empty()) return depth;
  cv::Mat map1, map2, out;
  UndistortMaps(camera, depth.width, depth.height, map1, map2);
  const cv::Mat in(depth.height, depth.width, CV_16UC1, const_cast<uint16_t*>(depth.data.data()));
  cv::remap(in, out, map1, map2, cv::INTER_NEAREST, cv::BORDER_CONSTANT);
  Image16 result(depth.width, depth.height, 1);
  out.copyTo(cv::Mat(depth.height, depth.width, CV_16UC1, result.data.data()));
  return result;
}

}  // namespace gtforge
