#include "annotate/render_comparison.h"

#include <algorithm>
#include <cmath>
#include <vector>

namespace gtforge {

namespace {

double Median(std::vector<double>& v) {
  if (v.empty()) return 0;
  const size_t mid = v.size() / 2;
  std::nth_element(v.begin(), v.begin() + mid, v.end());
  return v[mid];
}

double Iou(long long both, long long a, long long b) {
  const long long uni = a + b - both;
  return uni > 0 ? double(both) / double(uni) : 1.0;
}

}  // namespace

double MaskIoU(const Image8& a, const Image8& b) {
  long long both = 0, na = 0, nb = 0;
  for (size_t i = 0; i < a.data.size(); ++i) {
    na += a.data[i] != 0;
    nb += b.data[i] != 0;
    both += a.data[i] && b.data[i];
  }
  return Iou(both, na, nb);
}

GtRenderComparison CompareWithRender(const AnnotationRender& render, int g, const Image8& stored_mask,
                                     const Image8& stored_visib, const ImageF& stored_depth, double tolerance) {
  GtRenderComparison c;
  const Image8& rendered = render.silhouettes.at(g).mask;
  long long mask_both = 0, visib_both = 0;
  std::vector<double> offsets, ratios, residuals;
  for (int y = 0; y < rendered.height; ++y) {
    for (int x = 0; x < rendered.width; ++x) {
      const bool r = rendered.at(x, y) != 0, m = stored_mask.at(x, y) != 0, v = stored_visib.at(x, y) != 0;
      const bool front = render.instance.at(x, y) == g;
      const float d_stored = stored_depth.at(x, y), d_render = render.depth.at(x, y);
      const bool agree = front && std::abs(d_stored - d_render) <= tolerance;
      const bool expected_visible = r && front && (d_stored == 0 || agree);
      c.mask_px += m;
      c.rendered_px += r;
      mask_both += m && r;
      c.visib_px += v;
      c.expected_visib_px += expected_visible;
      visib_both += v && expected_visible;
      if (!v || d_stored <= 0) continue;
      ++c.depth_px;
      c.depth_agree_px += agree;
      if (agree) residuals.push_back(std::abs(double(d_stored) - d_render));
      if (front) {
        offsets.push_back(double(d_stored) - d_render);
        ratios.push_back(double(d_stored) / d_render);
      }
    }
  }
  c.mask_iou = Iou(mask_both, c.mask_px, c.rendered_px);
  c.visib_iou = Iou(visib_both, c.visib_px, c.expected_visib_px);
  c.depth_share = c.depth_px > 0 ? double(c.depth_agree_px) / double(c.depth_px) : 1.0;
  c.median_offset = Median(offsets);
  c.median_ratio = ratios.empty() ? 1.0 : Median(ratios);
  if (!residuals.empty()) {
    const size_t k = std::min(residuals.size() - 1, static_cast<size_t>(0.95 * residuals.size()));
    std::nth_element(residuals.begin(), residuals.begin() + k, residuals.end());
    c.p95_abs_residual = residuals[k];
  }
  return c;
}

MaskShift BestMaskShift(const Image8& stored, const Image8& reference, int radius) {
  const int W = stored.width, H = stored.height;
  long long n_ref = 0;
  for (uint8_t v : reference.data) n_ref += v != 0;
  MaskShift best;
  best.iou = -1;
  for (int dy = -radius; dy <= radius; ++dy) {
    for (int dx = -radius; dx <= radius; ++dx) {
      long long both = 0, kept = 0;  // kept: stored pixels that stay inside the image
      for (int y = std::max(0, -dy); y < std::min(H, H - dy); ++y) {
        for (int x = std::max(0, -dx); x < std::min(W, W - dx); ++x) {
          if (!stored.at(x, y)) continue;
          ++kept;
          both += reference.at(x + dx, y + dy) != 0;
        }
      }
      const double iou = Iou(both, kept, n_ref);
      const bool better = iou > best.iou + 1e-12 ||
                          (std::abs(iou - best.iou) <= 1e-12 && std::abs(dx) + std::abs(dy) < std::abs(best.dx) + std::abs(best.dy));
      if (better) best = {dx, dy, iou};
    }
  }
  return best;
}

}  // namespace gtforge
