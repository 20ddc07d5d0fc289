// OpenCV <-> gtforge conversions shared by annotate/aruco*.cc (not part of the public API: OpenCV
// stays out of annotate/aruco.h).
#pragma once

#include <opencv2/calib3d.hpp>
#include <opencv2/core.hpp>

#include <cmath>
#include <vector>

#include "libdata/aruco_board.h"
#include "libdata/board_track.h"
#include "libdata/image.h"

namespace gtforge::aruco_internal {

// A view of an Image8 as a cv::Mat (no copy).
inline cv::Mat AsMat(const Image8& image) {
  return cv::Mat(image.height, image.width, CV_8UC(image.channels), const_cast<uint8_t*>(image.data.data()));
}

inline Image8 FromMat(const cv::Mat& mat) {
  Image8 out(mat.cols, mat.rows, mat.channels());
  cv::Mat view(mat.rows, mat.cols, mat.type(), out.data.data());
  mat.copyTo(view);
  return out;
}

inline cv::Mat CameraMatrix(const CaptureCamera& c) {
  const Eigen::Matrix3d k = c.pinhole.K();
  cv::Mat m(3, 3, CV_64F);
  for (int r = 0; r < 3; ++r)
    for (int col = 0; col < 3; ++col) m.at<double>(r, col) = k(r, col);
  return m;
}

inline cv::Mat DistortionVector(const CaptureCamera& c) {
  cv::Mat d(1, static_cast<int>(c.distortion.size()), CV_64F);
  for (size_t i = 0; i < c.distortion.size(); ++i) d.at<double>(0, static_cast<int>(i)) = c.distortion[i];
  return d;
}

inline Rigid3 PoseFromRvecTvec(const cv::Mat& rvec, const cv::Mat& tvec) {
  cv::Mat r;
  cv::Rodrigues(rvec, r);
  Rigid3 pose;
  for (int i = 0; i < 3; ++i) {
    for (int j = 0; j < 3; ++j) pose.rotation(i, j) = r.at<double>(i, j);
    pose.translation[i] = tvec.at<double>(i);
  }
  return pose;
}

inline void RvecTvecFromPose(const Rigid3& pose, cv::Mat& rvec, cv::Mat& tvec) {
  cv::Mat r(3, 3, CV_64F);
  tvec = cv::Mat(3, 1, CV_64F);
  for (int i = 0; i < 3; ++i) {
    for (int j = 0; j < 3; ++j) r.at<double>(i, j) = pose.rotation(i, j);
    tvec.at<double>(i) = pose.translation[i];
  }
  cv::Rodrigues(r, rvec);
}

inline std::vector<cv::Point3d> BoardCorners(const ArucoBoardSpec& board, int index) {
  std::vector<cv::Point3d> out;
  for (const Eigen::Vector3d& p : board.MarkerCorners(index)) out.emplace_back(p.x(), p.y(), p.z());
  return out;
}

// RMS distance between `pixels` and the projections of `object` under the pose and camera.
inline double ReprojectionRms(const std::vector<cv::Point3d>& object, const std::vector<cv::Point2d>& pixels,
                       const cv::Mat& rvec, const cv::Mat& tvec, const cv::Mat& k, const cv::Mat& dist) {
  std::vector<cv::Point2d> projected;
  cv::projectPoints(object, rvec, tvec, k, dist, projected);
  double sum = 0;
  for (size_t i = 0; i < pixels.size(); ++i) {
    const cv::Point2d d = projected[i] - pixels[i];
    sum += d.dot(d);
  }
  return std::sqrt(sum / pixels.size());
}

}  // namespace gtforge::aruco_internal
