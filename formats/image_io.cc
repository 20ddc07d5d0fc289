#include "formats/image_io.h"

#include <Iex.h>
#include <ImfChannelList.h>
#include <ImfFrameBuffer.h>
#include <ImfHeader.h>
#include <ImfIO.h>
#include <ImfInputFile.h>
#include <ImfOutputFile.h>
#include <zlib.h>

#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstring>
#include <opencv2/core.hpp>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>
#include <stdexcept>
#include <string>
#include <vector>

#include "formats/atomic_file.h"
#include "formats/image_check.h"

namespace gtforge {

namespace fs = std::filesystem;

namespace {

[[noreturn]] void Fail(const fs::path& path, const std::string& why) {
  throw std::runtime_error(path.string() + ": " + why);
}

void CheckShape(const fs::path& path, int width, int height, int channels, size_t size) {
  if (width <= 0 || height <= 0) Fail(path, "cannot write an empty image");
  if (size != static_cast<size_t>(width) * height * channels) {
    Fail(path, "image buffer holds " + std::to_string(size) + " values, expected " +
                   std::to_string(static_cast<size_t>(width) * height * channels));
  }
}

// A greyscale PNG (colour type 0, no interlace) of `h` scanlines, each led by its filter byte,
// zlib-compressed at `level` with `strategy` into one IDAT chunk.
std::string GreyPngFile(const fs::path& path, size_t w, size_t h, int bit_depth, const std::vector<uint8_t>& rows,
                        int level, int strategy = Z_DEFAULT_STRATEGY) {
  if (level < 0 || level > 9) Fail(path, "PNG compression level " + std::to_string(level) + ", expected 0..9");
  z_stream z{};
  if (deflateInit2(&z, level, Z_DEFLATED, MAX_WBITS, 8, strategy) != Z_OK) Fail(path, "zlib deflateInit failed");
  std::string idat(deflateBound(&z, static_cast<uLong>(rows.size())), '\0');
  z.next_in = const_cast<Bytef*>(rows.data());
  z.avail_in = static_cast<uInt>(rows.size());
  z.next_out = reinterpret_cast<Bytef*>(idat.data());
  z.avail_out = static_cast<uInt>(idat.size());
  const int rc = deflate(&z, Z_FINISH);
  idat.resize(z.total_out);
  deflateEnd(&z);
  if (rc != Z_STREAM_END) Fail(path, "zlib deflate failed (" + std::to_string(rc) + ")");

  std::string out = "\x89PNG\r\n\x1a\n";
  auto be32 = [](std::string& s, uint32_t v) {
    for (int shift = 24; shift >= 0; shift -= 8) s += static_cast<char>((v >> shift) & 0xFF);
  };
  auto chunk = [&](const char* type, const std::string& data) {
    be32(out, static_cast<uint32_t>(data.size()));
    const size_t start = out.size();
    out += type;
    out += data;
    be32(out, static_cast<uint32_t>(crc32(0, reinterpret_cast<const Bytef*>(out.data() + start), out.size() - start)));
  };
  std::string ihdr;
  be32(ihdr, static_cast<uint32_t>(w));
  be32(ihdr, static_cast<uint32_t>(h));
  ihdr += static_cast<char>(bit_depth);
  ihdr += std::string("\x00\x00\x00\x00", 4);  // grey, deflate, filter method 0, no interlace
  chunk("IHDR", ihdr);
  chunk("IDAT", idat);
  chunk("IEND", "");
  return out;
}

// A 16-bit greyscale PNG, written here rather than through OpenCV: libpng's adaptive filter
// search costs more than the compression at low zlib levels (640x480: ~2x faster at level 1).
// Every row uses filter type 2 (Up; the row above the first counts as zeros), which suits depth
// maps.
std::string Png16Bytes(const fs::path& path, const Image16& image, int level) {
  const size_t w = static_cast<size_t>(image.width), h = static_cast<size_t>(image.height), stride = 1 + 2 * w;
  std::vector<uint8_t> rows(stride * h);
  for (size_t y = 0; y < h; ++y) {
    uint8_t* r = &rows[y * stride];
    r[0] = 2;
    const uint16_t* cur = &image.data[y * w];
    const uint16_t* up = y > 0 ? cur - w : nullptr;
    for (size_t x = 0; x < w; ++x) {
      const uint16_t v = cur[x], u = up ? up[x] : 0;  // big-endian bytes, filtered bytewise
      r[1 + 2 * x] = static_cast<uint8_t>((v >> 8) - (u >> 8));
      r[2 + 2 * x] = static_cast<uint8_t>((v & 0xFF) - (u & 0xFF));
    }
  }
  return GreyPngFile(path, w, h, 16, rows, level);
}

// An 8-bit 0/255 greyscale PNG of a 0/1 mask, written here for the same reason (a frame has two
// per object): filter Up on every row, so rows equal to the one above are all zeros, and zlib's
// run-length strategy (as OpenCV's PNG default).
std::string MaskPngBytes(const fs::path& path, const Image8& mask01, int level) {
  const size_t w = static_cast<size_t>(mask01.width), h = static_cast<size_t>(mask01.height), stride = 1 + w;
  std::vector<uint8_t> rows(stride * h);
  for (size_t y = 0; y < h; ++y) {
    uint8_t* r = &rows[y * stride];
    r[0] = 2;
    const uint8_t* cur = &mask01.data[y * w];
    const uint8_t* up = y > 0 ? cur - w : nullptr;
    for (size_t x = 0; x < w; ++x) {
      const uint8_t v = cur[x] ? 255 : 0, u = up && up[x] ? 255 : 0;
      r[1 + x] = static_cast<uint8_t>(v - u);
    }
  }
  return GreyPngFile(path, w, h, 8, rows, level, Z_RLE);  // runs of zeros: RLE is fast and as small
}

// An OpenCV header over `image`'s data converted to BGR(A) order (copied when converted).
cv::Mat ToBgr(const fs::path& path, const Image8& image, bool allow_alpha) {
  CheckShape(path, image.width, image.height, image.channels, image.data.size());
  const int c = image.channels;
  if (c != 1 && c != 3 && !(allow_alpha && c == 4)) {
    Fail(path, "cannot write " + std::to_string(c) + "-channel 8-bit image (1 or 3" +
                   std::string(allow_alpha ? " or 4" : "") + " channels)");
  }
  cv::Mat m(image.height, image.width, CV_8UC(c), const_cast<uint8_t*>(image.data.data()));
  cv::Mat bgr;
  if (c == 3) cv::cvtColor(m, bgr, cv::COLOR_RGB2BGR);
  else if (c == 4) cv::cvtColor(m, bgr, cv::COLOR_RGBA2BGRA);
  else bgr = m;
  return bgr;
}

// The encoded file's bytes; `path` names the image in messages.
std::string EncodeBytes(const fs::path& path, const char* ext, const cv::Mat& m, const std::vector<int>& params) {
  std::vector<uchar> buf;
  bool ok = false;
  try {
    ok = cv::imencode(ext, m, buf, params);
  } catch (const cv::Exception& e) {
    Fail(path, "encoding failed: " + e.err + " (OpenCV " + e.func + ")");  // e.what() spans lines
  }
  if (!ok) Fail(path, "encoding failed");
  return std::string(reinterpret_cast<const char*>(buf.data()), buf.size());
}

cv::Mat Decode(const fs::path& path) {
  if (!fs::exists(path)) Fail(path, "file not found");
  const std::string bytes = ReadFileBytes(path);
  // Checked before OpenCV sees them: its decoders accept a truncated JPEG with a warning on stderr
  // (returning a partly grey image), and libpng prints lines of its own before failing.
  if (LooksLikeJpeg(bytes)) {
    const std::string problem = JpegStructureProblem(bytes);
    if (!problem.empty()) Fail(path, "corrupt JPEG: " + problem);
  } else if (LooksLikePng(bytes)) {
    const std::string problem = PngStructureProblem(bytes);
    if (!problem.empty()) Fail(path, "corrupt PNG: " + problem);
  }
  QuietOpenCvLogging();
  cv::Mat m;
  try {
    m = cv::imdecode(cv::Mat(1, static_cast<int>(bytes.size()), CV_8U, const_cast<char*>(bytes.data())),
                     cv::IMREAD_UNCHANGED);
  } catch (const cv::Exception& e) {
    Fail(path, "cannot decode image: " + e.err + " (OpenCV " + e.func + ")");  // e.what() spans lines
  }
  if (m.empty()) Fail(path, "cannot decode image (not a PNG/JPEG or corrupt)");
  return m;
}

std::string DepthName(int depth) {
  switch (depth) {
    case CV_8U: return "8-bit";
    case CV_16U: return "16-bit";
    case CV_32F: return "32-bit float";
    default: return "depth code " + std::to_string(depth);
  }
}

// Whole-file streams for OpenEXR so that writes can go through WriteFileAtomic.
class MemoryOStream : public Imf::OStream {
 public:
  explicit MemoryOStream(const std::string& name) : Imf::OStream(name.c_str()) {}
  void write(const char c[], int n) override {
    if (pos_ + n > data_.size()) data_.resize(pos_ + n);
    std::memcpy(&data_[pos_], c, n);
    pos_ += n;
  }
  uint64_t tellp() override { return pos_; }
  void seekp(uint64_t pos) override { pos_ = pos; }
  const std::string& data() const { return data_; }

