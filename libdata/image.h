// A plain interleaved image buffer; formats/ reads and writes it.
#pragma once

#include <cstddef>
#include <cstdint>
#include <vector>

namespace gtforge {

template <typename T>
struct Image {
  int width = 0, height = 0, channels = 1;
  std::vector<T> data;  // row-major, channels interleaved

  Image() = default;
  Image(int w, int h, int c = 1, T fill = T()) : width(w), height(h), channels(c),
      data(static_cast<size_t>(w) * h * c, fill) {}
  bool empty() const { return data.empty(); }
  T& at(int x, int y, int c = 0) { return data[(static_cast<size_t>(y) * width + x) * channels + c]; }
  const T& at(int x, int y, int c = 0) const {
    return data[(static_cast<size_t>(y) * width + x) * channels + c];
  }
};

using Image8 = Image<uint8_t>;
using Image16 = Image<uint16_t>;
using ImageF = Image<float>;
using ImageI = Image<int32_t>;

}  // namespace gtforge
