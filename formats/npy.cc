#include "formats/npy.h"

#include <cstring>
#include <limits>
#include <stdexcept>

#include "formats/atomic_file.h"

namespace gtforge {

namespace {

static_assert(sizeof(uint16_t) == 2, "");

bool LittleEndianHost() {
  const uint16_t one = 1;
  uint8_t b;
  std::memcpy(&b, &one, 1);
  return b == 1;
}

// Python's repr of the shape tuple: "()", "(N,)", "(H, W, D)".
std::string ShapeText(const std::vector<size_t>& shape) {
  std::string s = "(";
  for (size_t i = 0; i < shape.size(); ++i) s += (i ? ", " : "") + std::to_string(shape[i]);
  return s + (shape.size() == 1 ? ",)" : ")");
}

}  // namespace

const char* NpyDescr(NpyDtype d) {
  switch (d) {
    case NpyDtype::kU1: return "|u1";
    case NpyDtype::kU2: return "<u2";
    case NpyDtype::kU4: return "<u4";
    case NpyDtype::kF4: return "<f4";
    case NpyDtype::kF8: return "<f8";
    case NpyDtype::kI4: return "<i4";
  }
  return "";
}

size_t NpyItemSize(NpyDtype d) {
  switch (d) {
    case NpyDtype::kU1: return 1;
    case NpyDtype::kU2: return 2;
    case NpyDtype::kU4: case NpyDtype::kF4: case NpyDtype::kI4: return 4;
    case NpyDtype::kF8: return 8;
  }
  return 0;
}

size_t NpyArray::size() const {
  size_t n = 1;
  for (size_t s : shape) n *= s;
  return n;
}

std::string EncodeNpy(NpyDtype dtype, const std::vector<size_t>& shape, const void* data, size_t bytes) {
  if (!LittleEndianHost()) throw std::runtime_error("npy: big-endian hosts are not supported");
  size_t n = 1;
  for (size_t s : shape) n *= s;
  if (n * NpyItemSize(dtype) != bytes)
    throw std::invalid_argument("npy: " + std::to_string(bytes) + " data bytes for shape " + ShapeText(shape));
  std::string dict = std::string("{'descr': '") + NpyDescr(dtype) + "', 'fortran_order': False, 'shape': " +
                     ShapeText(shape) + ", }";
  const size_t unpadded = 10 + dict.size() + 1;  // magic(6) + version(2) + length(2) + dict + '\n'
  dict.append((64 - unpadded % 64) % 64, ' ');
  dict += '\n';
  if (dict.size() > 65535) throw std::invalid_argument("npy: header too long");
  std::string out = "\x93NUMPY";
  out += '\x01';
  out += '\x00';
  out += static_cast<char>(dict.size() & 0xFF);
  out += static_cast<char>(dict.size() >> 8);
  out += dict;
  out.append(static_cast<const char*>(data), bytes);
  return out;
}

NpyArray DecodeNpy(const std::string& b, const std::string& what) {
  auto fail = [&](const std::string& why) { throw std::runtime_error(what + ": not a supported .npy file: " + why); };
  if (b.size() < 10 || b.compare(0, 6, "\x93NUMPY") != 0) fail("bad magic");
  const int major = static_cast<uint8_t>(b[6]);
  size_t len = 0, start = 0;
  if (major == 1) {
    len = static_cast<uint8_t>(b[8]) | (static_cast<size_t>(static_cast<uint8_t>(b[9])) << 8);
    start = 10;
  } else if (major == 2 || major == 3) {
    if (b.size() < 12) fail("truncated header");
    len = 0;
    for (int k = 0; k < 4; ++k) len |= static_cast<size_t>(static_cast<uint8_t>(b[8 + k])) << (8 * k);
    start = 12;
  } else {
    fail("version " + std::to_string(major));
  }
  if (b.size() < start + len) fail("truncated header");
  const std::string h = b.substr(start, len);
  NpyArray a;
  bool found = false;
  for (NpyDtype d : {NpyDtype::kU1, NpyDtype::kU2, NpyDtype::kU4, NpyDtype::kF4, NpyDtype::kF8, NpyDtype::kI4}) {
    if (h.find(std::string("'descr': '") + NpyDescr(d) + "'") != std::string::npos) a.dtype = d, found = true;
  }
  if (!found && h.find("'descr': '<u1'") != std::string::npos) a.dtype = NpyDtype::kU1, found = true;
  if (!found) fail("dtype in header " + h);
  if (h.find("'fortran_order': False") == std::string::npos) fail("fortran_order must be False");
  const size_t p = h.find("'shape': (");
  if (p == std::string::npos) fail("no shape");
  const size_t q = h.find(')', p);
  if (q == std::string::npos) fail("bad shape");
  std::string dims = h.substr(p + 10, q - p - 10);
  size_t pos = 0;
  while (pos < dims.size()) {
    while (pos < dims.size() && (dims[pos] == ' ' || dims[pos] == ',')) ++pos;
    if (pos >= dims.size()) break;
    size_t end = pos;
    while (end < dims.size() && dims[end] >= '0' && dims[end] <= '9') ++end;
    if (end == pos || end - pos > 18)  // 18 digits: fits in 64 bits without a range check
      fail("shape (" + dims + "): expected non-negative integers below 10^18");
    a.shape.push_back(static_cast<size_t>(std::stoull(dims.substr(pos, end - pos))));
    pos = end;
  }
  // Element count and byte size checked for overflow before they are compared with the data.
  size_t count = 1;
  bool zero = false, overflow = false;
  for (size_t s : a.shape) {
    if (s == 0) zero = true;
    else if (count > std::numeric_limits<size_t>::max() / s) overflow = true;
    else count *= s;
  }
  if (zero) count = 0;
  if (overflow && !zero) fail("shape (" + dims + ") has more elements than any file can hold");
  if (count > std::numeric_limits<size_t>::max() / NpyItemSize(a.dtype))
    fail("shape (" + dims + ") needs more bytes than any file can hold");
  const size_t bytes = count * NpyItemSize(a.dtype);
  if (b.size() - start - len != bytes)
    fail("data has " + std::to_string(b.size() - start - len) + " bytes, shape needs " + std::to_string(bytes));
  a.data = b.substr(start + len);
  return a;
}

void WriteNpy(const std::filesystem::path& path, NpyDtype dtype, const std::vector<size_t>& shape,
              const void* data, size_t bytes) {
  WriteFileAtomic(path, EncodeNpy(dtype, shape, data, bytes));
}

NpyArray ReadNpy(const std::filesystem::path& path) { return DecodeNpy(ReadFileBytes(path), path.string()); }

}  // namespace gtforge
