#include "formats/npz.h"

#include <zlib.h>

#include <algorithm>
#include <cstdint>
#include <stdexcept>

#include "formats/atomic_file.h"

namespace gtforge {

namespace {

constexpr uint32_t kLocalSig = 0x04034b50, kCentralSig = 0x02014b50, kEndSig = 0x06054b50;
constexpr uint16_t kDosDate = (0 << 9) | (1 << 5) | 1;  // 1980-01-01
constexpr uint16_t kDosTime = 0;

void Put16(std::string& s, uint32_t v) {
  s.push_back(static_cast<char>(v & 0xff));
  s.push_back(static_cast<char>((v >> 8) & 0xff));
}
void Put32(std::string& s, uint32_t v) {
  Put16(s, v & 0xffff);
  Put16(s, v >> 16);
}
uint32_t Get16(const std::string& s, size_t at) {
  return static_cast<uint8_t>(s[at]) | (static_cast<uint32_t>(static_cast<uint8_t>(s[at + 1])) << 8);
}
uint32_t Get32(const std::string& s, size_t at) { return Get16(s, at) | (Get16(s, at + 2) << 16); }

uint32_t Crc32(const std::string& data) {
  uLong crc = crc32(0L, Z_NULL, 0);
  size_t done = 0;
  while (done < data.size()) {
    const uInt n = static_cast<uInt>(std::min<size_t>(data.size() - done, 1u << 30));
    crc = crc32(crc, reinterpret_cast<const Bytef*>(data.data() + done), n);
    done += n;
  }
  return static_cast<uint32_t>(crc);
}

std::string RawDeflate(const std::string& in) {
  z_stream z{};
  if (deflateInit2(&z, 6, Z_DEFLATED, -15, 8, Z_DEFAULT_STRATEGY) != Z_OK)
    throw std::runtime_error("npz: zlib deflateInit2 failed");
  std::string out(deflateBound(&z, static_cast<uLong>(in.size())), '\0');
  z.next_in = reinterpret_cast<Bytef*>(const_cast<char*>(in.data()));
  z.avail_in = static_cast<uInt>(in.size());
  z.next_out = reinterpret_cast<Bytef*>(out.data());
  z.avail_out = static_cast<uInt>(out.size());
  const int rc = deflate(&z, Z_FINISH);
  const size_t n = z.total_out;
  deflateEnd(&z);
  if (rc != Z_STREAM_END) throw std::runtime_error("npz: zlib deflate failed");
  out.resize(n);
  return out;
}

std::string RawInflate(const std::string& in, size_t expected, const std::string& what) {
  z_stream z{};
  if (inflateInit2(&z, -15) != Z_OK) throw std::runtime_error(what + ": zlib inflateInit2 failed");
  std::string out(expected, '\0');
  z.next_in = reinterpret_cast<Bytef*>(const_cast<char*>(in.data()));
  z.avail_in = static_cast<uInt>(in.size());
  z.next_out = reinterpret_cast<Bytef*>(out.data());
  z.avail_out = static_cast<uInt>(out.size());
  const int rc = inflate(&z, Z_FINISH);
  const size_t n = z.total_out;
  inflateEnd(&z);
  if (rc != Z_STREAM_END || n != expected) throw std::runtime_error(what + ": corrupt deflate data");
  return out;
}

}  // namespace

std::string EncodeNpz(const std::vector<NpzMember>& members, bool compress) {
  std::string zip, central;
  for (const NpzMember& m : members) {
    const std::string name = m.name + ".npy";
    const std::string data = compress ? RawDeflate(m.npy) : m.npy;
    if (m.npy.size() >= 0xffffffffu || zip.size() + data.size() + 30 + name.size() >= 0xffffffffu)
      throw std::invalid_argument("npz: archive over 4 GiB (no ZIP64)");
    const uint32_t crc = Crc32(m.npy), offset = static_cast<uint32_t>(zip.size());
    const uint16_t method = compress ? 8 : 0;
    auto common = [&](std::string& s) {  // version needed .. extra length
      Put16(s, 20);
      Put16(s, 0);
      Put16(s, method);
      Put16(s, kDosTime);
      Put16(s, kDosDate);
      Put32(s, crc);
      Put32(s, static_cast<uint32_t>(data.size()));
      Put32(s, static_cast<uint32_t>(m.npy.size()));
      Put16(s, static_cast<uint32_t>(name.size()));
      Put16(s, 0);
    };
    Put32(zip, kLocalSig);
    common(zip);
    zip += name;
    zip += data;
    Put32(central, kCentralSig);
    Put16(central, 20);  // version made by
    common(central);
    Put16(central, 0);  // comment length
    Put16(central, 0);  // disk number
    Put16(central, 0);  // internal attributes
    Put32(central, 0);  // external attributes
    Put32(central, offset);
    central += name;
  }
  const uint32_t cd_offset = static_cast<uint32_t>(zip.size());
  zip += central;
  Put32(zip, kEndSig);
  Put16(zip, 0);
  Put16(zip, 0);
  Put16(zip, static_cast<uint32_t>(members.size()));
  Put16(zip, static_cast<uint32_t>(members.size()));
  Put32(zip, static_cast<uint32_t>(central.size()));
  Put32(zip, cd_offset);
  Put16(zip, 0);
  return zip;
}

std::vector<NpzMember> DecodeNpz(const std::string& b, const std::string& what) {
  auto fail = [&](const std::string& why) { throw std::runtime_error(what + ": not a supported .npz file: " + why); };
  if (b.size() < 22) fail("too short for a ZIP end record");
  size_t end = std::string::npos;
  for (size_t at = b.size() - 22;; --at) {  // the end record, before an optional comment
    if (Get32(b, at) == kEndSig) {
      end = at;
      break;
    }
    if (at == 0 || b.size() - at > 22 + 65535) break;
  }
  if (end == std::string::npos) fail("no ZIP end record");
  const uint32_t count = Get16(b, end + 10), cd_size = Get32(b, end + 12), cd_offset = Get32(b, end + 16);
  if (static_cast<size_t>(cd_offset) + cd_size > end) fail("central directory out of range");
  std::vector<NpzMember> out;
  size_t at = cd_offset;
  for (uint32_t e = 0; e < count; ++e) {
    if (at + 46 > end || Get32(b, at) != kCentralSig) fail("bad central directory entry " + std::to_string(e));
    const uint32_t method = Get16(b, at + 10), crc = Get32(b, at + 16), csize = Get32(b, at + 20),
                   usize = Get32(b, at + 24), nlen = Get16(b, at + 28), xlen = Get16(b, at + 30),
                   clen = Get16(b, at + 32), local = Get32(b, at + 42);
    if (at + 46 + nlen > end) fail("bad central directory entry " + std::to_string(e));
    std::string name = b.substr(at + 46, nlen);
    at += 46 + nlen + xlen + clen;
    if (csize == 0xffffffffu || usize == 0xffffffffu || local == 0xffffffffu) fail(name + ": ZIP64 is not supported");
    if (static_cast<size_t>(local) + 30 > b.size() || Get32(b, local) != kLocalSig) fail(name + ": bad local header");
    const size_t data_at = static_cast<size_t>(local) + 30 + Get16(b, local + 26) + Get16(b, local + 28);
    if (data_at + csize > b.size()) fail(name + ": data out of range");
    const std::string data = b.substr(data_at, csize);
    std::string npy;
    if (method == 0) {
      if (csize != usize) fail(name + ": stored sizes differ");
      npy = data;
    } else if (method == 8) {
      // The uncompressed size comes from the file: deflate expands at most 1032:1, so a larger
      // claim is corrupt and must not be allocated.
      if (static_cast<uint64_t>(usize) > 1032ull * csize + 1024)
        fail(name + ": uncompressed size " + std::to_string(usize) + " is impossible for " + std::to_string(csize) +
             " deflate bytes (corrupt header)");
      npy = RawInflate(data, usize, what + ": " + name);
    } else {
      fail(name + ": compression method " + std::to_string(method) + " (only stored and deflate)");
    }
    if (Crc32(npy) != crc) fail(name + ": CRC mismatch");
    if (name.size() > 4 && name.substr(name.size() - 4) == ".npy") name.resize(name.size() - 4);
    out.push_back({name, std::move(npy)});
  }
  return out;
}

void WriteNpz(const std::filesystem::path& path, const std::string& name, NpyDtype dtype,
              const std::vector<size_t>& shape, const void* data, size_t bytes, bool compress) {
  WriteFileAtomic(path, EncodeNpz({{name, EncodeNpy(dtype, shape, data, bytes)}}, compress));
}

NpyArray ReadNpyOrNpz(const std::filesystem::path& path, const std::string& name) {
  if (path.extension() != ".npz") return ReadNpy(path);
  const std::vector<NpzMember> members = DecodeNpz(ReadFileBytes(path), path.string());
  if (name.empty()) {
    if (members.size() != 1)
      throw std::runtime_error(path.string() + ": holds " + std::to_string(members.size()) + " arrays; expected one");
    return DecodeNpy(members[0].npy, path.string() + ": " + members[0].name);
  }
  for (const NpzMember& m : members)
    if (m.name == name) return DecodeNpy(m.npy, path.string() + ": " + name);
  throw std::runtime_error(path.string() + ": no array '" + name + "'");
}

}  // namespace gtforge
