// ScanNet `.sens` v4 RGB-D streams (DESIGN.md §3.3; the layout of ScanNet's SensorData.h /
// SensorData.py), little endian:
//   header: uint32 version (4), uint64 n + n bytes sensor name, float32[16] intrinsic_color,
//           extrinsic_color, intrinsic_depth, extrinsic_depth (4x4 row-major each),
//           int32 colorCompression (2 = jpeg), int32 depthCompression (1 = zlib_ushort),
//           uint32 colorWidth, colorHeight, depthWidth, depthHeight, float32 depthShift,
//           uint64 numFrames
//   frame:  float32[16] camera_to_world (row-major), uint64 timeStampColor, timeStampDepth,
//           colorSizeBytes, depthSizeBytes, the colour bytes (a JPEG), the depth bytes (zlib of
//           depthWidth*depthHeight little-endian uint16, row-major, in depthShift units).
// Only jpeg colour and zlib_ushort depth are supported (every ScanNet V2 file uses them).
//
// SensReader streams: it holds the header and one frame at a time, never the whole file, and
// seeks over the payloads a caller does not ask for. SensWriter appends frames to a temporary
// file beside the target and renames it into place on Close(), so a killed or failed write never
// leaves a truncated `.sens` under the final name.
//
// Every error is a std::runtime_error whose message starts with the file name and says what was
// expected, e.g. `x.sens: frame 17: colour bytes truncated (expected 123456, file ends after 100)`,
// `x.sens: header: version 3, expected 4`.
#pragma once

#include <array>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <string>
#include <string_view>

#include "libdata/image.h"

namespace gtforge {

using SensMatrix = std::array<float, 16>;  // 4x4, row-major: element (r, c) at [4 * r + c]

constexpr uint32_t kSensVersion = 4;
constexpr int32_t kSensColorJpeg = 2;        // COMPRESSION_TYPE_COLOR: -1 unknown, 0 raw, 1 png, 2 jpeg
constexpr int32_t kSensDepthZlibUshort = 1;
// The largest image side a header may give (ScanNet: 1296x968 colour, 640x480 depth); larger
// sides are corrupt headers and would overflow width * height * 2.
constexpr uint32_t kSensMaxSide = 16384;  // COMPRESSION_TYPE_DEPTH: -1 unknown, 0 raw_ushort, 1 zlib_ushort, 2 occi_ushort

SensMatrix SensIdentity();

struct SensHeader {
  std::string sensor_name;
  SensMatrix intrinsic_color = SensIdentity();  // colour camera K in the top-left 3x3
  SensMatrix extrinsic_color = SensIdentity();
  SensMatrix intrinsic_depth = SensIdentity();
  SensMatrix extrinsic_depth = SensIdentity();
  int32_t color_compression = kSensColorJpeg;
  int32_t depth_compression = kSensDepthZlibUshort;
  uint32_t color_width = 0, color_height = 0;
  uint32_t depth_width = 0, depth_height = 0;
  float depth_shift = 1000.f;  // depth value / depth_shift = metres
  uint64_t num_frames = 0;     // reader: as stored; writer: ignored (Close() writes the count)
};

struct SensFrame {
  SensMatrix camera_to_world = SensIdentity();  // world_from_cam; invalid poses hold -inf (m(0,0))
  uint64_t timestamp_color = 0, timestamp_depth = 0;
  std::string color_bytes;  // exactly as stored: a JPEG file's bytes
  std::string depth_bytes;  // exactly as stored: zlib-compressed uint16 (DecodeSensDepth)
};

// True when all 16 entries are finite (ScanNet marks frames without tracking with -inf / NaN).
bool SensPoseIsValid(const SensMatrix& camera_to_world);

// What SensReader::Next reads of a frame's payload; the rest is skipped with a seek.
enum class SensPayload { kNone, kColor, kDepth, kColorAndDepth };

class SensReader {
 public:
  // Opens `path` and reads the header. Throws on a missing file, version != 4, an unsupported
  // compression type, an image side of 0 or above kSensMaxSide, a depthShift that is not a finite
  // number in [0.001, 1e6], a non-finite intrinsic / extrinsic entry or a colour fx, fy <= 0, or a header
  // that the file is too short to hold (including numFrames frames of at least their fixed 96 bytes).
  explicit SensReader(const std::filesystem::path& path);

