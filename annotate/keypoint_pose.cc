#include "annotate/keypoint_pose.h"

#include <Eigen/LU>
#include <opencv2/calib3d.hpp>
#include <stdexcept>
#include <string>

namespace gtforge {

PnpMethod ParsePnpMethod(const std::string& name) {
  if (name == "epnp") return PnpMethod::kEpnp;
  if (name == "sqpnp") return PnpMethod::kSqpnp;
  throw std::invalid_argument("PnP method \"" + name + "\": expected epnp or sqpnp");
}

KeypointPose SolveKeypointPose(const std::vector<Eigen::Vector3d>& model_points,
                               const std::vector<Eigen::Vector2d>& image_points, const Eigen::Matrix3d& K,
                               PnpMethod method, const std::vector<Eigen::Matrix2d>& covariances,
                               double covariance_floor_px) {
  if (model_points.size() < 4 || model_points.size() != image_points.size())
    throw std::invalid_argument("PnP: needs >= 4 keypoints with as many image points, got " +
                                std::to_string(model_points.size()) + " and " + std::to_string(image_points.size()));
  std::vector<cv::Point3d> obj;
  std::vector<cv::Point2d> img;
  for (size_t i = 0; i < model_points.size(); ++i) {
    obj.emplace_back(model_points[i].x(), model_points[i].y(), model_points[i].z());
    img.emplace_back(image_points[i].x(), image_points[i].y());
  }
  cv::Mat k(3, 3, CV_64F);
  for (int r = 0; r < 3; ++r)
    for (int c = 0; c < 3; ++c) k.at<double>(r, c) = K(r, c);
  cv::Mat rvec, tvec;
  const int flag = method == PnpMethod::kEpnp ? cv::SOLVEPNP_EPNP : cv::SOLVEPNP_SQPNP;
  if (!cv::solvePnP(obj, img, k, cv::noArray(), rvec, tvec, false, flag))
    throw std::runtime_error("PnP: OpenCV found no pose");
  cv::Mat rm;
  cv::Rodrigues(rvec, rm);
  KeypointPose out;
  for (int r = 0; r < 3; ++r) {
    for (int c = 0; c < 3; ++c) out.initial.rotation(r, c) = rm.at<double>(r, c);
    out.initial.translation(r) = tvec.at<double>(r);
  }
  std::vector<Eigen::Matrix2d> info;
  for (const Eigen::Matrix2d& c : covariances)
    info.push_back((c + covariance_floor_px * covariance_floor_px * Eigen::Matrix2d::Identity()).inverse());
  try {
    out.refined = RefinePosePnp(model_points, image_points, K, out.initial, info);
  } catch (const std::invalid_argument& e) {
    throw std::runtime_error(std::string("PnP: ") + e.what());
  }
  return out;
}

}  // namespace gtforge
