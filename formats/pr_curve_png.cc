#include "formats/pr_curve_png.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <stdexcept>

#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "formats/atomic_file.h"

namespace gtforge {

namespace {

// matplotlib's tab20 palette, as BGR.
cv::Scalar Colour(size_t i) {
  static const int kRgb[20][3] = {
      {31, 119, 180},  {255, 127, 14}, {44, 160, 44},   {214, 39, 40},   {148, 103, 189},
      {140, 86, 75},   {227, 119, 194}, {127, 127, 127}, {188, 189, 34},  {23, 190, 207},
      {174, 199, 232}, {255, 187, 120}, {152, 223, 138}, {255, 152, 150}, {197, 176, 213},
      {196, 156, 148}, {247, 182, 210}, {199, 199, 199}, {219, 219, 141}, {158, 218, 229}};
  const int* c = kRgb[i % 20];
  return cv::Scalar(c[2], c[1], c[0]);
}

}  // namespace

std::string EncodePrCurvePng(const std::string& title, const std::vector<PrCurve>& curves, int width, int height) {
  return EncodeCurvePlotPng(title, curves, PlotAxes{}, width, height);
}

std::string EncodeCurvePlotPng(const std::string& title, const std::vector<PrCurve>& curves, const PlotAxes& axes,
                               int width, int height) {
  cv::Mat img(height, width, CV_8UC3, cv::Scalar(255, 255, 255));
  const int left = 70, top = 45, bottom = 60, legend_w = 230;
  const int plot_w = width - left - legend_w - 20, plot_h = height - top - bottom;
  auto px = [&](double x, double y) {
    const double r = (x - axes.x_min) / (axes.x_max - axes.x_min), p = (y - axes.y_min) / (axes.y_max - axes.y_min);
    return cv::Point(left + static_cast<int>(std::lround(std::clamp(r, 0.0, 1.0) * plot_w)),
                     top + plot_h - static_cast<int>(std::lround(std::clamp(p, 0.0, 1.0) * plot_h)));
  };
  const int font = cv::FONT_HERSHEY_SIMPLEX;
  const cv::Scalar black(0, 0, 0), grid(225, 225, 225);
  for (int k = 0; k <= 10; ++k) {
    const double x = axes.x_min + k / 10.0 * (axes.x_max - axes.x_min);
    const double y = axes.y_min + k / 10.0 * (axes.y_max - axes.y_min);
    cv::line(img, px(x, axes.y_min), px(x, axes.y_max), grid, 1);
    cv::line(img, px(axes.x_min, y), px(axes.x_max, y), grid, 1);
    if (k % 2) continue;
    char xt[16], yt[16];
    std::snprintf(xt, sizeof xt, "%.3g", x);
    std::snprintf(yt, sizeof yt, "%.3g", y);
    if (axes.x_min == 0 && axes.x_max == 1) std::snprintf(xt, sizeof xt, "%.1f", x);
    if (axes.y_min == 0 && axes.y_max == 1) std::snprintf(yt, sizeof yt, "%.1f", y);
    cv::line(img, px(x, axes.y_min), px(x, axes.y_min) + cv::Point(0, 5), black, 1);
    cv::line(img, px(axes.x_min, y), px(axes.x_min, y) - cv::Point(5, 0), black, 1);
    cv::putText(img, xt, px(x, axes.y_min) + cv::Point(-12, 22), font, 0.45, black, 1, cv::LINE_AA);
    cv::putText(img, yt, px(axes.x_min, y) + cv::Point(-38, 5), font, 0.45, black, 1, cv::LINE_AA);
  }
  cv::rectangle(img, px(axes.x_min, axes.y_max), px(axes.x_max, axes.y_min), black, 1);
  cv::putText(img, axes.x_label, cv::Point(left + plot_w / 2 - 25, height - 15), font, 0.55, black, 1, cv::LINE_AA);
  cv::putText(img, axes.y_label, cv::Point(8, top - 12), font, 0.55, black, 1, cv::LINE_AA);
  cv::putText(img, title, cv::Point(left + 80, 28), font, 0.65, black, 1, cv::LINE_AA);

  for (size_t c = 0; c < curves.size(); ++c) {
    const PrCurve& curve = curves[c];
    std::vector<cv::Point> pts;
    const size_t n = std::min(curve.recall.size(), curve.precision.size());
    for (size_t i = 0; i < n; ++i) {
      const cv::Point p = px(curve.recall[i], curve.precision[i]);
      if (pts.empty() || p != pts.back()) pts.push_back(p);
    }
    if (pts.size() == 1) cv::circle(img, pts[0], 3, Colour(c), cv::FILLED, cv::LINE_AA);
    if (pts.size() > 1) cv::polylines(img, pts, false, Colour(c), 2, cv::LINE_AA);
    const int y = top + 10 + static_cast<int>(c) * 20;
    const int x = width - legend_w;
    cv::line(img, cv::Point(x, y), cv::Point(x + 24, y), Colour(c), 3, cv::LINE_AA);
    cv::putText(img, curve.name, cv::Point(x + 32, y + 5), font, 0.45, black, 1, cv::LINE_AA);
    cv::putText(img, curve.value, cv::Point(x + 165, y + 5), font, 0.45, black, 1, cv::LINE_AA);
  }
  std::vector<uchar> png;
  if (!cv::imencode(".png", img, png, {cv::IMWRITE_PNG_COMPRESSION, 3}))
    throw std::runtime_error("PR curve: PNG encoding failed");
  return std::string(png.begin(), png.end());
}

void WritePrCurvePng(const std::filesystem::path& path, const std::string& title, const std::vector<PrCurve>& curves) {
  WriteFileAtomic(path, EncodePrCurvePng(title, curves));
}

}  // namespace gtforge
