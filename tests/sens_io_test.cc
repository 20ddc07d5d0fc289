// ScanNet .sens v4: files written by an independent Python writer (struct + zlib, the byte layout
// of ScanNet's SensorData.py) read back field by field; gtforge's writer checked by an independent
// Python reader and byte for byte against the Python file; truncation at many cut points, bad
// version and compression types, depth streams of the wrong size; atomic writes.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdlib>
#include <fstream>
#include <limits>
#include <stdexcept>

#include "formats/atomic_file.h"
#include "formats/sens_io.h"
#include "tests/test_util.h"

namespace gtforge {
namespace {

namespace fs = std::filesystem;
using testing::TempDir;

using testing::Q;

// The content both writers produce (the Python below spells out the same formulas).
constexpr int kFrames = 4, kDepthW = 16, kDepthH = 12, kInvalidFrame = 2;

SensHeader TestHeader() {
  SensHeader h;
  h.sensor_name = "StructureSensor";
  for (int k = 0; k < 16; ++k) {
    h.intrinsic_color[k] = 0.5f * k + 1;
    h.intrinsic_depth[k] = -0.25f * k;
    h.extrinsic_depth[k] = static_cast<float>(k);
  }
  h.color_width = 40;
  h.color_height = 30;
  h.depth_width = kDepthW;
  h.depth_height = kDepthH;
  h.depth_shift = 1000.f;
  return h;
}

SensMatrix TestPose(int i) {
  SensMatrix m;
  for (int k = 0; k < 16; ++k) m[k] = i * 100 + k * 0.125f;
  if (i == kInvalidFrame) m[0] = -std::numeric_limits<float>::infinity();
  return m;
}

std::string TestColor(int i) {
  std::string s = "\xff\xd8";
  for (int j = 0; j < 50 + 17 * i; ++j) s += static_cast<char>((i * 31 + j * 7) % 256);
  return s;
}

Image16 TestDepth(int i) {
  Image16 d(kDepthW, kDepthH, 1);
  for (int y = 0; y < kDepthH; ++y)
    for (int x = 0; x < kDepthW; ++x) d.at(x, y) = static_cast<uint16_t>((x * 37 + y * 101 + i * 1009) % 65536);
  return d;
}

const char* kPythonCommon = R"PY(
import struct, sys, zlib
W, H, N, BAD = 16, 12, 4, 2
def header():
    return dict(name=b'StructureSensor', ic=[0.5*k+1 for k in range(16)], ec=[float(k in (0,5,10,15)) for k in range(16)],
                id=[-0.25*k for k in range(16)], ed=[float(k) for k in range(16)], cw=40, ch=30, shift=1000.0)
def pose(i):
    m = [i*100 + k*0.125 for k in range(16)]
    if i == BAD: m[0] = float('-inf')
    return m
def color(i):
    return b'\xff\xd8' + bytes((i*31 + j*7) % 256 for j in range(50 + 17*i))
def depth(i):
    return struct.pack('<%dH' % (W*H), *[(x*37 + y*101 + i*1009) % 65536 for y in range(H) for x in range(W)])
)PY";

// Independent writer: the layout of SensorData.py's load(), packed field by field.
const char* kPythonWriter = R"PY(
h = header()
out = struct.pack('<I', 4) + struct.pack('<Q', len(h['name'])) + h['name']
for m in (h['ic'], h['ec'], h['id'], h['ed']): out += struct.pack('<16f', *m)
out += struct.pack('<ii', 2, 1) + struct.pack('<IIII', h['cw'], h['ch'], W, H) + struct.pack('<f', h['shift'])
out += struct.pack('<Q', N)
for i in range(N):
    c, d = color(i), zlib.compress(depth(i))
    out += struct.pack('<16f', *pose(i)) + struct.pack('<QQQQ', 1000000*i + 7, 1000000*i + 9, len(c), len(d)) + c + d
open(sys.argv[1], 'wb').write(out)
)PY";

// Independent reader: unpacks a file and compares every field with the formulas above.
const char* kPythonReader = R"PY(
b = open(sys.argv[1], 'rb').read(); p = 0
def take(fmt):
    global p
    v = struct.unpack_from('<' + fmt, b, p); p += struct.calcsize('<' + fmt); return v
def check(what, got, want):
    if got != want: sys.exit('%s: got %r, want %r' % (what, got, want))
