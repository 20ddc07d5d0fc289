#include "formats/fruxel_sheet.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <opencv2/core.hpp>
#include <opencv2/imgproc.hpp>
#include <stdexcept>
#include <string>
#include <vector>

#include "libdata/fruxel_convert.h"

namespace gtforge {

namespace {

// TURBO colour (BGR) of depth z mapped over [near, far].
cv::Vec3b DepthColour(const cv::Mat& lut, double z, double near, double far) {
  const double t = std::clamp((z - near) / (far - near), 0.0, 1.0);
  return lut.at<cv::Vec3b>(0, static_cast<int>(std::lround(t * 255)));
}

// A fixed, well-spread colour per label (golden-angle hue), BGR.
cv::Vec3b LabelColour(int label) {
  cv::Mat hsv(1, 1, CV_8UC3, cv::Scalar((label * 137) % 180, 200 + (label * 53) % 56, 255)), bgr;
  cv::cvtColor(hsv, bgr, cv::COLOR_HSV2BGR);
  return bgr.at<cv::Vec3b>(0, 0);
}

void Label(cv::Mat& sheet, int x, int y, const std::string& text) {
  cv::putText(sheet, text, cv::Point(x + 1, y + kSheetLabel - 5), cv::FONT_HERSHEY_SIMPLEX, 0.4,
              cv::Scalar(235, 235, 235), 1, cv::LINE_AA);
}

}  // namespace

void SheetSize(int W, int H, const FruxelSheetOptions& o, int* width, int* height) {
  const int top = o.rgb ? 2 : 1;
  const int columns = std::max(o.columns, top);
  const int rows = (static_cast<int>(o.slices.size()) + o.columns - 1) / o.columns;
  *width = kSheetPad + columns * (W * o.scale + kSheetPad);
  *height = kSheetPad + (1 + rows) * (kSheetLabel + H * o.scale + kSheetPad);
}

std::vector<int> DefaultSheetSlices(const FruxelVolume& v, int count) {
  const FruxelGrid& g = v.grid;
  int lo = g.slices, hi = -1;
  for (size_t c = 0; c < v.labels.size(); ++c)
    if (v.labels[c]) {
      const int k = static_cast<int>(c % g.slices);
      lo = std::min(lo, k);
      hi = std::max(hi, k);
    }
  if (hi < 0) lo = 0, hi = g.slices - 1;
  std::vector<int> out;
  count = std::max(1, std::min(count, hi - lo + 1));
  for (int n = 0; n < count; ++n) {
    const int k = count == 1 ? (lo + hi) / 2 : lo + static_cast<int>(std::lround(double(n) * (hi - lo) / (count - 1)));
    if (out.empty() || out.back() != k) out.push_back(k);
  }
  return out;
}

Image8 DrawFruxelSheet(const FruxelVolume& v, const FruxelSheetOptions& o) {
  const FruxelGrid& g = v.grid;
  if (o.scale < 1) throw std::invalid_argument("fruxel show: scale must be >= 1");
  if (o.columns < 1) throw std::invalid_argument("fruxel show: columns must be >= 1");
  if (o.slices.empty()) throw std::invalid_argument("fruxel show: no slices to show");
  for (int k : o.slices)
    if (k < 0 || k >= g.slices)
      throw std::invalid_argument("fruxel show: slice " + std::to_string(k) + " out of range [0, " +
                                  std::to_string(g.slices) + ")");
  const int W = g.width(), H = g.height(), s = o.scale, tw = W * s, th = H * s;
  int sw, sh;
  SheetSize(W, H, o, &sw, &sh);
  cv::Mat sheet(sh, sw, CV_8UC3, cv::Scalar(40, 40, 40));
  cv::Mat ramp(1, 256, CV_8UC1), lut;
  for (int x = 0; x < 256; ++x) ramp.at<uint8_t>(0, x) = static_cast<uint8_t>(x);
  cv::applyColorMap(ramp, lut, cv::COLORMAP_TURBO);
  auto tile_at = [&](int col, int row, cv::Mat* tile) {
    const int x = kSheetPad + col * (tw + kSheetPad), y = kSheetPad + row * (kSheetLabel + th + kSheetPad);
    *tile = sheet(cv::Rect(x, y + kSheetLabel, tw, th));
    return cv::Point(x, y);
  };
  std::vector<cv::Vec3b> label_colours;
  auto label_colour = [&](uint16_t l) {
    if (l >= label_colours.size()) {
      const size_t from = label_colours.size();
      label_colours.resize(l + 1);
      for (size_t n = from; n <= l; ++n) label_colours[n] = LabelColour(static_cast<int>(n));
    }
    return label_colours[l];
  };
  char text[96];
  cv::Mat tile;
  int col = 0;
  if (o.rgb) {
    const Image8& rgb = *o.rgb;
    if (rgb.empty() || (rgb.channels != 1 && rgb.channels != 3 && rgb.channels != 4))
      throw std::invalid_argument("fruxel show: the RGB image must have 1, 3 or 4 channels");
    cv::Mat in(rgb.height, rgb.width, CV_8UC(rgb.channels), const_cast<uint8_t*>(rgb.data.data())), bgr, sized;
    cv::cvtColor(in, bgr, rgb.channels == 1 ? cv::COLOR_GRAY2BGR : rgb.channels == 3 ? cv::COLOR_RGB2BGR : cv::COLOR_RGBA2BGR);
    cv::resize(bgr, sized, cv::Size(tw, th), 0, 0, cv::INTER_AREA);
    const cv::Point p = tile_at(col++, 0, &tile);
    sized.copyTo(tile);
    Label(sheet, p.x, p.y, "RGB");
  }
  {
    const ImageF depth = FruxelDepth(v);
    const cv::Point p = tile_at(col++, 0, &tile);
    for (int y = 0; y < th; ++y)
      for (int x = 0; x < tw; ++x) {
        const float z = depth.at(x / s, y / s);
        tile.at<cv::Vec3b>(y, x) = z > 0 ? DepthColour(lut, z, g.z_near, g.z_far) : cv::Vec3b(0, 0, 0);
      }
    std::snprintf(text, sizeof text, "depth %.2f-%.2f m", g.z_near, g.z_far);
    Label(sheet, p.x, p.y, text);
  }
  for (size_t n = 0; n < o.slices.size(); ++n) {
    const int k = o.slices[n];
    const cv::Point p = tile_at(static_cast<int>(n) % o.columns, 1 + static_cast<int>(n) / o.columns, &tile);
    const cv::Vec3b on = DepthColour(lut, g.SliceCentre(k), g.z_near, g.z_far);
    for (int y = 0; y < th; ++y)
      for (int x = 0; x < tw; ++x) {
        const uint16_t l = v.at(x / s, y / s, k);
        cv::Vec3b c(0, 0, 0);
        if (l) {
          if (v.kind == FruxelLabels::kOccupancy) c = on;
          else if (v.kind == FruxelLabels::kFraction) c = cv::Vec3b::all(static_cast<uint8_t>(std::min<int>(l, 255)));
          else c = label_colour(l);
        }
        tile.at<cv::Vec3b>(y, x) = c;
      }
    std::snprintf(text, sizeof text, "k=%d z=%.3fm", k, g.SliceCentre(k));
    Label(sheet, p.x, p.y, text);
  }
  cv::Mat rgb_sheet;
  cv::cvtColor(sheet, rgb_sheet, cv::COLOR_BGR2RGB);
  Image8 out(sw, sh, 3);
  std::copy(rgb_sheet.datastart, rgb_sheet.dataend, out.data.begin());
  return out;
}

}  // namespace gtforge
