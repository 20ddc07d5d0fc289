// NPZ (zip of .npy members, formats/npz.h): deflated and stored archives round trip, NumPy loads
// both, deterministic bytes, corrupt archives are refused by name.
#include "formats/npz.h"

#include <gtest/gtest.h>

#include <cstdlib>
#include <cstring>

#include "formats/atomic_file.h"
#include "test_util.h"

namespace gtforge {
namespace {

std::vector<uint16_t> Labels() {
  std::vector<uint16_t> v(30 * 40 * 64, 0);  // mostly empty, like a fruxel volume
  for (size_t i = 0; i < v.size(); i += 97) v[i] = static_cast<uint16_t>(i % 3000);
  return v;
}

TEST(NpzTest, DeflatedAndStoredRoundTrip) {
  const std::vector<uint16_t> v = Labels();
  const std::string npy = EncodeNpy(NpyDtype::kU2, {30, 40, 64}, v.data(), v.size() * 2);
  for (bool compress : {true, false}) {
    const std::string zip = EncodeNpz({{"fruxel", npy}, {"second", EncodeNpy(NpyDtype::kU1, {1}, "\x05", 1)}}, compress);
    EXPECT_EQ(zip.substr(0, 4), std::string("PK\x03\x04", 4));
    const auto m = DecodeNpz(zip, "mem");
    ASSERT_EQ(m.size(), 2u);
    EXPECT_EQ(m[0].name, "fruxel");
    EXPECT_EQ(m[0].npy, npy);
    EXPECT_EQ(m[1].name, "second");
    if (compress) EXPECT_LT(zip.size() * 5, npy.size()) << zip.size();
    else EXPECT_GT(zip.size(), npy.size());
    EXPECT_EQ(zip, EncodeNpz({{"fruxel", npy}, {"second", EncodeNpy(NpyDtype::kU1, {1}, "\x05", 1)}}, compress))
        << "deterministic";
  }
}

TEST(NpzTest, CorruptArchivesAreRefusedByName) {
  const std::vector<uint16_t> v = Labels();
  std::string zip = EncodeNpz({{"a", EncodeNpy(NpyDtype::kU2, {v.size()}, v.data(), v.size() * 2)}}, false);
  zip[200] ^= 1;  // inside the stored data: CRC mismatch
  try {
    DecodeNpz(zip, "x.npz");
    FAIL();
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("x.npz: not a supported .npz file: a.npy: CRC mismatch"), std::string::npos) << e.what();
  }
  EXPECT_THROW(DecodeNpz("PK", "y.npz"), std::runtime_error);
  EXPECT_THROW(DecodeNpz(std::string(100, 'x'), "y.npz"), std::runtime_error);
  testing::TempDir dir;
  WriteNpz(dir / "two.npz", "only", NpyDtype::kU1, {2}, "\x01\x02", 2);
  EXPECT_EQ(ReadNpyOrNpz(dir / "two.npz").data, std::string("\x01\x02", 2));
  EXPECT_THROW(ReadNpyOrNpz(dir / "two.npz", "missing"), std::runtime_error);
}

TEST(NpzTest, NumpyLoadsDeflatedAndStored) {
  testing::TempDir dir;
  const std::vector<uint16_t> v = Labels();
  WriteNpz(dir / "d.npz", "fruxel", NpyDtype::kU2, {30, 40, 64}, v.data(), v.size() * 2, true);
  WriteNpz(dir / "s.npz", "fruxel", NpyDtype::kU2, {30, 40, 64}, v.data(), v.size() * 2, false);
  for (const char* name : {"d.npz", "s.npz"}) {
    const std::string cmd = "/usr/bin/python3 -c \"import numpy as np; a = np.load('" + (dir / name).string() +
                            "')['fruxel']; assert a.dtype == np.uint16 and a.shape == (30, 40, 64) and a.flat[97] == 97 "
                            "and int(a.sum()) == " + std::to_string([&] { long long s = 0; for (auto x : v) s += x; return s; }()) +
                            ", (a.dtype, a.shape)\"";
    EXPECT_EQ(std::system(cmd.c_str()), 0) << name;
  }
}

}  // namespace
}  // namespace gtforge
