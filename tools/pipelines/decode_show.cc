#include "tools/pipelines/decode_show.h"

#include <Eigen/Eigenvalues>
#include <cmath>
#include <cstring>
#include <map>
#include <opencv2/imgproc.hpp>

#include "formats/dataset_paths.h"
#include "formats/image_io.h"
#include "libdata/parallel.h"

namespace gtforge {

namespace fs = std::filesystem;

namespace {

cv::Mat BaseImage(const DecodeFrame& f, int width, int height) {
  const DatasetPaths paths(fs::path(), DatasetLayout::kBop);
  for (const char* ext : {"png", "jpg"}) {
    const fs::path p = paths.RgbPath(f.scene_dir, f.im_id, ext);
    if (!fs::exists(p)) continue;
    const Image8 rgb = ReadPng8(p);
    if (rgb.width != width || rgb.height != height) break;
    cv::Mat m(rgb.height, rgb.width, CV_8UC(rgb.channels), const_cast<uint8_t*>(rgb.data.data()));
    cv::Mat out;
    if (rgb.channels == 1) cv::cvtColor(m, out, cv::COLOR_GRAY2RGB);
    else if (rgb.channels == 4) cv::cvtColor(m, out, cv::COLOR_RGBA2RGB);
    else out = m.clone();
    return out;
  }
  return cv::Mat(height, width, CV_8UC3, cv::Scalar(90, 90, 90));
}

void Draw(cv::Mat& img, const DecodeModel& model, const Eigen::Matrix3d& K, const DecodedInstance& r) {
  const size_t step = model.mesh.vertices.size() / 800 + 1;
  for (size_t i = 0; i < model.mesh.vertices.size(); i += step) {
    const Eigen::Vector3d p = K * (r.pose * model.mesh.vertices[i].cast<double>());
    if (p.z() > 0) cv::circle(img, cv::Point2d(p.x() / p.z(), p.y() / p.z()), 1, cv::Scalar(60, 120, 255), cv::FILLED);
  }
  for (size_t k = 0; k < r.keypoints_2d.size(); ++k) {
    const cv::Point2d c(r.keypoints_2d[k].x(), r.keypoints_2d[k].y());
    const Eigen::SelfAdjointEigenSolver<Eigen::Matrix2d> es(r.covariances[k]);
    const Eigen::Vector2d ev = es.eigenvalues().cwiseMax(0);
    if (ev.maxCoeff() < 1e6) {
      const double angle = std::atan2(es.eigenvectors()(1, 1), es.eigenvectors()(0, 1)) * 180 / M_PI;
      cv::ellipse(img, cv::RotatedRect(c, cv::Size2f(4 * std::sqrt(ev(1)) + 1, 4 * std::sqrt(ev(0)) + 1), angle),
                  cv::Scalar(255, 220, 0), 1, cv::LINE_AA);
    }
    const cv::Point2d g(r.gt_keypoints_2d[k].x(), r.gt_keypoints_2d[k].y());
    cv::drawMarker(img, g, cv::Scalar(0, 220, 0), cv::MARKER_CROSS, 7, 1);
    cv::circle(img, c, 3, cv::Scalar(230, 30, 30), 1, cv::LINE_AA);
  }
}

}  // namespace

void WriteDecodeOverlays(const fs::path& dir, const DecodeDataset& d, const std::vector<DecodedInstance>& instances,
                         int threads) {
  std::map<std::pair<int, int>, std::vector<const DecodedInstance*>> by_image;
  for (const DecodedInstance& r : instances)
    if (r.skipped.empty()) by_image[{r.scene_id, r.im_id}].push_back(&r);
  std::vector<const DecodeFrame*> frames;
  for (const DecodeFrame& f : d.frames)
    if (by_image.count({f.scene_id, f.im_id})) frames.push_back(&f);
  const int w = d.camera.camera.width, h = d.camera.camera.height;
  ParallelFor(static_cast<int>(frames.size()), threads, [&](int i) {
    const DecodeFrame& f = *frames[i];
    cv::Mat img = BaseImage(f, w, h);
    for (const DecodedInstance* r : by_image.at({f.scene_id, f.im_id})) Draw(img, d.models.at(r->obj_id), f.camera.K, *r);
    Image8 out(w, h, 3);
    std::memcpy(out.data.data(), img.data, out.data.size());
    WritePng(dir / (PadId(f.scene_id, 6) + "_" + PadId(f.im_id, 6) + ".png"), out);
  });
}

}  // namespace gtforge
