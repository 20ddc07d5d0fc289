#include "tools/pipelines/sample_sheets.h"

#include <algorithm>
#include <cstdio>
#include <cstring>
#include <opencv2/core.hpp>
#include <opencv2/imgproc.hpp>

namespace gtforge {
namespace {

Image8 FromMat(const cv::Mat& m) {
  Image8 out(m.cols, m.rows, 3);
  for (int y = 0; y < m.rows; ++y) std::memcpy(&out.at(0, y), m.ptr<uint8_t>(y), static_cast<size_t>(m.cols) * 3);
  return out;
}

// Where a point of the aligned frame lands in view `view`'s resized image, scaled by `scale`;
// false when behind the camera.
bool ProjectToImage(const std::vector<float>& proj, int view, const float* xyz, int stride, double scale,
                    cv::Point2d& out) {
  const float* p = &proj[12 * static_cast<size_t>(view)];
  const double x = p[0] * xyz[0] + p[1] * xyz[1] + p[2] * xyz[2] + p[3];
  const double y = p[4] * xyz[0] + p[5] * xyz[1] + p[6] * xyz[2] + p[7];
  const double z = p[8] * xyz[0] + p[9] * xyz[1] + p[10] * xyz[2] + p[11];
  if (!(z > 0)) return false;
  out = {x / z * stride * scale, y / z * stride * scale};
  return true;
}

}  // namespace

Image8 RaySheet(const Batch& b, int stride) {
  const BatchArray* images = b.Find("images");
  const auto& proj = b.Get<float>("projection");
  const auto& ray_view = b.Get<int32_t>("ray_view");
  const auto& ray_uv = b.Get<int32_t>("ray_uv");
  const auto& ray_xyz = b.Get<float>("ray_xyz");
  const int views = static_cast<int>(proj.size() / 12);
  const int shown = std::min(views, 8), cols = std::min(shown, 4), rows = (shown + cols - 1) / cols;
  const int ih = images ? static_cast<int>(images->shape[1]) : 480, iw = images ? static_cast<int>(images->shape[2]) : 640;
  const double scale = 0.5;
  const int tw = static_cast<int>(iw * scale), th = static_cast<int>(ih * scale);
  cv::Mat sheet(rows * th, cols * tw, CV_8UC3, cv::Scalar(40, 40, 40));
  const size_t per_view = std::max<size_t>(1, 60 / static_cast<size_t>(views));  // segments per other view
  for (int v = 0; v < shown; ++v) {
    cv::Mat tile = sheet(cv::Rect((v % cols) * tw, (v / cols) * th, tw, th));
    if (images) {
      const auto& px = std::get<std::vector<uint8_t>>(images->data);
      cv::Mat full(ih, iw, CV_8UC3, const_cast<uint8_t*>(px.data() + static_cast<size_t>(v) * ih * iw * 3));
      cv::resize(full, tile, tile.size(), 0, 0, cv::INTER_AREA);
    }
    std::vector<size_t> drawn(static_cast<size_t>(views), 0);
    for (size_t r = 0; r < ray_view.size(); ++r) {
      const int rv = ray_view[r];
      if (rv == v) {
        const cv::Point2d c(ray_uv[2 * r] * stride * scale, ray_uv[2 * r + 1] * stride * scale);
        cv::circle(tile, c, 2, cv::Scalar(255, 230, 0), cv::FILLED, cv::LINE_AA);
        continue;
      }
      if (drawn[static_cast<size_t>(rv)]++ >= per_view) continue;
      cv::Point2d a, z;
      if (!ProjectToImage(proj, v, &ray_xyz[6 * r], stride, scale, a) ||
          !ProjectToImage(proj, v, &ray_xyz[6 * r + 3], stride, scale, z))
        continue;
      cv::line(tile, a, z, cv::Scalar(200, 200, 200), 1, cv::LINE_AA);
      cv::circle(tile, a, 3, cv::Scalar(0, 220, 0), cv::FILLED, cv::LINE_AA);
      cv::circle(tile, z, 3, cv::Scalar(230, 0, 0), cv::FILLED, cv::LINE_AA);
    }
    cv::putText(tile, "view " + std::to_string(v), {6, 16}, cv::FONT_HERSHEY_SIMPLEX, 0.45, cv::Scalar(255, 255, 255), 1,
                cv::LINE_AA);
  }
  return FromMat(sheet);  // RGB order throughout (the images are RGB)
}

Image8 ValidSheet(const Batch& b, const VoxelGridSpec& g) {
  const auto& count = b.Get<int32_t>("valid_count");
  const auto& boxes = b.Get<float>("boxes");
  const int views = static_cast<int>(b.Get<float>("projection").size() / 12);
  const int nx = g.n[0], ny = g.n[1], nz = g.n[2];
  const int cell = std::max(2, 240 / std::max(nx, ny)), cols = std::min(nz, 8), rows = (nz + cols - 1) / cols;
  const int tw = ny * cell + 4, th = nx * cell + 18;  // image x = grid y, image y = grid x
  cv::Mat sheet(rows * th, cols * tw, CV_8UC3, cv::Scalar(40, 40, 40));
  for (int k = 0; k < nz; ++k) {
    cv::Mat tile = sheet(cv::Rect((k % cols) * tw, (k / cols) * th, tw, th));
    for (int i = 0; i < nx; ++i)
      for (int j = 0; j < ny; ++j) {
        const int c = count[(static_cast<size_t>(i) * ny + j) * nz + k];
        const int level = c == 0 ? 0 : 60 + 195 * c / std::max(1, views);
        cv::rectangle(tile, cv::Rect(2 + j * cell, 16 + i * cell, cell, cell),
                      cv::Scalar(level, level, c == 0 ? 0 : level / 2), cv::FILLED);
      }
    const float z = g.origin[2] - nz / 2.0f * g.voxel_size[2] + k * g.voxel_size[2];
    for (size_t m = 0; 6 * m < boxes.size(); ++m) {
      const float* bx = &boxes[6 * m];
      if (z < bx[2] - bx[5] / 2 || z > bx[2] + bx[5] / 2) continue;
      auto to_cell = [&](float v, int axis) {
        return (v - (g.origin[axis] - g.n[axis] / 2.0f * g.voxel_size[axis])) / g.voxel_size[axis] * cell;
      };
      const cv::Point2d lo(2 + to_cell(bx[1] - bx[4] / 2, 1), 16 + to_cell(bx[0] - bx[3] / 2, 0));
      const cv::Point2d hi(2 + to_cell(bx[1] + bx[4] / 2, 1), 16 + to_cell(bx[0] + bx[3] / 2, 0));
      cv::rectangle(tile, cv::Rect(lo, hi), cv::Scalar(255, 60, 60), 1, cv::LINE_AA);
    }
    char label[32];
    std::snprintf(label, sizeof label, "z %.2f m", z);
    cv::putText(tile, label, {4, 12}, cv::FONT_HERSHEY_SIMPLEX, 0.35, cv::Scalar(255, 255, 255), 1, cv::LINE_AA);
  }
  return FromMat(sheet);
}

}  // namespace gtforge
