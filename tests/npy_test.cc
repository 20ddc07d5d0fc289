// NPY v1.0 writer/reader: exact header bytes, round trips, and NumPy itself when installed.
#include "formats/npy.h"

#include <gtest/gtest.h>

#include <cstdlib>
#include <cstring>
#include <fstream>

#include "formats/atomic_file.h"
#include "test_util.h"

namespace gtforge {
namespace {

TEST(NpyTest, HeaderBytesAreVersion1PaddedTo64) {
  const std::vector<uint16_t> v(2 * 3 * 4, 7);
  const std::string b = EncodeNpy(NpyDtype::kU2, {2, 3, 4}, v.data(), v.size() * 2);
  ASSERT_GE(b.size(), 10u);
  EXPECT_EQ(b.substr(0, 8), std::string("\x93NUMPY\x01\x00", 8));
  const size_t len = static_cast<uint8_t>(b[8]) | (static_cast<uint8_t>(b[9]) << 8);
  EXPECT_EQ((10 + len) % 64, 0u);
  const std::string dict = b.substr(10, len);
  EXPECT_EQ(dict.rfind("{'descr': '<u2', 'fortran_order': False, 'shape': (2, 3, 4), }", 0), 0u) << dict;
  EXPECT_EQ(dict.back(), '\n');
  EXPECT_EQ(dict.find_first_not_of(' ', 63), len - 1) << "spaces then one newline";
  EXPECT_EQ(b.size(), 10 + len + v.size() * 2);
  EXPECT_EQ(static_cast<uint8_t>(b[10 + len]), 7);  // little-endian data
  EXPECT_EQ(static_cast<uint8_t>(b[11 + len]), 0);
}

TEST(NpyTest, DescrsAndOneDimensionalShape) {
  const uint8_t x[3] = {1, 2, 3};
  const std::string b = EncodeNpy(NpyDtype::kU1, {3}, x, 3);
  EXPECT_NE(b.find("'descr': '|u1'"), std::string::npos);
  EXPECT_NE(b.find("'shape': (3,)"), std::string::npos);
  EXPECT_STREQ(NpyDescr(NpyDtype::kF4), "<f4");
  EXPECT_STREQ(NpyDescr(NpyDtype::kF8), "<f8");
  EXPECT_STREQ(NpyDescr(NpyDtype::kU4), "<u4");
  EXPECT_THROW(EncodeNpy(NpyDtype::kU2, {3}, x, 3), std::invalid_argument);
}

TEST(NpyTest, RoundTripThroughFile) {
  testing::TempDir dir;
  std::vector<float> v(5 * 6);
  for (size_t i = 0; i < v.size(); ++i) v[i] = 0.25f * i;
  WriteNpy(dir / "a.npy", NpyDtype::kF4, {5, 6}, v.data(), v.size() * 4);
  const NpyArray a = ReadNpy(dir / "a.npy");
  EXPECT_EQ(a.dtype, NpyDtype::kF4);
  EXPECT_EQ(a.shape, (std::vector<size_t>{5, 6}));
  ASSERT_EQ(a.data.size(), v.size() * 4);
  EXPECT_EQ(std::memcmp(a.data.data(), v.data(), a.data.size()), 0);
  WriteFileAtomic(dir / "bad.npy", "\x93NUMPY\x01\x00");
  EXPECT_THROW(ReadNpy(dir / "bad.npy"), std::runtime_error);
}

TEST(NpyTest, NumpyLoadsIt) {
  // Debian's python3-numpy (scripts/install-deps.sh) for the system interpreter, not a pyenv one.
  testing::TempDir dir;
  std::vector<uint16_t> v(2 * 3 * 4);
  for (size_t i = 0; i < v.size(); ++i) v[i] = static_cast<uint16_t>(1000 * i);
  WriteNpy(dir / "v.npy", NpyDtype::kU2, {2, 3, 4}, v.data(), v.size() * 2);
  const std::string cmd = "/usr/bin/python3 -c \"import numpy as np; a = np.load('" + (dir / "v.npy").string() +
                          "'); assert a.dtype == np.uint16 and a.shape == (2, 3, 4) and a[1, 2, 3] == 23000, (a.dtype, a.shape)\"";
  EXPECT_EQ(std::system(cmd.c_str()), 0);
}

}  // namespace
}  // namespace gtforge