  const SensHeader& header() const { return header_; }
  const std::filesystem::path& path() const { return path_; }
  // Index of the frame the next call to Next() reads (= frames read so far).
  uint64_t next_frame() const { return next_frame_; }

  // Reads frame next_frame() into `frame`; false (frame untouched) after the last one. Payload
  // parts not asked for are left empty and skipped. Throws, naming the frame, when a part runs
  // past the end of the file (checked for skipped parts too) or cannot be read.
  bool Next(SensFrame& frame, SensPayload payload = SensPayload::kColorAndDepth);
  // After Next() returned false: the bytes after the last frame (0 for a well-formed file;
  // more means garbage or frames that numFrames does not count, which callers should report).
  uint64_t trailing_bytes() const { return trailing_bytes_; }

 private:
  void Read(void* out, uint64_t bytes, const std::string& what);
  void Skip(uint64_t bytes, const std::string& what);
  [[noreturn]] void Truncated(const std::string& what, uint64_t expected) const;

  std::filesystem::path path_;
  std::ifstream in_;
  uint64_t size_ = 0, pos_ = 0, next_frame_ = 0, trailing_bytes_ = 0;
  SensHeader header_;
};

// Checks one frame's colour bytes: a JPEG whose marker structure is complete through EOI and whose
// frame header is colorWidth x colorHeight; with `full_decode`, also a complete libjpeg decode
// without warnings (formats/image_check.h). Throws "<what>: colour bytes ..." otherwise.
void CheckSensColorJpeg(const SensHeader& header, std::string_view color_bytes, bool full_decode,
                        const std::string& what);

// depth_bytes (one frame's zlib stream) -> a depth_width x depth_height single-channel image.
// Throws "<what>: depth ..." when the stream is corrupt or does not inflate to exactly
// depth_width * depth_height * 2 bytes. `what` names the frame, e.g. "x.sens: frame 17".
Image16 DecodeSensDepth(const SensHeader& header, std::string_view depth_bytes, const std::string& what);

// A depth image -> the zlib stream stored in a frame (little-endian uint16), at zlib `level`
// (-1 = zlib's default, 6; 0..9).
std::string EncodeSensDepth(const Image16& depth, int level = -1);

class SensWriter {
 public:
  // Creates a temporary file beside `path` (creating missing folders) and writes `header`
  // (its num_frames is ignored). Throws when the header is not jpeg / zlib_ushort or has a zero
  // image size. An existing file at `path` is replaced by Close(): callers check --overwrite.
  SensWriter(const std::filesystem::path& path, const SensHeader& header);
  ~SensWriter();  // without a successful Close(): removes the temporary file
  SensWriter(const SensWriter&) = delete;
  SensWriter& operator=(const SensWriter&) = delete;

  // Appends a frame whose colour bytes (a JPEG) and depth bytes (zlib, e.g. EncodeSensDepth) are
  // already encoded; written as given.
  void AddEncodedFrame(const SensFrame& frame);
  // Appends a frame: colour bytes as given (a JPEG), depth compressed with EncodeSensDepth.
  // The depth image must be depth_width x depth_height with one channel.
  void AddFrame(const SensMatrix& camera_to_world, uint64_t timestamp_color, uint64_t timestamp_depth,
                std::string_view jpeg_bytes, const Image16& depth);

  uint64_t frames_written() const { return frames_; }
  // Writes numFrames into the header, flushes, and renames the file onto `path`.
  void Close();

 private:
  void Write(const void* data, size_t bytes);
  void WriteHeader();

  std::filesystem::path path_, temp_;
  std::ofstream out_;
  SensHeader header_;
  uint64_t frames_ = 0, num_frames_offset_ = 0;
  bool closed_ = false;
};

}  // namespace gtforge
