#include "annotate/board_calibration.h"

#include "annotate/aruco_cv_internal.h"

#include <opencv2/calib3d.hpp>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <stdexcept>

namespace gtforge {

namespace {

struct ViewPoints {
  std::vector<cv::Point3f> object;
  std::vector<cv::Point2f> image;
};

ViewPoints PointsOf(const ArucoBoardSpec& board, const std::vector<MarkerDetection>& markers) {
  ViewPoints v;
  for (const MarkerDetection& m : markers) {
    const int index = board.IndexOfId(m.id);
    if (index < 0) continue;
    const auto corners = board.MarkerCorners(index);
    for (int c = 0; c < 4; ++c) {
      v.object.emplace_back(static_cast<float>(corners[c].x()), static_cast<float>(corners[c].y()),
                            static_cast<float>(corners[c].z()));
      v.image.emplace_back(static_cast<float>(m.corners[c].x()), static_cast<float>(m.corners[c].y()));
    }
  }
  return v;
}

// RMS of one photo's corners under K, dist with its own best pose (IPPE + Levenberg-Marquardt).
double PosedRms(const ViewPoints& v, const cv::Mat& k, const cv::Mat& dist) {
  const std::vector<cv::Point3d> object(v.object.begin(), v.object.end());
  const std::vector<cv::Point2d> image(v.image.begin(), v.image.end());
  cv::Mat rvec, tvec;
  cv::solvePnP(object, image, k, dist, rvec, tvec, false, cv::SOLVEPNP_IPPE);
  cv::solvePnPRefineLM(object, image, k, dist, rvec, tvec);
  return aruco_internal::ReprojectionRms(object, image, rvec, tvec, k, dist);
}

}  // namespace

void BoardCalibrationOptions::Check() const {
  if (min_markers < 2) throw std::invalid_argument("--min-markers must be >= 2");
  if (min_images < 3) throw std::invalid_argument("--min-images must be >= 3");
  if (!(outlier_factor > 1)) throw std::invalid_argument("--outlier-factor must be > 1");
  if (!(outlier_floor_px > 0)) throw std::invalid_argument("--outlier-floor must be > 0 px");
}

BoardCalibration CalibrateFromBoard(const ArucoBoardSpec& board, const std::vector<std::vector<MarkerDetection>>& views,
                                    int width, int height, const BoardCalibrationOptions& options) {
  options.Check();
  BoardCalibration out;
  out.images.resize(views.size());
  std::vector<ViewPoints> points(views.size());
  std::vector<int> used;
  for (size_t i = 0; i < views.size(); ++i) {
    points[i] = PointsOf(board, views[i]);
    CalibrationImage& img = out.images[i];
    img.markers = static_cast<int>(points[i].object.size() / 4);
    if (img.markers < options.min_markers) {
      img.reason = std::to_string(img.markers) + " board markers, at least " + std::to_string(options.min_markers) +
                   " needed";
    } else {
      used.push_back(static_cast<int>(i));
    }
  }
  auto too_few = [&](const std::string& why) {
    return std::runtime_error(why + ": " + std::to_string(used.size()) + " usable photos, at least " +
                              std::to_string(options.min_images) +
                              " needed (photograph the whole board from several tilted viewpoints)");
  };
  if (static_cast<int>(used.size()) < options.min_images) throw too_few("calibration");
  const int flags = options.fix_k3 ? cv::CALIB_FIX_K3 : 0;
  cv::Mat k, dist;
  std::vector<double> view_rms;
  while (true) {
    std::vector<std::vector<cv::Point3f>> object;
    std::vector<std::vector<cv::Point2f>> image;
    for (int i : used) object.push_back(points[i].object), image.push_back(points[i].image);
    std::vector<cv::Mat> rvecs, tvecs;
    cv::Mat std_in, std_ex, per_view;
    k = cv::Mat(), dist = cv::Mat();
    out.rms_px = cv::calibrateCamera(object, image, cv::Size(width, height), k, dist, rvecs, tvecs, std_in, std_ex,
                                     per_view, flags);
    view_rms.assign(per_view.begin<double>(), per_view.end<double>());
    std::vector<double> sorted = view_rms;
    std::nth_element(sorted.begin(), sorted.begin() + sorted.size() / 2, sorted.end());
    const double median = sorted[sorted.size() / 2];
    const double limit = std::max(options.outlier_factor * median, options.outlier_floor_px);
    const size_t worst = std::max_element(view_rms.begin(), view_rms.end()) - view_rms.begin();
    if (view_rms[worst] <= limit || static_cast<int>(used.size()) <= options.min_images) break;
    char reason[160];
    std::snprintf(reason, sizeof(reason), "outlier: RMS %.3f px above %.3f px (%.0f x the median %.3f px, at least %.2f px)",
                  view_rms[worst], limit, options.outlier_factor, median, options.outlier_floor_px);
    out.images[used[worst]].reason = reason;
    used.erase(used.begin() + static_cast<long>(worst));
  }
  for (size_t u = 0; u < used.size(); ++u) {
    out.images[used[u]].used = true;
    out.images[used[u]].rms_px = view_rms[u];
  }
  for (size_t i = 0; i < views.size(); ++i)
    if (!out.images[i].used && points[i].object.size() >= 4) out.images[i].rms_px = PosedRms(points[i], k, dist);
  Eigen::Matrix3d km;
  km << k.at<double>(0, 0), 0, k.at<double>(0, 2), 0, k.at<double>(1, 1), k.at<double>(1, 2), 0, 0, 1;
  out.camera.pinhole = PinholeCamera::FromK(km, width, height);
  out.camera.distortion.assign(dist.begin<double>(), dist.end<double>());
  for (double v : out.camera.distortion)
    if (!std::isfinite(v)) throw std::runtime_error("calibration: the solver diverged (non-finite distortion)");
  return out;
}

}  // namespace gtforge
