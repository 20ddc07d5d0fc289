#include "libdata/mask_rle.h"

#include <algorithm>
#include <stdexcept>

namespace gtforge {

MaskRle RleFromRowMajor(const uint8_t* mask, int width, int height) {
  MaskRle rle;
  rle.width = width;
  rle.height = height;
  uint8_t current = 0;
  uint32_t run = 0;
  for (int x = 0; x < width; ++x)
    for (int y = 0; y < height; ++y) {
      const uint8_t v = mask[static_cast<size_t>(y) * width + x] != 0;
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