 private:
  std::string data_;
  uint64_t pos_ = 0;
};

class MemoryIStream : public Imf::IStream {
 public:
  MemoryIStream(const std::string& name, std::string data)
      : Imf::IStream(name.c_str()), data_(std::move(data)) {}
  bool read(char c[], int n) override {
    if (pos_ + n > data_.size()) throw Iex::InputExc("unexpected end of file");
    std::memcpy(c, &data_[pos_], n);
    pos_ += n;
    return pos_ < data_.size();
  }
  uint64_t tellg() override { return pos_; }
  void seekg(uint64_t pos) override { pos_ = pos; }

 private:
  std::string data_;
  uint64_t pos_ = 0;
};

}  // namespace

void WritePng(const fs::path& path, const Image8& image, int compression) {
  WriteFileAtomic(path, EncodePng(image, compression, path.string()));
}

std::string EncodePng(const Image8& image, int compression, const std::string& what) {
  return EncodeBytes(what, ".png", ToBgr(what, image, true), {cv::IMWRITE_PNG_COMPRESSION, compression});
}

void WritePng16(const fs::path& path, const Image16& image, int compression) {
  WriteFileAtomic(path, EncodePng16(image, compression, path.string()));
}

std::string EncodePng16(const Image16& image, int compression, const std::string& what) {
  CheckShape(what, image.width, image.height, image.channels, image.data.size());
  if (image.channels != 1) Fail(what, "16-bit PNG must have 1 channel, got " + std::to_string(image.channels));
  return Png16Bytes(what, image, compression);
}

void WriteJpeg(const fs::path& path, const Image8& image, int quality) {
  WriteFileAtomic(path, EncodeJpeg(image, quality, path.string()));
}

std::string EncodeJpeg(const Image8& image, int quality, const std::string& what) {
  return EncodeBytes(what, ".jpg", ToBgr(what, image, false), {cv::IMWRITE_JPEG_QUALITY, quality});
}

void WriteMaskPng(const fs::path& path, const Image8& mask01, int compression) {
  WriteFileAtomic(path, EncodeMaskPng(mask01, compression, path.string()));
}

std::string EncodeMaskPng(const Image8& mask01, int compression, const std::string& what) {
  CheckShape(what, mask01.width, mask01.height, mask01.channels, mask01.data.size());
  if (mask01.channels != 1) Fail(what, "a mask must have 1 channel, got " + std::to_string(mask01.channels));
  return MaskPngBytes(what, mask01, compression);
}

Image8 ReadPng8(const fs::path& path) {
  cv::Mat m = Decode(path);
  if (m.depth() != CV_8U) Fail(path, "expected an 8-bit image, got " + DepthName(m.depth()));
  const int c = m.channels();
  if (c == 3) cv::cvtColor(m, m, cv::COLOR_BGR2RGB);
  else if (c == 4) cv::cvtColor(m, m, cv::COLOR_BGRA2RGBA);
  else if (c != 1) Fail(path, "unsupported channel count " + std::to_string(c));
  Image8 out(m.cols, m.rows, c);
  for (int y = 0; y < m.rows; ++y) {
    std::memcpy(&out.data[static_cast<size_t>(y) * m.cols * c], m.ptr<uint8_t>(y), static_cast<size_t>(m.cols) * c);
  }
  return out;
}

Image16 ReadPng16(const fs::path& path) {
  const cv::Mat m = Decode(path);
  if (m.depth() != CV_16U) Fail(path, "expected a 16-bit image, got " + DepthName(m.depth()));
  if (m.channels() != 1) Fail(path, "expected 1 channel, got " + std::to_string(m.channels()));
  Image16 out(m.cols, m.rows, 1);
  for (int y = 0; y < m.rows; ++y) {
    std::memcpy(&out.data[static_cast<size_t>(y) * m.cols], m.ptr<uint16_t>(y), sizeof(uint16_t) * m.cols);
  }
  return out;
}

namespace {

// `image`'s channels as FLOAT channels `names` of a ZIP-compressed EXR, in memory (`what` names it
// in messages).
std::string EncodeExrChannels(const std::string& what, const ImageF& image, const std::vector<const char*>& names) {
  const fs::path path = what;
  MemoryOStream out(what);
  try {
    Imf::Header header(image.width, image.height);
    header.compression() = Imf::ZIP_COMPRESSION;
    Imf::FrameBuffer fb;
    for (size_t k = 0; k < names.size(); ++k) {
      header.channels().insert(names[k], Imf::Channel(Imf::FLOAT));
      fb.insert(names[k], Imf::Slice(Imf::FLOAT, reinterpret_cast<char*>(const_cast<float*>(image.data.data() + k)),
                                     sizeof(float) * names.size(), sizeof(float) * names.size() * image.width));
    }
    Imf::OutputFile file(out, header, 1);
    file.setFrameBuffer(fb);
    file.writePixels(image.height);
  } catch (const std::exception& e) {
    Fail(path, std::string("EXR encoding failed: ") + e.what());
  }
  return out.data();
}

// Channels `names` of an EXR (HALF or FLOAT) as a float image; each must exist.
ImageF ReadExrChannels(const fs::path& path, const std::vector<const char*>& names) {
  if (!fs::exists(path)) Fail(path, "file not found");
  MemoryIStream in(path.string(), ReadFileBytes(path));
  try {
    Imf::InputFile file(in, 1);
    const Imath::Box2i dw = file.header().dataWindow();
    for (const char* name : names)
      if (!file.header().channels().findChannel(name)) Fail(path, std::string("EXR has no channel \"") + name + "\"");
    const int w = dw.max.x - dw.min.x + 1, h = dw.max.y - dw.min.y + 1;
    const int c = static_cast<int>(names.size());
    ImageF out(w, h, c);
    Imf::FrameBuffer fb;
    for (int k = 0; k < c; ++k) {
      // The slice base is offset so that pixel (min.x, min.y) lands at data[k].
      char* base = reinterpret_cast<char*>(out.data.data() + k) -
                   (static_cast<ptrdiff_t>(dw.min.x) + static_cast<ptrdiff_t>(dw.min.y) * w) *
                       static_cast<ptrdiff_t>(sizeof(float) * c);
      fb.insert(names[k], Imf::Slice(Imf::FLOAT, base, sizeof(float) * c, sizeof(float) * c * w));
    }
    file.setFrameBuffer(fb);
    file.readPixels(dw.min.y, dw.max.y);
    return out;
  } catch (const std::runtime_error& e) {
    if (std::string(e.what()).rfind(path.string(), 0) == 0) throw;
    Fail(path, std::string("cannot read EXR: ") + e.what());
  } catch (const std::exception& e) {
    Fail(path, std::string("cannot read EXR: ") + e.what());
  }
}

}  // namespace

void WriteExrDepth(const fs::path& path, const ImageF& depth) {
  WriteFileAtomic(path, EncodeExrDepth(depth, path.string()));
}

std::string EncodeExrDepth(const ImageF& depth, const std::string& what) {
  const fs::path path = what;
  CheckShape(path, depth.width, depth.height, depth.channels, depth.data.size());
  if (depth.channels != 1) Fail(path, "EXR depth must have 1 channel, got " + std::to_string(depth.channels));
  return EncodeExrChannels(what, depth, {"Z"});
}

ImageF ReadExrDepth(const fs::path& path) { return ReadExrChannels(path, {"Z"}); }

void WriteExrRgb(const fs::path& path, const ImageF& rgb) {
  CheckShape(path, rgb.width, rgb.height, rgb.channels, rgb.data.size());
  if (rgb.channels != 3) Fail(path, "EXR RGB must have 3 channels, got " + std::to_string(rgb.channels));
  WriteFileAtomic(path, EncodeExrChannels(path.string(), rgb, {"R", "G", "B"}));
}

ImageF ReadRadianceMap(const fs::path& path) {
  std::string ext = path.extension().string();
  std::transform(ext.begin(), ext.end(), ext.begin(), [](unsigned char c) { return std::tolower(c); });
  ImageF out;
  if (ext == ".exr") {
    out = ReadExrChannels(path, {"R", "G", "B"});
  } else if (ext == ".hdr") {
    if (!fs::exists(path)) Fail(path, "file not found");
    const cv::Mat m = cv::imread(path.string(), cv::IMREAD_ANYDEPTH | cv::IMREAD_COLOR);
    if (m.empty() || m.type() != CV_32FC3) Fail(path, "cannot decode as a Radiance .hdr image");
    out = ImageF(m.cols, m.rows, 3);
    for (int y = 0; y < m.rows; ++y)
      for (int x = 0; x < m.cols; ++x)
        for (int k = 0; k < 3; ++k) out.at(x, y, k) = m.at<cv::Vec3f>(y, x)[2 - k];  // BGR -> RGB
  } else {
    Fail(path, "expected an .exr or .hdr radiance map, got extension \"" + ext + "\"");
  }
  if (out.width < 2 || out.height < 1) Fail(path, "radiance map is too small (" + std::to_string(out.width) + "x" + std::to_string(out.height) + ")");
  for (size_t i = 0; i < out.data.size(); ++i) {
    if (!std::isfinite(out.data[i]) || out.data[i] < 0 || out.data[i] > 1e9f) {
      const size_t px = i / 3;
      Fail(path, "pixel (" + std::to_string(px % out.width) + ", " + std::to_string(px / out.width) +
                     ") has radiance " + std::to_string(out.data[i]) + "; expected a finite value in [0, 1e9]");
    }
  }
  return out;
}

Image16 QuantizeDepth(const ImageF& depth_m, double unit_mm) {
  Image16 out(depth_m.width, depth_m.height, 1, 0);
  for (size_t i = 0; i < depth_m.data.size(); ++i) {
    const double v = std::round(depth_m.data[i] * 1000.0 / unit_mm);
    out.data[i] = (v > 0 && v <= 65535) ? static_cast<uint16_t>(v) : 0;
  }
  return out;
}

Image8 EncodeNormals8(const ImageF& n) {
  Image8 out(n.width, n.height, 3, 0);
  for (size_t i = 0; i < n.data.size(); i += 3) {
    if (n.data[i] == 0 && n.data[i + 1] == 0 && n.data[i + 2] == 0) continue;
    for (int k = 0; k < 3; ++k)
      out.data[i + k] = static_cast<uint8_t>(std::lround((n.data[i + k] + 1) * 0.5 * 255));
  }
  return out;
}

}  // namespace gtforge