h = header()
check('version', take('I')[0], 4)
n = take('Q')[0]; check('name', b[p:p+n], h['name']); p += n
for key in ('ic', 'ec', 'id', 'ed'): check(key, list(take('16f')), h[key])
check('compression', take('ii'), (2, 1)); check('sizes', take('IIII'), (40, 30, W, H)); check('shift', take('f')[0], 1000.0)
check('frames', take('Q')[0], N)
for i in range(N):
    check('pose %d' % i, list(take('16f')), pose(i))
    tc, td, nc, nd = take('QQQQ')
    check('timestamps %d' % i, (tc, td), (1000000*i + 7, 1000000*i + 9))
    check('colour %d' % i, b[p:p+nc], color(i)); p += nc
    check('depth %d' % i, zlib.decompress(b[p:p+nd]), depth(i)); p += nd
check('end', p, len(b))
)PY";

void RunPython(const TempDir& dir, const std::string& name, const std::string& body, const fs::path& arg) {
  ASSERT_EQ(std::system("/usr/bin/python3 -c 'import zlib' >/dev/null 2>&1"), 0) << "/usr/bin/python3";
  const fs::path script = dir / name;
  WriteFileAtomic(script, std::string(kPythonCommon) + body);
  const std::string cmd = "/usr/bin/python3 " + Q(script) + " " + Q(arg) + " 2>&1";
  ASSERT_EQ(std::system(cmd.c_str()), 0) << cmd;
}

void WriteTestFile(const fs::path& path) {
  SensWriter w(path, TestHeader());
  for (int i = 0; i < kFrames; ++i)
    w.AddFrame(TestPose(i), 1000000ull * i + 7, 1000000ull * i + 9, TestColor(i), TestDepth(i));
  w.Close();
}

void ExpectMatrixEq(const SensMatrix& a, const SensMatrix& b, const std::string& what) {
  for (int k = 0; k < 16; ++k) EXPECT_EQ(a[k], b[k]) << what << "[" << k << "]";
}

// Reads every frame and compares it with the formulas.
void ExpectTestContent(const fs::path& path) {
  SensReader r(path);
  const SensHeader& h = r.header();
  const SensHeader want = TestHeader();
  EXPECT_EQ(h.sensor_name, want.sensor_name);
  ExpectMatrixEq(h.intrinsic_color, want.intrinsic_color, "intrinsic_color");
  ExpectMatrixEq(h.extrinsic_color, SensIdentity(), "extrinsic_color");
  ExpectMatrixEq(h.intrinsic_depth, want.intrinsic_depth, "intrinsic_depth");
  ExpectMatrixEq(h.extrinsic_depth, want.extrinsic_depth, "extrinsic_depth");
  EXPECT_EQ(h.color_compression, 2);
  EXPECT_EQ(h.depth_compression, 1);
  EXPECT_EQ(h.color_width, 40u);
  EXPECT_EQ(h.color_height, 30u);
  EXPECT_EQ(h.depth_width, 16u);
  EXPECT_EQ(h.depth_height, 12u);
  EXPECT_EQ(h.depth_shift, 1000.f);
  ASSERT_EQ(h.num_frames, static_cast<uint64_t>(kFrames));
  SensFrame f;
  for (int i = 0; i < kFrames; ++i) {
    EXPECT_EQ(r.next_frame(), static_cast<uint64_t>(i));
    ASSERT_TRUE(r.Next(f));
    ExpectMatrixEq(f.camera_to_world, TestPose(i), "pose " + std::to_string(i));
    EXPECT_EQ(SensPoseIsValid(f.camera_to_world), i != kInvalidFrame);
    EXPECT_EQ(f.timestamp_color, 1000000ull * i + 7);
    EXPECT_EQ(f.timestamp_depth, 1000000ull * i + 9);
    EXPECT_EQ(f.color_bytes, TestColor(i));
    const Image16 d = DecodeSensDepth(h, f.depth_bytes, "frame");
    EXPECT_EQ(d.width, kDepthW);
    EXPECT_EQ(d.height, kDepthH);
    EXPECT_EQ(d.data, TestDepth(i).data) << "frame " << i;
  }
  EXPECT_FALSE(r.Next(f));
}

TEST(SensIo, ReadsAFileFromAnIndependentPythonWriter) {
  TempDir dir;
  RunPython(dir, "write.py", kPythonWriter, dir / "py.sens");
  ExpectTestContent(dir / "py.sens");
}

TEST(SensIo, WriterOutputPassesAnIndependentReaderAndMatchesPythonBytes) {
  TempDir dir;
  WriteTestFile(dir / "gt.sens");
  ExpectTestContent(dir / "gt.sens");
  RunPython(dir, "read.py", kPythonReader, dir / "gt.sens");
  // Same zlib (the system's), same default level: the files are identical byte for byte.
  RunPython(dir, "write.py", kPythonWriter, dir / "py.sens");
  EXPECT_EQ(ReadFileBytes(dir / "gt.sens"), ReadFileBytes(dir / "py.sens"));
}

