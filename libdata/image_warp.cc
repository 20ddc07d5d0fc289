#include "libdata/image_warp.h"

#include <algorithm>
#include <cmath>

namespace gtforge {

namespace {

// Source coordinate of destination index i along one axis, or NaN outside the source.
inline double SourceCoord(int i, double s, double t, int size) {
  const double u = (i - t) / s;
  return u >= -0.5 && u <= size - 0.5 ? u : NAN;
}

}  // namespace

Image8 WarpBilinear(const Image8& src, const PixelMap& m, int width, int height) {
  // Fixed point: weights in 1/256 steps, the sum rounded half up (>> 16 after + 2^15).
  Image8 out(width, height, src.channels, 0);
  const int c = src.channels;
  std::vector<int> x0(width), x1(width), ax(width);
  std::vector<char> okx(width);
  for (int x = 0; x < width; ++x) {
    const double u = SourceCoord(x, m.sx, m.tx, src.width);
    okx[x] = !std::isnan(u);
    if (!okx[x]) continue;
    const double f = std::floor(u);
    x0[x] = std::clamp(static_cast<int>(f), 0, src.width - 1) * c;
    x1[x] = std::clamp(static_cast<int>(f) + 1, 0, src.width - 1) * c;
    ax[x] = static_cast<int>(std::lround((u - f) * 256));
  }
  for (int y = 0; y < height; ++y) {
    const double v = SourceCoord(y, m.sy, m.ty, src.height);
    if (std::isnan(v)) continue;
    const double f = std::floor(v);
    const int y0 = std::clamp(static_cast<int>(f), 0, src.height - 1), y1 = std::clamp(static_cast<int>(f) + 1, 0, src.height - 1);
    const int ay = static_cast<int>(std::lround((v - f) * 256));
    const uint8_t* r0 = &src.data[static_cast<size_t>(y0) * src.width * c];
    const uint8_t* r1 = &src.data[static_cast<size_t>(y1) * src.width * c];
    uint8_t* o = &out.data[static_cast<size_t>(y) * width * c];
    for (int x = 0; x < width; ++x) {
      if (!okx[x]) continue;
      const int a = ax[x], i0 = x0[x], i1 = x1[x];
      for (int k = 0; k < c; ++k) {
        const int top = r0[i0 + k] * (256 - a) + r0[i1 + k] * a, bottom = r1[i0 + k] * (256 - a) + r1[i1 + k] * a;
        o[x * c + k] = static_cast<uint8_t>((top * (256 - ay) + bottom * ay + 32768) >> 16);
      }
    }
  }
  return out;
}

template <typename T>
Image<T> WarpNearest(const Image<T>& src, const PixelMap& m, int width, int height) {
  Image<T> out(width, height, src.channels, T());
  const int c = src.channels;
  std::vector<int> sx(width);
  for (int x = 0; x < width; ++x) {
    const double u = SourceCoord(x, m.sx, m.tx, src.width);
    sx[x] = std::isnan(u) ? -1 : std::clamp(static_cast<int>(std::floor(u + 0.5)), 0, src.width - 1);
  }
  for (int y = 0; y < height; ++y) {
    const double v = SourceCoord(y, m.sy, m.ty, src.height);
    if (std::isnan(v)) continue;
    const int sy = std::clamp(static_cast<int>(std::floor(v + 0.5)), 0, src.height - 1);
    const T* row = &src.data[static_cast<size_t>(sy) * src.width * c];
    T* o = &out.data[static_cast<size_t>(y) * width * c];
    if (c == 1) {
      for (int x = 0; x < width; ++x)
        if (sx[x] >= 0) o[x] = row[sx[x]];
    } else {
      for (int x = 0; x < width; ++x)
        if (sx[x] >= 0)
          for (int k = 0; k < c; ++k) o[x * c + k] = row[sx[x] * c + k];
    }
  }
  return out;
}

template Image<uint8_t> WarpNearest(const Image<uint8_t>&, const PixelMap&, int, int);
template Image<uint16_t> WarpNearest(const Image<uint16_t>&, const PixelMap&, int, int);
template Image<float> WarpNearest(const Image<float>&, const PixelMap&, int, int);

PixelBox ClipBox(const PixelBox& b, int width, int height) {
  if (!BoxKnown(b)) return b;
  const double x0 = std::max(b[0], 0.0), y0 = std::max(b[1], 0.0);
  const double x1 = std::min(b[0] + b[2], width - 1.0), y1 = std::min(b[1] + b[3], height - 1.0);
  if (x1 < x0 || y1 < y0) return {-1, -1, -1, -1};
  return {x0, y0, x1 - x0, y1 - y0};
}

}  // namespace gtforge
