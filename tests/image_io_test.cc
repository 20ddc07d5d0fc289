// PNG 8/16-bit, JPEG and EXR depth files: exact round trips, channel order, errors.
#include "formats/image_io.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <limits>
#include <opencv2/imgcodecs.hpp>
#include <random>
#include <stdexcept>
#include <string>

#include "formats/atomic_file.h"
#include "tests/test_util.h"

namespace gtforge {
namespace {

namespace fs = std::filesystem;
using testing::ErrorOf;
using testing::HasTempFiles;
using testing::TempDir;

TEST(ImageIo, Png16RoundTripIsExact) {
  TempDir dir;
  std::mt19937 rng(5);
  Image16 depth(37, 23, 1);
  for (auto& v : depth.data) v = static_cast<uint16_t>(rng());
  depth.at(0, 0) = 0;
  depth.at(1, 0) = 65535;
  const fs::path path = dir / "depth" / "000012.png";
  WritePng16(path, depth);
  const Image16 back = ReadPng16(path);
  EXPECT_EQ(back.width, 37);
  EXPECT_EQ(back.height, 23);
  EXPECT_EQ(back.channels, 1);
  EXPECT_EQ(back.data, depth.data);
  // OpenCV's own reader agrees (16-bit, one channel).
  const cv::Mat m = cv::imread(path.string(), cv::IMREAD_UNCHANGED);
  ASSERT_EQ(m.type(), CV_16UC1);
  EXPECT_EQ(m.at<uint16_t>(0, 1), 65535);
  EXPECT_EQ(m.at<uint16_t>(5, 7), depth.at(7, 5));
  EXPECT_FALSE(HasTempFiles(dir.path()));
}

TEST(ImageIo, Png16DecodesExactlyWithLibpngAtEveryLevelAndSize) {
  TempDir dir;
  std::mt19937 rng(11);
  for (const auto& [w, h] : std::vector<std::pair<int, int>>{{1, 1}, {37, 23}, {640, 3}, {5, 200}}) {
    Image16 depth(w, h, 1);
    for (size_t i = 0; i < depth.data.size(); ++i)  // smooth runs, noise, and both extremes
      depth.data[i] = i % 7 == 0 ? 0 : i % 11 == 0 ? 65535 : static_cast<uint16_t>(1000 + i % 97 + rng() % 5);
    for (int level : {0, 1, 6, 9}) {
      const fs::path path = dir / ("d" + std::to_string(w) + "_" + std::to_string(level) + ".png");
      WritePng16(path, depth, level);
      const cv::Mat m = cv::imread(path.string(), cv::IMREAD_UNCHANGED);  // libpng checks the CRCs
      ASSERT_EQ(m.type(), CV_16UC1) << path;
      ASSERT_EQ(m.cols, w);
      ASSERT_EQ(m.rows, h);
      for (int y = 0; y < h; ++y)
        for (int x = 0; x < w; ++x) ASSERT_EQ(m.at<uint16_t>(y, x), depth.at(x, y)) << path << " " << x << "," << y;
    }
  }
  EXPECT_NE(ErrorOf([&] { WritePng16(dir / "bad.png", Image16(2, 2, 1), 10); }).find("expected 0..9"), std::string::npos);
}

TEST(ImageIo, Png8RgbKeepsChannelOrder) {
  TempDir dir;
  std::mt19937 rng(6);
  Image8 rgb(16, 9, 3);
  for (auto& v : rgb.data) v = static_cast<uint8_t>(rng());
  rgb.at(0, 0, 0) = 255;  // pure red at (0, 0)
  rgb.at(0, 0, 1) = 0;
  rgb.at(0, 0, 2) = 0;
  const fs::path path = dir / "rgb.png";
  WritePng(path, rgb);
  const Image8 back = ReadPng8(path);
  EXPECT_EQ(back.channels, 3);
  EXPECT_EQ(back.data, rgb.data);
  const cv::Mat bgr = cv::imread(path.string(), cv::IMREAD_UNCHANGED);
  ASSERT_EQ(bgr.type(), CV_8UC3);
  EXPECT_EQ(bgr.at<cv::Vec3b>(0, 0), cv::Vec3b(0, 0, 255));  // OpenCV sees BGR

  Image8 mask(5, 4, 1, 0);
  mask.at(2, 3) = 255;
  WritePng(dir / "mask.png", mask, 9);
  const Image8 mback = ReadPng8(dir / "mask.png");
  EXPECT_EQ(mback.channels, 1);
  EXPECT_EQ(mback.data, mask.data);

  Image8 rgba(3, 2, 4, 7);
  rgba.at(1, 1, 3) = 128;
  rgba.at(1, 1, 0) = 200;
  WritePng(dir / "rgba.png", rgba);
  EXPECT_EQ(ReadPng8(dir / "rgba.png").data, rgba.data);
}

// FNV-1a 64 of `bytes`, as 16 hex digits.
std::string Digest(const std::string& bytes) {
  uint64_t h = 0xcbf29ce484222325ull;
  for (unsigned char c : bytes) h = (h ^ c) * 0x100000001b3ull;
  char hex[17];
  std::snprintf(hex, sizeof hex, "%016llx", static_cast<unsigned long long>(h));
  return hex;
}

// The encoders' bytes are fixed: every run, every process, every thread count writes these
// files (digests recorded with Debian 12's zlib 1.2.13 and libpng 1.6.39; a library update that
// changes them must be noticed, since datasets are compared byte for byte).
TEST(ImageIo, PngBytesMatchTheRecordedDigests) {
  TempDir dir;
  Image8 img(64, 64, 3);
  for (size_t i = 0; i < img.data.size(); ++i) img.data[i] = static_cast<uint8_t>(i * 7);
  Image16 depth(64, 48, 1);
  for (size_t i = 0; i < depth.data.size(); ++i) depth.data[i] = static_cast<uint16_t>(i * 977);
  Image8 mask(64, 48, 1, 0);
  for (int y = 10; y < 30; ++y)
    for (int x = 5; x < 40; ++x) mask.at(x, y) = 1;
  WritePng(dir / "rgb.png", img, 1);
  WritePng16(dir / "depth.png", depth, 1);
  WriteMaskPng(dir / "mask.png", mask);
  EXPECT_EQ(Digest(ReadFileBytes(dir / "rgb.png")), "947ab84dc627dbcd");
  EXPECT_EQ(Digest(ReadFileBytes(dir / "depth.png")), "3bdbfa13103c8567");
  EXPECT_EQ(Digest(ReadFileBytes(dir / "mask.png")), "a3a0b08c93601731");  // own encoder (filter Up, Z_RLE)
}

// Masks are encoded by gtforge itself (filter Up, zlib); libpng (through OpenCV) must read them as
// exactly 0/255, what bop_toolkit's inout.load_im returns. Any non-zero mask value means 255.
TEST(ImageIo, MaskPngDecodesToExactly0And255ThroughLibpng) {
  TempDir dir;
  Image8 mask(97, 61, 1, 0);
  for (int y = 0; y < mask.height; ++y)
    for (int x = 0; x < mask.width; ++x) {
      const int dx = x - 40, dy = y - 30;
      mask.at(x, y) = dx * dx + dy * dy < 400 || (x * 7 + y * 3) % 11 == 0 ? static_cast<uint8_t>(1 + x % 3) : 0;
    }
  WriteMaskPng(dir / "mask.png", mask);
  const Image8 back = ReadPng8(dir / "mask.png");
  ASSERT_EQ(back.channels, 1);
  ASSERT_EQ(back.width, mask.width);
  ASSERT_EQ(back.height, mask.height);
  for (size_t i = 0; i < mask.data.size(); ++i) ASSERT_EQ(back.data[i], mask.data[i] ? 255 : 0) << "pixel " << i;
}

TEST(ImageIo, JpegRoundTripIsClose) {
  TempDir dir;
  Image8 img(32, 32, 3);
  for (int y = 0; y < 32; ++y)
    for (int x = 0; x < 32; ++x) {
      img.at(x, y, 0) = 220;  // reddish, smooth
      img.at(x, y, 1) = static_cast<uint8_t>(x * 4);
      img.at(x, y, 2) = 30;
    }
  const fs::path path = dir / "rgb" / "000001.jpg";
  WriteJpeg(path, img, 95);
  const Image8 back = ReadPng8(path);
  ASSERT_EQ(back.channels, 3);
  ASSERT_EQ(back.data.size(), img.data.size());
  double err = 0;
  for (size_t i = 0; i < img.data.size(); ++i) err += std::abs(int(back.data[i]) - int(img.data[i]));
  EXPECT_LT(err / img.data.size(), 3.0);
  EXPECT_GT(back.at(16, 16, 0), 200);  // red stayed in channel 0
  EXPECT_LT(back.at(16, 16, 2), 50);
}

TEST(ImageIo, ExrDepthRoundTripIsExact) {
  TempDir dir;
  ImageF depth(29, 17, 1);
  std::mt19937 rng(7);
  std::uniform_real_distribution<float> u(0.f, 10.f);
  for (auto& v : depth.data) v = u(rng);
  depth.at(0, 0) = 0.f;
  depth.at(1, 0) = 1e-30f;
  depth.at(2, 0) = std::numeric_limits<float>::infinity();
  depth.at(3, 0) = 1234.5678f;
  const fs::path path = dir / "depth.exr";
  WriteExrDepth(path, depth);
  const ImageF back = ReadExrDepth(path);
  EXPECT_EQ(back.width, 29);
  EXPECT_EQ(back.height, 17);
  EXPECT_EQ(back.channels, 1);
  ASSERT_EQ(back.data.size(), depth.data.size());
  EXPECT_EQ(std::memcmp(back.data.data(), depth.data.data(), depth.data.size() * sizeof(float)), 0);
  EXPECT_FALSE(HasTempFiles(dir.path()));
}

TEST(ImageIo, ErrorsNamePathAndCause) {
  TempDir dir;
  std::string msg = ErrorOf([&] { ReadPng16(dir / "missing.png"); });
  EXPECT_NE(msg.find("missing.png"), std::string::npos) << msg;
  EXPECT_NE(msg.find("not found"), std::string::npos) << msg;

  WritePng(dir / "eight.png", Image8(4, 4, 1, 9));
  msg = ErrorOf([&] { ReadPng16(dir / "eight.png"); });
  EXPECT_NE(msg.find("eight.png"), std::string::npos) << msg;
  EXPECT_NE(msg.find("expected a 16-bit image, got 8-bit"), std::string::npos) << msg;

  WritePng16(dir / "sixteen.png", Image16(4, 4, 1, 9));
  msg = ErrorOf([&] { ReadPng8(dir / "sixteen.png"); });
  EXPECT_NE(msg.find("sixteen.png: expected an 8-bit image, got 16-bit"), std::string::npos) << msg;

  WriteFileAtomic(dir / "junk.png", "not a png");
  msg = ErrorOf([&] { ReadPng8(dir / "junk.png"); });
  EXPECT_NE(msg.find("junk.png: cannot decode"), std::string::npos) << msg;

  WriteFileAtomic(dir / "junk.exr", "not an exr file at all");
  msg = ErrorOf([&] { ReadExrDepth(dir / "junk.exr"); });
  EXPECT_NE(msg.find("junk.exr"), std::string::npos) << msg;

  msg = ErrorOf([&] { ReadExrDepth(dir / "none.exr"); });
  EXPECT_NE(msg.find("none.exr: file not found"), std::string::npos) << msg;

  msg = ErrorOf([&] { WritePng16(dir / "two.png", Image16(2, 2, 2)); });
  EXPECT_NE(msg.find("two.png"), std::string::npos) << msg;
  Image8 bad(4, 4, 3);
  bad.data.pop_back();
  msg = ErrorOf([&] { WritePng(dir / "short.png", bad); });
  EXPECT_NE(msg.find("short.png"), std::string::npos) << msg;
  EXPECT_FALSE(fs::exists(dir / "short.png"));
  EXPECT_FALSE(HasTempFiles(dir.path()));
}

}  // namespace
}  // namespace gtforge