TEST(SensIo, SkippedPayloadsLeaveTheStreamInStep) {
  TempDir dir;
  WriteTestFile(dir / "a.sens");
  SensReader r(dir / "a.sens");
  SensFrame f;
  const SensPayload modes[] = {SensPayload::kNone, SensPayload::kColor, SensPayload::kDepth, SensPayload::kNone};
  for (int i = 0; i < kFrames; ++i) {
    ASSERT_TRUE(r.Next(f, modes[i]));
    ExpectMatrixEq(f.camera_to_world, TestPose(i), "pose");
    EXPECT_EQ(f.timestamp_depth, 1000000ull * i + 9);
    const bool color = modes[i] == SensPayload::kColor, depth = modes[i] == SensPayload::kDepth;
    EXPECT_EQ(f.color_bytes, color ? TestColor(i) : "");
    if (depth) EXPECT_EQ(DecodeSensDepth(r.header(), f.depth_bytes, "d").data, TestDepth(i).data);
    else EXPECT_TRUE(f.depth_bytes.empty());
  }
  EXPECT_FALSE(r.Next(f));
}

// Reads the whole file; returns the error message ("" when it read cleanly).
std::string ReadAllError(const fs::path& path, SensPayload payload) {
  try {
    SensReader r(path);
    SensFrame f;
    while (r.Next(f, payload)) {
      if (payload == SensPayload::kColorAndDepth) DecodeSensDepth(r.header(), f.depth_bytes, "depth");
    }
  } catch (const std::runtime_error& e) {
    return e.what();
  }
  return "";
}

TEST(SensIo, TruncatedFilesGiveAnErrorAtEveryCutPoint) {
  TempDir dir;
  WriteTestFile(dir / "full.sens");
  const std::string bytes = ReadFileBytes(dir / "full.sens");
  const size_t header = 4 + 8 + 15 + 4 * 64 + 8 + 16 + 4 + 8;
  ASSERT_GT(bytes.size(), header + 4 * 96u);
  const fs::path cut = dir / "cut.sens";
  // Every cut point in the header and the first frame, then every 7th byte to the end.
  for (size_t n = 0; n < bytes.size(); n += (n < header + 200 ? 1 : 7)) {
    WriteFileAtomic(cut, std::string_view(bytes).substr(0, n));
    for (SensPayload p : {SensPayload::kColorAndDepth, SensPayload::kNone}) {
      const std::string e = ReadAllError(cut, p);
      ASSERT_NE(e, "") << "cut at " << n << " of " << bytes.size();
      EXPECT_EQ(e.rfind(cut.string() + ": ", 0), 0u) << e;
      EXPECT_TRUE(e.find("truncated") != std::string::npos) << e;
    }
  }
  EXPECT_EQ(ReadAllError(dir / "full.sens", SensPayload::kColorAndDepth), "");
}

TEST(SensIo, TruncationMessagesNameThePartAndTheSizes) {
  TempDir dir;
  WriteTestFile(dir / "full.sens");
  const std::string bytes = ReadFileBytes(dir / "full.sens");
  const size_t header = 4 + 8 + 15 + 4 * 64 + 8 + 16 + 4 + 8;
  size_t frame3 = header;  // frame 3 starts after frames 0..2
  for (int i = 0; i < 3; ++i) frame3 += 96 + TestColor(i).size() + EncodeSensDepth(TestDepth(i)).size();
  const fs::path cut = dir / "x.sens";
  // 10 bytes into frame 3's colour bytes.
  WriteFileAtomic(cut, std::string_view(bytes).substr(0, frame3 + 96 + 10));
  EXPECT_EQ(ReadAllError(cut, SensPayload::kColorAndDepth),
            cut.string() + ": frame 3: colour bytes truncated (expected " + std::to_string(TestColor(3).size()) +
                " bytes, file ends after 10)");
  EXPECT_EQ(ReadAllError(cut, SensPayload::kNone), ReadAllError(cut, SensPayload::kColorAndDepth));
  // Frame 3's depth bytes one byte short.
  WriteFileAtomic(cut, std::string_view(bytes).substr(0, bytes.size() - 1));
  const size_t depth3 = EncodeSensDepth(TestDepth(3)).size();
  EXPECT_EQ(ReadAllError(cut, SensPayload::kColorAndDepth),
            cut.string() + ": frame 3: depth bytes truncated (expected " + std::to_string(depth3) +
                " bytes, file ends after " + std::to_string(depth3 - 1) + ")");
  // A header that promises more frames than the file can hold.
  std::string more = bytes;
  more[header - 8] = 100;
  WriteFileAtomic(cut, more);
  const std::string e = ReadAllError(cut, SensPayload::kNone);
  EXPECT_TRUE(e.find("x.sens: header: numFrames 100 needs at least 96 bytes per frame") != std::string::npos) << e;
}

