#include "formats/image_check.h"

// clang-format off
#include <cstddef>
#include <cstdio>
#include <jpeglib.h>
// clang-format on

#include <zlib.h>

#include <opencv2/core/utils/logger.hpp>

#include <csetjmp>
#include <cstdlib>
#include <cstdint>
#include <cstring>
#include <mutex>

namespace gtforge {

namespace {

std::string Hex(unsigned v) {
  char b[8];
  std::snprintf(b, sizeof b, "%02X", v & 0xFFu);
  return b;
}

bool IsSof(unsigned m) { return m >= 0xC0 && m <= 0xCF && m != 0xC4 && m != 0xC8 && m != 0xCC; }

// The Orientation tag (0x0112) of IFD0 in an APP1 "Exif\0\0" payload (a TIFF header, II or MM byte
// order); 1 when absent or malformed.
int ExifOrientation(const unsigned char* p, size_t n) {
  if (n < 14 || std::memcmp(p, "Exif\0\0", 6) != 0) return 1;
  p += 6, n -= 6;
  const bool little = p[0] == 'I' && p[1] == 'I';
  if (!little && !(p[0] == 'M' && p[1] == 'M')) return 1;
  auto u16 = [&](size_t at) -> unsigned { return little ? p[at] | (p[at + 1] << 8) : (p[at] << 8) | p[at + 1]; };
  auto u32 = [&](size_t at) -> size_t { return little ? u16(at) | (static_cast<size_t>(u16(at + 2)) << 16)
                                                      : (static_cast<size_t>(u16(at)) << 16) | u16(at + 2); };
  const size_t ifd = u32(4);
  if (ifd + 2 > n) return 1;
  const unsigned entries = u16(ifd);
  for (unsigned e = 0; e < entries && ifd + 2 + 12 * (e + 1) <= n; ++e) {
    const size_t at = ifd + 2 + 12 * e;
    if (u16(at) != 0x0112) continue;
    const unsigned v = u16(at + 8);  // SHORT, count 1: the value sits in the first two bytes
    return v >= 1 && v <= 8 ? static_cast<int>(v) : 1;
  }
  return 1;
}

}  // namespace

bool LooksLikeJpeg(std::string_view b) {
  return b.size() >= 3 && static_cast<unsigned char>(b[0]) == 0xFF && static_cast<unsigned char>(b[1]) == 0xD8 &&
         static_cast<unsigned char>(b[2]) == 0xFF;
}

std::string JpegStructureProblem(std::string_view bytes, JpegInfo* info) {
  const auto* b = reinterpret_cast<const unsigned char*>(bytes.data());
  const size_t n = bytes.size();
  if (n < 2 || b[0] != 0xFF || b[1] != 0xD8) return "not a JPEG (expected it to start with FF D8)";
  bool frame = false, scan = false;
  size_t i = 2;
  while (true) {
    if (i >= n) return "truncated: ends at byte " + std::to_string(n) + " without EOI (FF D9)";
    if (b[i] != 0xFF)
      return "byte " + std::to_string(i) + ": expected a marker (FF xx), got " + Hex(b[i]) + " (corrupt segment length?)";
    const size_t marker_at = i;
    while (i < n && b[i] == 0xFF) ++i;  // fill bytes
    if (i >= n) return "truncated: ends inside a marker at byte " + std::to_string(marker_at);
    const unsigned m = b[i++];
    const std::string name = "marker FF " + Hex(m) + " at byte " + std::to_string(marker_at);
    if (m == 0xD9) {  // EOI
      if (!frame) return "EOI at byte " + std::to_string(marker_at) + " before any frame header (SOFn)";
      if (!scan) return "EOI at byte " + std::to_string(marker_at) + " before any scan (SOS)";
      return "";
    }
    if (m == 0x01 || (m >= 0xD0 && m <= 0xD7)) continue;  // TEM, RSTn: no length
    if (m == 0x00 || m == 0xD8) return name + ": not valid here";
    if (i + 2 > n) return "truncated: " + name + " has no length";
    const size_t len = (static_cast<size_t>(b[i]) << 8) | b[i + 1];
    if (len < 2) return name + ": segment length " + std::to_string(len) + " (expected >= 2)";
    if (len > n - i)
      return "truncated: " + name + " segment of " + std::to_string(len) + " bytes runs past the end (" +
             std::to_string(n - i) + " left)";
    if (IsSof(m)) {
      if (len < 8) return name + ": frame header too short";
      const int height = (b[i + 3] << 8) | b[i + 4], width = (b[i + 5] << 8) | b[i + 6], comps = b[i + 7];
      if (width == 0 || height == 0 || comps == 0)
        return name + ": frame header says " + std::to_string(width) + "x" + std::to_string(height) + " with " +
               std::to_string(comps) + " components (expected all > 0)";
      if (info) info->width = width, info->height = height, info->components = comps;
      frame = true;
    }
    if (m == 0xE1 && info && info->orientation == 1) info->orientation = ExifOrientation(b + i + 2, len - 2);
    i += len;
    if (m != 0xDA) continue;
    // SOS: entropy-coded data up to the next marker that is not a stuffed FF 00 or an RSTn.
    if (!frame) return name + ": scan before any frame header (SOFn)";
    scan = true;
    while (true) {
      const void* ff = i < n ? std::memchr(b + i, 0xFF, n - i) : nullptr;
      if (!ff) return "truncated: ends inside the scan data at byte " + std::to_string(n) + " without EOI (FF D9)";
      i = static_cast<const unsigned char*>(ff) - b;
      if (i + 1 >= n) return "truncated: ends inside the scan data at byte " + std::to_string(n) + " without EOI (FF D9)";
      const unsigned next = b[i + 1];
      if (next == 0x00 || (next >= 0xD0 && next <= 0xD7)) {
        i += 2;
      } else if (next == 0xFF) {
        ++i;  // fill byte before a marker
      } else {
        break;  // a marker: the outer loop reads it
      }
    }
  }
}

bool LooksLikePng(std::string_view b) { return b.size() >= 8 && b.compare(0, 8, "\x89PNG\r\n\x1a\n") == 0; }

std::string PngStructureProblem(std::string_view bytes) {
  if (!LooksLikePng(bytes)) return "not a PNG (no PNG signature)";
  const auto* b = reinterpret_cast<const unsigned char*>(bytes.data());
  const size_t n = bytes.size();
  size_t i = 8;
  bool idat = false;
  for (int chunk = 0;; ++chunk) {
    if (n - i < 12) return "truncated: ends at byte " + std::to_string(n) + " without IEND";
    const uint32_t len = (uint32_t(b[i]) << 24) | (uint32_t(b[i + 1]) << 16) | (uint32_t(b[i + 2]) << 8) | b[i + 3];
    const std::string type(reinterpret_cast<const char*>(b + i + 4), 4);
    const std::string name = "chunk " + std::to_string(chunk) + " (\"" + type + "\" at byte " + std::to_string(i) + ")";
    for (char c : type)
      if (!((c >= 'A' && c <= 'Z') || (c >= 'a' && c <= 'z'))) return name + ": not a chunk type (corrupt length?)";
    if (len > 0x7FFFFFFFu || len > n - i - 12)
      return "truncated: " + name + " of " + std::to_string(len) + " bytes runs past the end";
    if (chunk == 0 && (type != "IHDR" || len != 13)) return "the first chunk is not a 13-byte IHDR";
    const uint32_t stored = (uint32_t(b[i + 8 + len]) << 24) | (uint32_t(b[i + 9 + len]) << 16) |
                            (uint32_t(b[i + 10 + len]) << 8) | b[i + 11 + len];
    const uint32_t crc = static_cast<uint32_t>(crc32(0L, b + i + 4, len + 4));
    if (crc != stored) return name + ": CRC mismatch (corrupt data)";
    if (type == "IDAT") idat = true;
    i += 12 + static_cast<size_t>(len);
    if (type == "IEND") return idat ? "" : "no IDAT chunk (no image data)";
  }
}

namespace {

struct ErrorManager {
  jpeg_error_mgr base;
  std::jmp_buf jump;
  char message[JMSG_LENGTH_MAX];
};

[[noreturn]] void OnError(j_common_ptr cinfo) {
  auto* err = reinterpret_cast<ErrorManager*>(cinfo->err);
  (*cinfo->err->format_message)(cinfo, err->message);
  std::longjmp(err->jump, 1);
}

// libjpeg's warnings (level -1: "Corrupt JPEG data ...", "Premature end of JPEG file") are errors
// here; trace messages (level >= 0) are ignored.
void OnMessage(j_common_ptr cinfo, int level) {
  if (level < 0) OnError(cinfo);
}

}  // namespace

std::string JpegDecodeProblem(std::string_view bytes) {
  jpeg_decompress_struct cinfo;
  ErrorManager err;
  err.message[0] = '\0';
  cinfo.err = jpeg_std_error(&err.base);
  err.base.error_exit = OnError;
  err.base.emit_message = OnMessage;
  if (setjmp(err.jump)) {
    jpeg_destroy_decompress(&cinfo);
    return std::string("libjpeg: ") + err.message;
  }
  jpeg_create_decompress(&cinfo);
  jpeg_mem_src(&cinfo, reinterpret_cast<const unsigned char*>(bytes.data()), static_cast<unsigned long>(bytes.size()));
  jpeg_read_header(&cinfo, TRUE);
  jpeg_start_decompress(&cinfo);
  // The row buffer belongs to libjpeg's pool (freed by jpeg_destroy_decompress, also after a longjmp).
  JSAMPARRAY rows = (*cinfo.mem->alloc_sarray)(reinterpret_cast<j_common_ptr>(&cinfo), JPOOL_IMAGE,
                                               cinfo.output_width * static_cast<JDIMENSION>(cinfo.output_components), 1);
  while (cinfo.output_scanline < cinfo.output_height) jpeg_read_scanlines(&cinfo, rows, 1);
  jpeg_finish_decompress(&cinfo);
  jpeg_destroy_decompress(&cinfo);
  return "";
}

void QuietOpenCvLogging() {
  static std::once_flag once;
  std::call_once(once, [] {
    // OpenCV logs backend failures at ERROR level ("[ERROR:0@0.04] ... VIDEOIO(GSTREAMER): raised
    // OpenCV exception: ..."): gtforge reports its own one-line error instead.
    cv::utils::logging::setLogLevel(cv::utils::logging::LOG_LEVEL_SILENT);
    // FFmpeg's own lines ("[mov,mp4,...] moov atom not found"): OpenCV reads this when its FFmpeg
    // backend starts (-8 = AV_LOG_QUIET). A value the user set is kept.
    setenv("OPENCV_FFMPEG_LOGLEVEL", "-8", /*overwrite=*/0);
  });
}

}  // namespace gtforge
