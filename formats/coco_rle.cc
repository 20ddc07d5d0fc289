#include "formats/coco_rle.h"

#include <stdexcept>

namespace gtforge {

namespace {

// Bits of one character's group, the flag that another group follows, the sign of the last.
constexpr int kGroupBits = 5;
constexpr int kMore = 0x20, kSign = 0x10, kValue = 0x1f;
constexpr char kFirstChar = 48;  // '0'; the characters are '0' (48) .. 'o' (111)
constexpr int kMaxGroups = 8;    // 40 bits: far beyond any count of a real image

void CheckTotal(long long total, int height, int width, const std::string& where) {
  const long long pixels = static_cast<long long>(height) * width;
  if (total != pixels)
    throw std::runtime_error(where + ": counts sum to " + std::to_string(total) + ", expected height * width = " +
                             std::to_string(height) + " * " + std::to_string(width) + " = " + std::to_string(pixels));
}

}  // namespace

std::string EncodeCocoRleString(const MaskRle& rle) {
  std::string s;
  for (size_t i = 0; i < rle.counts.size(); ++i) {
    long long x = rle.counts[i];
    if (i > 2) x -= rle.counts[i - 2];
    bool more = true;
    while (more) {
      int c = static_cast<int>(x & kValue);
      x >>= kGroupBits;  // arithmetic shift: a negative difference ends at -1
      more = (c & kSign) ? x != -1 : x != 0;
      if (more) c |= kMore;
      s.push_back(static_cast<char>(c + kFirstChar));
    }
  }
  return s;
}

MaskRle DecodeCocoRleString(std::string_view s, int height, int width, const std::string& where) {
  MaskRle rle;
  rle.height = height;
  rle.width = width;
  const long long pixels = static_cast<long long>(height) * width;
  long long total = 0;
  size_t p = 0;
  while (p < s.size()) {
    const size_t start = p;
    long long x = 0;
    int k = 0;
    bool more = true;
    while (more) {
      if (p >= s.size())
        throw std::runtime_error(where + ": the string ends inside a count (character " + std::to_string(start) +
                                 " on: the last character has the continuation bit 0x20)");
      const int c = static_cast<unsigned char>(s[p]) - kFirstChar;
      if (c < 0 || c > 63)
        throw std::runtime_error(where + ": character " + std::to_string(p) + " ('" + std::string(1, s[p]) +
                                 "') is outside '0'..'o' (COCO compressed RLE)");
      if (k >= kMaxGroups) throw std::runtime_error(where + ": count at character " + std::to_string(start) + " is too long");
      x |= static_cast<long long>(c & kValue) << (kGroupBits * k);
      more = (c & kMore) != 0;
      ++p;
      ++k;
      if (!more && (c & kSign)) x -= 1LL << (kGroupBits * k);  // sign-extend the last group
    }
    const size_t m = rle.counts.size();
    if (m > 2) x += rle.counts[m - 2];
    if (x < 0 || x > pixels)
      throw std::runtime_error(where + ": count " + std::to_string(m) + " (at character " + std::to_string(start) +
                               ") is " + std::to_string(x) + ", expected 0.." + std::to_string(pixels));
    total += x;
    if (total > pixels) CheckTotal(total, height, width, where);
    rle.counts.push_back(static_cast<uint32_t>(x));
  }
  CheckTotal(total, height, width, where);
  return rle;
}

MaskRle CocoRleFromCounts(const std::vector<long long>& counts, int height, int width, const std::string& where) {
  MaskRle rle;
  rle.height = height;
  rle.width = width;
  const long long pixels = static_cast<long long>(height) * width;
  long long total = 0;
  for (size_t i = 0; i < counts.size(); ++i) {
    if (counts[i] < 0 || counts[i] > pixels)
      throw std::runtime_error(where + "[" + std::to_string(i) + "]: count " + std::to_string(counts[i]) + ", expected 0.." +
                               std::to_string(pixels));
    total += counts[i];
    rle.counts.push_back(static_cast<uint32_t>(counts[i]));
  }
  CheckTotal(total, height, width, where);
  return rle;
}

}  // namespace gtforge
