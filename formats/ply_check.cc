// Structural PLY check run before assimp: Debian's assimp 5.2.5 hangs on a PLY whose header
// lacks end_header, crashes on a truncated binary body and silently drops out-of-range face
// indices. This walks the header and every row (without keeping data) and throws instead.
#include <cstring>
#include <sstream>
#include <stdexcept>

#include "formats/atomic_file.h"
#include "formats/mesh_io_internal.h"

namespace gtforge::mesh_io {
namespace {

struct Property {
  std::string name;
  int size = 0;             // scalar or list item size in bytes
  int count_size = 0;       // > 0 for lists
  bool is_float = false;
  bool is_signed = false;
};

struct Element {
  std::string name;
  size_t count = 0;
  std::vector<Property> props;
};

bool TypeOf(const std::string& t, int* size, bool* is_float, bool* is_signed) {
  static const struct { const char* n; int s; bool f, sg; } kTypes[] = {
      {"char", 1, false, true},    {"int8", 1, false, true},    {"uchar", 1, false, false},
      {"uint8", 1, false, false},  {"short", 2, false, true},   {"int16", 2, false, true},
      {"ushort", 2, false, false}, {"uint16", 2, false, false}, {"int", 4, false, true},
      {"int32", 4, false, true},   {"uint", 4, false, false},   {"uint32", 4, false, false},
      {"float", 4, true, true},    {"float32", 4, true, true},  {"double", 8, true, true},
      {"float64", 8, true, true}};
  for (const auto& k : kTypes)
    if (t == k.n) return *size = k.s, *is_float = k.f, *is_signed = k.sg, true;
  return false;
}

// Integer value of a binary scalar (floats truncated), honouring endianness.
long long ReadInt(const unsigned char* p, int size, bool is_float, bool is_signed, bool big) {
  unsigned char b[8];
  for (int i = 0; i < size; ++i) b[i] = big ? p[size - 1 - i] : p[i];  // assumes a little-endian host
  if (is_float) {
    if (size == 4) { float f; std::memcpy(&f, b, 4); return static_cast<long long>(f); }
    double d; std::memcpy(&d, b, 8); return static_cast<long long>(d);
  }
  unsigned long long u = 0;
  std::memcpy(&u, b, size);
  if (is_signed && size < 8 && (u >> (8 * size - 1)) & 1) u |= ~0ull << (8 * size);
  return static_cast<long long>(u);
}

bool IsFaceIndexList(const Element& e, const Property& p) {
  return e.name == "face" && p.count_size > 0 && (p.name == "vertex_indices" || p.name == "vertex_index");
}

}  // namespace

void CheckPlyStructure(const std::filesystem::path& path) {
  const std::string who = path.string();
  auto fail = [&](const std::string& what) { throw std::runtime_error(who + ": " + what); };
  const std::string bytes = ReadFileBytes(path);
  const size_t end = bytes.find("end_header");
  if (bytes.compare(0, 3, "ply") != 0 && bytes.compare(0, 3, "PLY") != 0) fail("not a PLY file (no 'ply' magic)");
  if (end == std::string::npos) fail("PLY header has no end_header (truncated or corrupt)");
  size_t body = bytes.find('\n', end);
  if (body == std::string::npos) fail("PLY header has no line end after end_header");
  ++body;

  std::istringstream header(bytes.substr(0, end));
  std::string line, format;
  std::vector<Element> elements;
  while (std::getline(header, line)) {
    std::istringstream ls(line);
    std::string key;
    ls >> key;
    if (key == "format") {
      ls >> format;
    } else if (key == "element") {
      Element e;
      long long n = -1;
      ls >> e.name >> n;
      if (n < 0) fail("bad PLY element line '" + line + "'");
      e.count = static_cast<size_t>(n);
      elements.push_back(e);
    } else if (key == "property") {
      if (elements.empty()) fail("PLY property before any element");
      Property p;
      std::string type;
      ls >> type;
      if (type == "list") {
        std::string ct, it;
        ls >> ct >> it >> p.name;
        bool f, s;
        if (!TypeOf(ct, &p.count_size, &f, &s) || f || !TypeOf(it, &p.size, &p.is_float, &p.is_signed))
          fail("bad PLY list property '" + line + "'");
      } else {
        ls >> p.name;
        if (!TypeOf(type, &p.size, &p.is_float, &p.is_signed)) fail("unknown PLY property type in '" + line + "'");
      }
      elements.back().props.push_back(p);
    }
  }
  if (format != "ascii" && format != "binary_little_endian" && format != "binary_big_endian")
    fail("unknown PLY format '" + format + "'");
  size_t n_vertices = 0;
  for (const auto& e : elements)
    if (e.name == "vertex") n_vertices = e.count;

  auto bad_index = [&](long long v, size_t row) {
    if (v < 0 || static_cast<size_t>(v) >= n_vertices)
      fail("face " + std::to_string(row) + " indexes vertex " + std::to_string(v) + " of " + std::to_string(n_vertices));
  };
  if (format == "ascii") {
    std::istringstream in(bytes.substr(body));
    std::string tok;
    for (const auto& e : elements)
      for (size_t r = 0; r < e.count; ++r)
        for (const auto& p : e.props) {
          long long n = 1;
          if (p.count_size > 0) {
            if (!(in >> n) || n < 0) fail("PLY body truncated or corrupt in element '" + e.name + "' row " + std::to_string(r));
          }
          for (long long k = 0; k < n; ++k) {
            if (!(in >> tok)) fail("PLY body truncated in element '" + e.name + "' row " + std::to_string(r));
            if (IsFaceIndexList(e, p)) bad_index(std::atoll(tok.c_str()), r);
          }
        }
    return;
  }
  const bool big = format == "binary_big_endian";
  const auto* data = reinterpret_cast<const unsigned char*>(bytes.data());
  size_t at = body;
  for (const auto& e : elements)
    for (size_t r = 0; r < e.count; ++r)
      for (const auto& p : e.props) {
        auto need = [&](size_t n) {
          if (n > bytes.size() - at) fail("PLY body truncated in element '" + e.name + "' row " + std::to_string(r));
        };
        long long n = 1;
        if (p.count_size > 0) {
          need(p.count_size);
          n = ReadInt(data + at, p.count_size, false, false, big);
          at += p.count_size;
        }
        need(static_cast<size_t>(n) * p.size);
        if (IsFaceIndexList(e, p))
          for (long long k = 0; k < n; ++k) bad_index(ReadInt(data + at + k * p.size, p.size, p.is_float, p.is_signed, big), r);
        at += static_cast<size_t>(n) * p.size;
      }
}

}  // namespace gtforge::mesh_io