TEST(SensIo, RejectsOtherVersionsAndCompressions) {
  TempDir dir;
  WriteTestFile(dir / "full.sens");
  const std::string bytes = ReadFileBytes(dir / "full.sens");
  const fs::path bad = dir / "bad.sens";
  std::string v = bytes;
  v[0] = 3;
  WriteFileAtomic(bad, v);
  EXPECT_EQ(ReadAllError(bad, SensPayload::kNone), bad.string() + ": header: version 3, expected 4");
  const size_t compression = 4 + 8 + 15 + 4 * 64;
  v = bytes;
  v[compression] = 1;  // png colour
  WriteFileAtomic(bad, v);
  EXPECT_EQ(ReadAllError(bad, SensPayload::kNone),
            bad.string() + ": header: colorCompression 1 (png) is not supported, expected 2 (jpeg)");
  v = bytes;
  v[compression + 4] = 0;  // raw depth
  WriteFileAtomic(bad, v);
  EXPECT_EQ(ReadAllError(bad, SensPayload::kNone),
            bad.string() + ": header: depthCompression 0 (raw_ushort) is not supported, expected 1 (zlib_ushort)");
  EXPECT_TRUE(ReadAllError(dir / "missing.sens", SensPayload::kNone).find("missing.sens: no such .sens file") !=
              std::string::npos);
  SensHeader h = TestHeader();
  h.depth_compression = 2;
  EXPECT_THROW(SensWriter(dir / "w.sens", h), std::runtime_error);
  EXPECT_EQ(testing::CountFiles(dir.path()), 2);  // full.sens, bad.sens
}

TEST(SensIo, DepthStreamsOfTheWrongSizeOrCorruptAreErrors) {
  const SensHeader h = TestHeader();
  Image16 small(kDepthW, kDepthH - 1, 1, 7), big(kDepthW, kDepthH + 1, 1, 7);
  const std::string ok = EncodeSensDepth(TestDepth(0));
  EXPECT_EQ(DecodeSensDepth(h, ok, "f").data, TestDepth(0).data);
  auto error = [&](const std::string& bytes) {
    try {
      DecodeSensDepth(h, bytes, "x.sens: frame 5");
    } catch (const std::runtime_error& e) {
      return std::string(e.what());
    }
    return std::string();
  };
  EXPECT_EQ(error(EncodeSensDepth(small)), "x.sens: frame 5: depth inflates to 352 bytes, expected 16x12 uint16 = 384 bytes");
  EXPECT_EQ(error(EncodeSensDepth(big)), "x.sens: frame 5: depth inflates to more than 16x12 uint16 = 384 bytes");
  EXPECT_EQ(error(ok.substr(0, ok.size() - 2)),
            "x.sens: frame 5: depth bytes are not a complete zlib stream (corrupt or cut short; expected 16x12 uint16 = 384 bytes)");
  std::string corrupt = ok;
  corrupt[0] = 0;
  EXPECT_NE(error(corrupt).find("not a complete zlib stream"), std::string::npos);
  EXPECT_NE(error("").find("not a complete zlib stream"), std::string::npos);
}

TEST(SensIo, WriterIsAtomic) {
  TempDir dir;
  const fs::path path = dir / "sub" / "a.sens";
  {
    SensWriter w(path, TestHeader());
    w.AddFrame(TestPose(0), 1, 2, TestColor(0), TestDepth(0));
    EXPECT_FALSE(fs::exists(path));  // only the temporary file exists until Close()
    EXPECT_EQ(testing::CountFiles(dir.path()), 1);
    EXPECT_THROW(w.AddFrame(TestPose(0), 1, 2, TestColor(0), Image16(3, 3, 1)), std::invalid_argument);
  }  // destroyed without Close(): nothing left
  EXPECT_EQ(testing::CountFiles(dir.path()), 0);
  WriteFileAtomic(path, "old");
  SensWriter w(path, TestHeader());
  w.AddFrame(TestPose(1), 1, 2, TestColor(1), TestDepth(1));
  EXPECT_EQ(ReadFileBytes(path), "old");
  w.Close();
  EXPECT_EQ(w.frames_written(), 1u);
  EXPECT_EQ(testing::CountFiles(dir.path()), 1);
  SensReader r(path);
  EXPECT_EQ(r.header().num_frames, 1u);
  SensFrame f;
  ASSERT_TRUE(r.Next(f));
  EXPECT_EQ(f.color_bytes, TestColor(1));
}

}  // namespace
}  // namespace gtforge
