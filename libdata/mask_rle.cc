#include "libdata/mask_rle.h"

#include <algorithm>
#include <stdexcept>

namespace gtforge {

MaskRle RleFromRowMajor(const uint8_t* mask, int width, int height) {
  // A column-major 0/1 copy made in square tiles (reading a column of a row-major image touches
  // one cache line per pixel), then one linear scan for the runs.
  constexpr int kTile = 64;
  const size_t w = static_cast<size_t>(width), h = static_cast<size_t>(height);
  std::vector<uint8_t> col(w * h);
  for (size_t y0 = 0; y0 < h; y0 += kTile)
    for (size_t x0 = 0; x0 < w; x0 += kTile)
      for (size_t y = y0; y < std::min(h, y0 + kTile); ++y)
        for (size_t x = x0; x < std::min(w, x0 + kTile); ++x) col[x * h + y] = mask[y * w + x] != 0;
  MaskRle rle;
  rle.width = width;
  rle.height = height;
  uint8_t current = 0;
  uint32_t run = 0;
  for (uint8_t v : col) {
    if (v != current) {
      rle.counts.push_back(run);
      run = 0;
      current = v;
    }
    ++run;
  }
  rle.counts.push_back(run);
  return rle;
}

std::vector<uint8_t> RleToRowMajor(const MaskRle& rle) {
  std::vector<uint8_t> out(static_cast<size_t>(rle.width) * rle.height, 0);
  size_t pos = 0;  // column-major index
  const size_t h = static_cast<size_t>(rle.height);
  for (size_t k = 0; k < rle.counts.size(); ++k) {
    const size_t end = pos + rle.counts[k];
    if (k % 2 == 1)
      for (size_t p = pos; p < end && p < out.size(); ++p) out[(p % h) * rle.width + p / h] = 1;
    pos = end;
  }
  return out;
}

long long RleArea(const MaskRle& rle) {
  long long area = 0;
  for (size_t k = 1; k < rle.counts.size(); k += 2) area += rle.counts[k];
  return area;
}

long long RleIntersection(const MaskRle& a, const MaskRle& b) {
  if (a.width != b.width || a.height != b.height) throw std::invalid_argument("RleIntersection: masks differ in size");
  // Walk the 1-runs of both as [start, end) intervals in column-major order.
  long long inter = 0;
  size_t ka = 1, kb = 1;
  long long sa = a.counts.empty() ? 0 : a.counts[0], sb = b.counts.empty() ? 0 : b.counts[0];
  while (ka < a.counts.size() && kb < b.counts.size()) {
    const long long ea = sa + a.counts[ka], eb = sb + b.counts[kb];
    inter += std::max(0LL, std::min(ea, eb) - std::max(sa, sb));
    if (ea <= eb) {  // advance a to its next 1-run
      sa = ea + (ka + 1 < a.counts.size() ? a.counts[ka + 1] : 0);
      ka += 2;
    } else {
      sb = eb + (kb + 1 < b.counts.size() ? b.counts[kb + 1] : 0);
      kb += 2;
    }
  }
  return inter;
}

double RleIou(const MaskRle& a, long long area_a, const MaskRle& b, long long area_b) {
  const long long inter = RleIntersection(a, b);
  const long long uni = area_a + area_b - inter;
  return uni > 0 ? static_cast<double>(inter) / static_cast<double>(uni) : 0.0;
}

}  // namespace gtforge
