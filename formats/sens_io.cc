#include "formats/sens_io.h"

#include <zlib.h>

#include <cmath>
#include <cstring>
#include <limits>
#include <sstream>
#include <stdexcept>
#include <utility>

#include "formats/atomic_file.h"
#include "formats/image_check.h"

namespace gtforge {

namespace fs = std::filesystem;

static_assert(__BYTE_ORDER__ == __ORDER_LITTLE_ENDIAN__, ".sens I/O copies little-endian fields as they are");

namespace {

constexpr uint64_t kFrameFixedBytes = 16 * 4 + 4 * 8;  // pose + two timestamps + two sizes
constexpr float kSensMinDepthShift = 1e-3f, kSensMaxDepthShift = 1e6f;

std::string Num(double v) {
  std::ostringstream os;
  os << v;
  return os.str();
}

std::string ColorCompressionName(int32_t c) {
  switch (c) {
    case -1: return "unknown";
    case 0: return "raw";
    case 1: return "png";
    case 2: return "jpeg";
    default: return "not a ScanNet type";
  }
}

std::string DepthCompressionName(int32_t c) {
  switch (c) {
    case -1: return "unknown";
    case 0: return "raw_ushort";
    case 1: return "zlib_ushort";
    case 2: return "occi_ushort";
    default: return "not a ScanNet type";
  }
}

// The header checks shared by the reader and the writer; throws "<file>: header: ...".
void CheckHeader(const fs::path& path, const SensHeader& h) {
  auto fail = [&](const std::string& what) { throw std::runtime_error(path.string() + ": header: " + what); };
  if (h.color_compression != kSensColorJpeg)
    fail("colorCompression " + std::to_string(h.color_compression) + " (" + ColorCompressionName(h.color_compression) +
         ") is not supported, expected 2 (jpeg)");
  if (h.depth_compression != kSensDepthZlibUshort)
    fail("depthCompression " + std::to_string(h.depth_compression) + " (" + DepthCompressionName(h.depth_compression) +
         ") is not supported, expected 1 (zlib_ushort)");
  if (h.color_width == 0 || h.color_height == 0)
    fail("colour size " + std::to_string(h.color_width) + "x" + std::to_string(h.color_height) + ", expected both > 0");
  if (h.depth_width == 0 || h.depth_height == 0)
    fail("depth size " + std::to_string(h.depth_width) + "x" + std::to_string(h.depth_height) + ", expected both > 0");
  // Sizes beyond any sensor would overflow width * height * 2 (and Image16's int sides).
  const std::string side = " (expected 1.." + std::to_string(kSensMaxSide) + ")";
  if (h.color_width > kSensMaxSide || h.color_height > kSensMaxSide)
    fail("colour size " + std::to_string(h.color_width) + "x" + std::to_string(h.color_height) + side);
  if (h.depth_width > kSensMaxSide || h.depth_height > kSensMaxSide)
    fail("depth size " + std::to_string(h.depth_width) + "x" + std::to_string(h.depth_height) + side);
  if (!std::isfinite(h.depth_shift) || !(h.depth_shift >= kSensMinDepthShift && h.depth_shift <= kSensMaxDepthShift))
    fail("depthShift " + Num(h.depth_shift) + ", expected a finite number in [" + Num(kSensMinDepthShift) + ", " +
         Num(kSensMaxDepthShift) + "] (ScanNet: 1000, depth units per metre)");
  const std::pair<const char*, const SensMatrix*> matrices[] = {{"intrinsic_color", &h.intrinsic_color},
                                                                {"extrinsic_color", &h.extrinsic_color},
                                                                {"intrinsic_depth", &h.intrinsic_depth},
                                                                {"extrinsic_depth", &h.extrinsic_depth}};
  for (const auto& [name, m] : matrices) {
    for (int k = 0; k < 16; ++k)
      if (!std::isfinite((*m)[k]))
        fail(std::string(name) + "[" + std::to_string(k / 4) + "][" + std::to_string(k % 4) + "] is " + Num((*m)[k]) +
             ", expected a finite number");
  }
  // The colour K becomes intrinsic.txt, which multi-view detectors project with; the depth K is
  // only passed through to index.json, so it is only required to be finite.
  if (!(h.intrinsic_color[0] > 0) || !(h.intrinsic_color[5] > 0))
    fail("intrinsic_color: fx " + Num(h.intrinsic_color[0]) + ", fy " + Num(h.intrinsic_color[5]) +
         ", expected both > 0");
}

}  // namespace

SensMatrix SensIdentity() { return {1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1}; }

bool SensPoseIsValid(const SensMatrix& m) {
  for (float v : m)
    if (!std::isfinite(v)) return false;
  return true;
}

// ---------------------------------------------------------------------------------------------
// Reader

SensReader::SensReader(const fs::path& path) : path_(path) {
  std::error_code ec;
  if (!fs::is_regular_file(path, ec)) throw std::runtime_error(path.string() + ": no such .sens file");
  size_ = fs::file_size(path, ec);
  if (ec) throw std::runtime_error(path.string() + ": cannot read its size: " + ec.message());
  in_.open(path, std::ios::binary);
  if (!in_) throw std::runtime_error(path.string() + ": cannot open for reading");

  uint32_t version = 0;
  Read(&version, 4, "header: version");
  if (version != kSensVersion)
    throw std::runtime_error(path.string() + ": header: version " + std::to_string(version) + ", expected 4");
  uint64_t name_bytes = 0;
  Read(&name_bytes, 8, "header: sensor name length");
  if (name_bytes > size_ - pos_) Truncated("header: sensor name", name_bytes);
  header_.sensor_name.resize(name_bytes);
  Read(header_.sensor_name.data(), name_bytes, "header: sensor name");
  Read(header_.intrinsic_color.data(), 64, "header: intrinsic_color");
  Read(header_.extrinsic_color.data(), 64, "header: extrinsic_color");
  Read(header_.intrinsic_depth.data(), 64, "header: intrinsic_depth");
  Read(header_.extrinsic_depth.data(), 64, "header: extrinsic_depth");
  Read(&header_.color_compression, 4, "header: colorCompression");
  Read(&header_.depth_compression, 4, "header: depthCompression");
  Read(&header_.color_width, 4, "header: colorWidth");
  Read(&header_.color_height, 4, "header: colorHeight");
  Read(&header_.depth_width, 4, "header: depthWidth");
  Read(&header_.depth_height, 4, "header: depthHeight");
  Read(&header_.depth_shift, 4, "header: depthShift");
  Read(&header_.num_frames, 8, "header: numFrames");
  CheckHeader(path_, header_);
  const uint64_t left = size_ - pos_;
  if (header_.num_frames > left / kFrameFixedBytes)
    throw std::runtime_error(path_.string() + ": header: numFrames " + std::to_string(header_.num_frames) +
                             " needs at least " + std::to_string(kFrameFixedBytes) + " bytes per frame, the file has " +
                             std::to_string(left) + " bytes after the header (truncated?)");
}

void SensReader::Truncated(const std::string& what, uint64_t expected) const {
  throw std::runtime_error(path_.string() + ": " + what + " truncated (expected " + std::to_string(expected) +
                           " bytes, file ends after " + std::to_string(size_ - pos_) + ")");
}

void SensReader::Read(void* out, uint64_t bytes, const std::string& what) {
  if (bytes > size_ - pos_) Truncated(what, bytes);
  if (bytes == 0) return;
  in_.read(static_cast<char*>(out), static_cast<std::streamsize>(bytes));
  if (static_cast<uint64_t>(in_.gcount()) != bytes)
    throw std::runtime_error(path_.string() + ": " + what + ": read failed (the file changed while reading?)");
  pos_ += bytes;
}

void SensReader::Skip(uint64_t bytes, const std::string& what) {
  if (bytes > size_ - pos_) Truncated(what, bytes);
  if (bytes == 0) return;
  in_.seekg(static_cast<std::streamoff>(bytes), std::ios::cur);
  if (!in_) throw std::runtime_error(path_.string() + ": " + what + ": seek failed");
  pos_ += bytes;
}

bool SensReader::Next(SensFrame& frame, SensPayload payload) {
  if (next_frame_ >= header_.num_frames) {
    trailing_bytes_ = size_ - pos_;
    return false;
  }
  const std::string at = "frame " + std::to_string(next_frame_) + ": ";
  SensFrame f;
  Read(f.camera_to_world.data(), 64, at + "camera_to_world");
  Read(&f.timestamp_color, 8, at + "timeStampColor");
  Read(&f.timestamp_depth, 8, at + "timeStampDepth");
  uint64_t color_bytes = 0, depth_bytes = 0;
  Read(&color_bytes, 8, at + "colorSizeBytes");
  Read(&depth_bytes, 8, at + "depthSizeBytes");
  if (payload == SensPayload::kColor || payload == SensPayload::kColorAndDepth) {
    if (color_bytes > size_ - pos_) Truncated(at + "colour bytes", color_bytes);
    f.color_bytes.resize(color_bytes);
    Read(f.color_bytes.data(), color_bytes, at + "colour bytes");
  } else {
    Skip(color_bytes, at + "colour bytes");
  }
  if (payload == SensPayload::kDepth || payload == SensPayload::kColorAndDepth) {
    if (depth_bytes > size_ - pos_) Truncated(at + "depth bytes", depth_bytes);
    f.depth_bytes.resize(depth_bytes);
    Read(f.depth_bytes.data(), depth_bytes, at + "depth bytes");
  } else {
    Skip(depth_bytes, at + "depth bytes");
  }
  frame = std::move(f);
  ++next_frame_;
  return true;
}

// ---------------------------------------------------------------------------------------------
// Colour

void CheckSensColorJpeg(const SensHeader& header, std::string_view color_bytes, bool full_decode,
                        const std::string& what) {
  if (!LooksLikeJpeg(color_bytes))
    throw std::runtime_error(what + ": colour bytes are not a JPEG (expected them to start with FF D8 FF)");
  JpegInfo info;
  const std::string problem = JpegStructureProblem(color_bytes, &info);
  if (!problem.empty()) throw std::runtime_error(what + ": colour JPEG is corrupt: " + problem);
  if (static_cast<uint32_t>(info.width) != header.color_width || static_cast<uint32_t>(info.height) != header.color_height)
    throw std::runtime_error(what + ": colour JPEG is " + std::to_string(info.width) + "x" + std::to_string(info.height) +
                             ", the header says " + std::to_string(header.color_width) + "x" +
                             std::to_string(header.color_height));
  if (full_decode) {
    const std::string decode = JpegDecodeProblem(color_bytes);
    if (!decode.empty()) throw std::runtime_error(what + ": colour JPEG does not decode cleanly: " + decode);
  }
}

// ---------------------------------------------------------------------------------------------
// Depth

Image16 DecodeSensDepth(const SensHeader& header, std::string_view depth_bytes, const std::string& what) {
  // Sizes checked before allocating: each side at most kSensMaxSide, and no more bytes than zlib
  // can inflate from these (deflate's best ratio is 1032:1).
  constexpr uint64_t kMaxInflateRatio = 1032;
  const uint64_t w = header.depth_width, h = header.depth_height;
  if (w == 0 || h == 0 || w > kSensMaxSide || h > kSensMaxSide)
    throw std::runtime_error(what + ": depth size " + std::to_string(w) + "x" + std::to_string(h) +
                             " (expected 1.." + std::to_string(kSensMaxSide) + ")");
  const uint64_t expected = w * h * 2;
  const std::string size_text = std::to_string(w) + "x" + std::to_string(h) + " uint16 = " + std::to_string(expected) + " bytes";
  if (expected / kMaxInflateRatio > depth_bytes.size())
    throw std::runtime_error(what + ": depth: " + std::to_string(depth_bytes.size()) +
                             " compressed bytes cannot inflate to " + size_text + " (header depthWidth x depthHeight too large?)");
  Image16 depth(static_cast<int>(w), static_cast<int>(h), 1);
  z_stream z{};
  if (inflateInit(&z) != Z_OK) throw std::runtime_error(what + ": depth: zlib inflateInit failed");
  z.next_in = reinterpret_cast<Bytef*>(const_cast<char*>(depth_bytes.data()));
  z.avail_in = static_cast<uInt>(depth_bytes.size());
  z.next_out = reinterpret_cast<Bytef*>(depth.data.data());
  z.avail_out = static_cast<uInt>(expected);
  int rc = inflate(&z, Z_FINISH);
  bool longer = false;
  if (rc != Z_STREAM_END && z.avail_out == 0) {  // full: is there more output, or is the stream cut?
    Bytef extra = 0;
    z.next_out = &extra;
    z.avail_out = 1;
    rc = inflate(&z, Z_FINISH);
    longer = z.avail_out == 0;
  }
  const uint64_t produced = z.total_out;
  inflateEnd(&z);
  if (longer) throw std::runtime_error(what + ": depth inflates to more than " + size_text);
  if (rc == Z_STREAM_END && produced != expected)
    throw std::runtime_error(what + ": depth inflates to " + std::to_string(produced) + " bytes, expected " + size_text);
  if (rc != Z_STREAM_END)
    throw std::runtime_error(what + ": depth bytes are not a complete zlib stream (corrupt or cut short; expected " +
                             size_text + ")");
  return depth;
}

std::string EncodeSensDepth(const Image16& depth, int level) {
  if (depth.channels != 1 || depth.data.size() != static_cast<size_t>(depth.width) * depth.height)
    throw std::invalid_argument("EncodeSensDepth: expected a single-channel image");
  const uLong raw = static_cast<uLong>(depth.data.size() * 2);
  std::string out(compressBound(raw), '\0');
  uLongf got = static_cast<uLongf>(out.size());
  const int rc = compress2(reinterpret_cast<Bytef*>(out.data()), &got,
                           reinterpret_cast<const Bytef*>(depth.data.data()), raw, level);
  if (rc != Z_OK) throw std::runtime_error("zlib compress2 failed with code " + std::to_string(rc));
  out.resize(got);
  return out;
}

// ---------------------------------------------------------------------------------------------
// Writer

SensWriter::SensWriter(const fs::path& path, const SensHeader& header) : path_(path), header_(header) {
  CheckHeader(path, header);
  if (path.has_parent_path()) fs::create_directories(path.parent_path());
  temp_ = TempPathBeside(path);
  out_.open(temp_, std::ios::binary | std::ios::trunc);
  if (!out_) throw std::runtime_error(path.string() + ": cannot create " + temp_.string());
  try {
    WriteHeader();
  } catch (...) {  // the destructor does not run for a constructor that throws
    out_.close();
    std::error_code ec;
    fs::remove(temp_, ec);
    throw;
  }
}

void SensWriter::WriteHeader() {
  const SensHeader& header = header_;
  const uint32_t version = kSensVersion;
  const uint64_t name_bytes = header.sensor_name.size();
  Write(&version, 4);
  Write(&name_bytes, 8);
  Write(header.sensor_name.data(), name_bytes);
  for (const SensMatrix* m : {&header.intrinsic_color, &header.extrinsic_color, &header.intrinsic_depth,
                              &header.extrinsic_depth})
    Write(m->data(), 64);
  Write(&header.color_compression, 4);
  Write(&header.depth_compression, 4);
  Write(&header.color_width, 4);
  Write(&header.color_height, 4);
  Write(&header.depth_width, 4);
  Write(&header.depth_height, 4);
  Write(&header.depth_shift, 4);
  num_frames_offset_ = 4 + 8 + name_bytes + 4 * 64 + 2 * 4 + 4 * 4 + 4;
  const uint64_t zero = 0;
  Write(&zero, 8);
}

SensWriter::~SensWriter() {
  if (closed_) return;
  out_.close();
  std::error_code ec;
  fs::remove(temp_, ec);
}

void SensWriter::Write(const void* data, size_t bytes) {
  out_.write(static_cast<const char*>(data), static_cast<std::streamsize>(bytes));
  if (!out_) throw std::runtime_error(path_.string() + ": write failed (disk full?)");
}

void SensWriter::AddEncodedFrame(const SensFrame& frame) {
  if (closed_) throw std::logic_error(path_.string() + ": SensWriter used after Close()");
  Write(frame.camera_to_world.data(), 64);
  Write(&frame.timestamp_color, 8);
  Write(&frame.timestamp_depth, 8);
  const uint64_t color_bytes = frame.color_bytes.size(), depth_bytes = frame.depth_bytes.size();
  Write(&color_bytes, 8);
  Write(&depth_bytes, 8);
  Write(frame.color_bytes.data(), color_bytes);
  Write(frame.depth_bytes.data(), depth_bytes);
  ++frames_;
}

void SensWriter::AddFrame(const SensMatrix& camera_to_world, uint64_t timestamp_color, uint64_t timestamp_depth,
                          std::string_view jpeg_bytes, const Image16& depth) {
  if (depth.channels != 1 || depth.width != static_cast<int>(header_.depth_width) ||
      depth.height != static_cast<int>(header_.depth_height))
    throw std::invalid_argument(path_.string() + ": frame " + std::to_string(frames_) + ": depth image is " +
                                std::to_string(depth.width) + "x" + std::to_string(depth.height) + "x" +
                                std::to_string(depth.channels) + ", the header says " +
                                std::to_string(header_.depth_width) + "x" + std::to_string(header_.depth_height) + "x1");
  SensFrame f;
  f.camera_to_world = camera_to_world;
  f.timestamp_color = timestamp_color;
  f.timestamp_depth = timestamp_depth;
  f.color_bytes.assign(jpeg_bytes.data(), jpeg_bytes.size());
  f.depth_bytes = EncodeSensDepth(depth);
  AddEncodedFrame(f);
}

void SensWriter::Close() {
  if (closed_) return;
  out_.seekp(static_cast<std::streamoff>(num_frames_offset_));
  Write(&frames_, 8);
  out_.close();
  if (!out_) throw std::runtime_error(path_.string() + ": write failed on close");
  std::error_code ec;
  fs::rename(temp_, path_, ec);
  if (ec) throw std::runtime_error(path_.string() + ": cannot rename " + temp_.string() + " into place: " + ec.message());
  closed_ = true;
}

}  // namespace gtforge
