#include "tools/pipelines/bop_sample_sheets.h"

#include <algorithm>
#include <cstring>
#include <opencv2/core.hpp>
#include <opencv2/imgproc.hpp>
#include <string>

#include "formats/fruxel_sheet.h"

namespace gtforge {

Image8 PoseSheet(const Batch& b) {
  const BatchArray* rgb = b.Find("rgb");
  const auto& mask = b.Get<uint8_t>("mask_visib");
  const auto& K = b.Get<float>("K");
  const auto& pose = b.Get<float>("pose");
  const auto& box = b.Get<float>("box");
  const auto& points = b.Get<float>("model_points");
  const auto& obj = b.Get<int32_t>("obj_id");
  const auto& gt = b.Get<int32_t>("gt_id");
  const BatchArray* mp = b.Find("model_points");
  const size_t n = obj.size(), P = mp->shape[1], S = b.Find("mask_visib")->shape[1];
  const size_t shown = std::min<size_t>(n, 24), cols = std::max<size_t>(1, std::min<size_t>(shown, 4));
  const size_t rows = std::max<size_t>(1, (shown + cols - 1) / cols);
  const int scale = std::max(1, static_cast<int>((128 + S - 1) / S)), tile = static_cast<int>(S) * scale, pad = 4;
  cv::Mat sheet(static_cast<int>(rows) * (tile + pad) + pad, static_cast<int>(cols) * (tile + pad) + pad, CV_8UC3,
                cv::Scalar(40, 40, 40));
  for (size_t k = 0; k < shown; ++k) {
    cv::Mat crop(static_cast<int>(S), static_cast<int>(S), CV_8UC3, cv::Scalar(0, 0, 0));
    for (size_t y = 0; y < S; ++y)
      for (size_t x = 0; x < S; ++x) {
        const size_t at = (k * S + y) * S + x;
        cv::Vec3b& c = crop.at<cv::Vec3b>(static_cast<int>(y), static_cast<int>(x));
        if (rgb) {
          const auto& px = std::get<std::vector<uint8_t>>(rgb->data);
          c = cv::Vec3b(px[3 * at], px[3 * at + 1], px[3 * at + 2]);
        }
        if (mask[at]) c = cv::Vec3b(c[0] / 2 + 100, c[1] / 2, c[2] / 2 + 60);
      }
    cv::Mat t = sheet(cv::Rect(pad + static_cast<int>(k % cols) * (tile + pad), pad + static_cast<int>(k / cols) * (tile + pad), tile, tile));
    cv::resize(crop, t, t.size(), 0, 0, cv::INTER_NEAREST);
    auto at_px = [&](double u, double v) { return cv::Point2d((u + 0.5) * scale - 0.5, (v + 0.5) * scale - 0.5); };
    const float* bx = &box[4 * k];
    cv::rectangle(t, at_px(bx[0], bx[1]), at_px(bx[0] + bx[2], bx[1] + bx[3]), cv::Scalar(0, 230, 0), 1, cv::LINE_AA);
    const float* kk = &K[9 * k];
    const float* p = &pose[12 * k];
    for (size_t i = 0; i < P; ++i) {
      const float* m = &points[(k * P + i) * 3];
      const double x = p[0] * m[0] + p[1] * m[1] + p[2] * m[2] + p[3];
      const double y = p[4] * m[0] + p[5] * m[1] + p[6] * m[2] + p[7];
      const double z = p[8] * m[0] + p[9] * m[1] + p[10] * m[2] + p[11];
      if (!(z > 0)) continue;
      const double u = kk[0] * x / z + kk[1] * y / z + kk[2], v = kk[4] * y / z + kk[5];
      cv::circle(t, at_px(u, v), 1, cv::Scalar(255, 230, 0), cv::FILLED);
    }
    cv::putText(t, "obj " + std::to_string(obj[k]) + " gt " + std::to_string(gt[k]), {4, 14}, cv::FONT_HERSHEY_SIMPLEX,
                0.4, cv::Scalar(255, 255, 255), 1, cv::LINE_AA);
  }
  Image8 out(sheet.cols, sheet.rows, 3);
  for (int y = 0; y < sheet.rows; ++y) std::memcpy(&out.at(0, y), sheet.ptr<uint8_t>(y), static_cast<size_t>(sheet.cols) * 3);
  return out;
}

Image8 FruxelSampleSheet(const Batch& b) {
  const BatchArray* f = b.Find("fruxel");
  const BatchArray* image = b.Find("image");
  const auto& range = b.Get<float>("fruxel_range");
  const auto& K = b.Get<float>("K");
  FruxelVolume v;
  const int W = static_cast<int>(f->shape[1]);
  const int ih = static_cast<int>(image->shape[0]), iw = static_cast<int>(image->shape[1]);
  v.grid.z_near = range[0];
  v.grid.z_far = range[1];
  v.grid.slices = static_cast<int>(f->shape[2]);
  v.grid.downsample = iw / W;
  Eigen::Matrix3d k;
  for (int r = 0; r < 9; ++r) k(r / 3, r % 3) = K[r];
  v.grid.camera = PinholeCamera::FromK(k, iw, ih);
  std::string labels;
  for (const auto& [key, value] : b.info)
    if (key == "labels") labels = value;
  if (const auto* u8 = std::get_if<std::vector<uint8_t>>(&f->data)) {
    v.kind = FruxelLabels::kOccupancy;
    v.labels.assign(u8->begin(), u8->end());
  } else {
    const auto& u16 = std::get<std::vector<uint16_t>>(f->data);
    v.kind = labels == "class" ? FruxelLabels::kClass : labels == "fraction" ? FruxelLabels::kFraction : FruxelLabels::kInstance;
    v.labels = u16;
  }
  Image8 rgb(iw, ih, 3);
  rgb.data = std::get<std::vector<uint8_t>>(image->data);
  FruxelSheetOptions o;
  o.slices = DefaultSheetSlices(v, std::min(8, v.grid.slices));
  o.scale = std::max(1, 160 / std::max(W, 1));
  o.rgb = &rgb;
  return DrawFruxelSheet(v, o);
}

}  // namespace gtforge
