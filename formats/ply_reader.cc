#include "formats/ply_reader.h"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <new>
#include <sstream>
#include <stdexcept>

#include "formats/atomic_file.h"

namespace gtforge {

namespace {

enum class PlyFormat { kAscii, kBinaryLe, kBinaryBe };

enum class PlyType { kNone, kI8, kU8, kI16, kU16, kI32, kU32, kF32, kF64 };

PlyType ParseType(const std::string& t) {
  if (t == "char" || t == "int8") return PlyType::kI8;
  if (t == "uchar" || t == "uint8") return PlyType::kU8;
  if (t == "short" || t == "int16") return PlyType::kI16;
  if (t == "ushort" || t == "uint16") return PlyType::kU16;
  if (t == "int" || t == "int32") return PlyType::kI32;
  if (t == "uint" || t == "uint32") return PlyType::kU32;
  if (t == "float" || t == "float32") return PlyType::kF32;
  if (t == "double" || t == "float64") return PlyType::kF64;
  return PlyType::kNone;
}

int TypeSize(PlyType t) {
  switch (t) {
    case PlyType::kI8: case PlyType::kU8: return 1;
    case PlyType::kI16: case PlyType::kU16: return 2;
    case PlyType::kI32: case PlyType::kU32: case PlyType::kF32: return 4;
    case PlyType::kF64: return 8;
    default: return 0;
  }
}

struct PropertyDecl {
  std::string name;
  PlyType type = PlyType::kNone, count_type = PlyType::kNone;  // count_type set for lists
  bool is_list() const { return count_type != PlyType::kNone; }
};
struct ElementDecl {
  std::string name;
  size_t count = 0;
  std::vector<PropertyDecl> props;
};

template <typename T>
double Load(const char* b) {
  T v;
  std::memcpy(&v, b, sizeof(T));
  return static_cast<double>(v);
}

// Reads one binary value of type `t` at `p` (native little endian unless `swap`).
double ReadBinary(const char* p, PlyType t, bool swap) {
  char b[8];
  const int n = TypeSize(t);
  std::memcpy(b, p, n);
  if (swap) std::reverse(b, b + n);
  switch (t) {
    case PlyType::kI8: return Load<int8_t>(b);
    case PlyType::kU8: return Load<uint8_t>(b);
    case PlyType::kI16: return Load<int16_t>(b);
    case PlyType::kU16: return Load<uint16_t>(b);
    case PlyType::kI32: return Load<int32_t>(b);
    case PlyType::kU32: return Load<uint32_t>(b);
    case PlyType::kF32: return Load<float>(b);
    default: return Load<double>(b);
  }
}

}  // namespace

const PlyData::Element* PlyData::Find(const std::string& name) const {
  for (const auto& e : elements)
    if (e.name == name) return &e;
  return nullptr;
}

namespace {

PlyData ReadPlyDataUnchecked(const std::filesystem::path& path);

// Values the PLY holds that no consumer may see: non-finite vertex coordinates and face indices
// outside the vertex element. Throws "<file>: vertex 12: z is nan (expected a finite number)" or
// "<file>: face 3 indexes vertex 999 of 30 (expected 0..29)".
void CheckPlyValues(const std::string& who, const PlyData& ply) {
  const PlyData::Element* v = ply.Find("vertex");
  if (v) {
    for (const char* axis : {"x", "y", "z"}) {
      const auto it = v->scalars.find(axis);
      if (it == v->scalars.end()) continue;
      for (size_t i = 0; i < it->second.size(); ++i) {
        const double value = it->second[i];
        if (!std::isfinite(value) || std::fabs(value) > 3.4e38) {
          std::ostringstream os;
          os << who << ": vertex " << i << ": " << axis << " = " << value
             << " is not finite (expected a finite number within float range)";
          throw std::runtime_error(os.str());
        }
      }
    }
  }
  const PlyData::Element* f = ply.Find("face");
  if (!f) return;
  const size_t n = v ? v->count : 0;
  for (const char* key : {"vertex_indices", "vertex_index"}) {
    const auto it = f->lists.find(key);
    if (it == f->lists.end()) continue;
    const std::vector<size_t>& off = f->list_offsets.at(key);
    for (size_t row = 0; row + 1 < off.size(); ++row)
      for (size_t k = off[row]; k < off[row + 1]; ++k) {
        const long long idx = it->second[k];
        if (idx < 0 || static_cast<unsigned long long>(idx) >= n)
          throw std::runtime_error(who + ": face " + std::to_string(row) + " indexes vertex " + std::to_string(idx) +
                                   " of " + std::to_string(n) +
                                   (n ? " (expected 0.." + std::to_string(n - 1) + ")" : " (the file has no vertices)"));
      }
  }
}

}  // namespace

PlyData ReadPlyData(const std::filesystem::path& path) {
  const std::string who = path.string();
  try {
    PlyData ply = ReadPlyDataUnchecked(path);
    CheckPlyValues(who, ply);
    return ply;
  } catch (const std::bad_alloc&) {
    throw std::runtime_error(who + ": out of memory reading the PLY file");
  } catch (const std::length_error& e) {
    throw std::runtime_error(who + ": out of memory reading the PLY file (" + e.what() + ")");
  }
}

namespace {

PlyData ReadPlyDataUnchecked(const std::filesystem::path& path) {
  const std::string who = path.string();
  const std::string bytes = ReadFileBytes(path);
  const size_t end = bytes.find("end_header");
  if (bytes.compare(0, 3, "ply") != 0 || end == std::string::npos)
    throw std::runtime_error(who + ": not a PLY file (no 'ply' magic or no end_header)");
  size_t data = bytes.find('\n', end);
  if (data == std::string::npos) throw std::runtime_error(who + ": truncated after end_header");
  ++data;
  std::istringstream header(bytes.substr(0, end));
  PlyData out;
  PlyFormat format = PlyFormat::kAscii;
  bool has_format = false;
  std::vector<ElementDecl> decls;
  std::string line;
  int line_no = 0;
  while (std::getline(header, line)) {
    ++line_no;
    if (!line.empty() && line.back() == '\r') line.pop_back();
    std::istringstream ls(line);
    std::string word;
    ls >> word;
    const std::string where = who + ":" + std::to_string(line_no) + ": ";
    if (word == "format") {
      std::string f;
      ls >> f;
      if (f == "ascii") format = PlyFormat::kAscii;
      else if (f == "binary_little_endian") format = PlyFormat::kBinaryLe;
      else if (f == "binary_big_endian") format = PlyFormat::kBinaryBe;
      else throw std::runtime_error(where + "unknown PLY format '" + f + "'");
      has_format = true;
    } else if (word == "comment" || word == "obj_info") {
      std::string rest;
      std::getline(ls, rest);
      out.comments.push_back(rest.empty() ? rest : rest.substr(1));
    } else if (word == "element") {
      ElementDecl e;
      long long count = -1;
      ls >> e.name >> count;
      if (e.name.empty() || count < 0) throw std::runtime_error(where + "expected 'element <name> <count>'");
      e.count = static_cast<size_t>(count);
      decls.push_back(e);
    } else if (word == "property") {
      if (decls.empty()) throw std::runtime_error(where + "property before any element");
      PropertyDecl p;
      std::string type, count_type;
      ls >> type;
      if (type == "list") ls >> count_type >> type;
      ls >> p.name;
      p.type = ParseType(type);
      if (!count_type.empty()) p.count_type = ParseType(count_type);
      if (p.name.empty() || p.type == PlyType::kNone || (!count_type.empty() && p.count_type == PlyType::kNone))
        throw std::runtime_error(where + "bad property declaration '" + line + "'");
      decls.back().props.push_back(p);
    } else if (!word.empty() && word != "ply") {
      out.comments.push_back(line);  // free text some exporters write without "comment"
    }
  }
  if (!has_format) throw std::runtime_error(who + ": PLY header has no format line");

  // Element counts checked against the file's size before anything is allocated: a binary row
  // needs at least its scalars' and list counts' bytes, an ascii row two characters per property.
  {
    const size_t left = bytes.size() - data;
    size_t need = 0;
    for (const ElementDecl& d : decls) {
      size_t row = 0;
      for (const auto& p : d.props)
        row += format == PlyFormat::kAscii ? 2 : TypeSize(p.is_list() ? p.count_type : p.type);
      if (row == 0) continue;  // no properties: nothing to read, whatever the count
      if (d.count > (left + 1) / row || need > left + 1 - d.count * row)
        throw std::runtime_error(who + ": element '" + d.name + "' declares " + std::to_string(d.count) +
                                 " rows, more than the " + std::to_string(left) +
                                 " bytes after the header can hold (truncated file or bad count?)");
      need += d.count * row;
    }
  }
  const bool swap = format == PlyFormat::kBinaryBe;
  size_t pos = data;
  std::istringstream ascii(format == PlyFormat::kAscii ? bytes.substr(data) : std::string());
  for (const ElementDecl& d : decls) {
    PlyData::Element e;
    e.name = d.name;
    e.count = d.count;
    // Each property's destination, resolved once: a column of scalars, or a list's values and offsets.
    struct Target {
      const PropertyDecl* decl;
      std::vector<double>* scalars = nullptr;
      std::vector<long long>* values = nullptr;
      std::vector<size_t>* offsets = nullptr;
    };
    std::vector<Target> targets;
    if (d.props.empty()) {  // counts were checked against the file above; no properties: nothing to read
      out.elements.push_back(std::move(e));
      continue;
    }
    for (const auto& p : d.props) {
      Target t{&p};
      if (!p.is_list()) {
        t.scalars = &e.scalars[p.name];
        t.scalars->reserve(d.count);
      } else {
        t.values = &e.lists[p.name];
        t.offsets = &e.list_offsets[p.name];
        t.offsets->push_back(0);
      }
      targets.push_back(t);
    }
    for (size_t row = 0; row < d.count && !targets.empty(); ++row) {
      auto next = [&](PlyType type) -> double {
        if (format == PlyFormat::kAscii) {
          std::string tok;
          if (!(ascii >> tok))
            throw std::runtime_error(who + ": truncated: element '" + d.name + "' row " + std::to_string(row) + " of " + std::to_string(d.count));
          try {
            return std::stod(tok);
          } catch (const std::exception&) {
            if (tok == "nan" || tok == "NaN" || tok == "-nan") return NAN;
            if (tok == "inf" || tok == "-inf") return tok[0] == '-' ? -INFINITY : INFINITY;
            throw std::runtime_error(who + ": element '" + d.name + "' row " + std::to_string(row) + ": '" + tok + "' is not a number");
          }
        }
        const int n = TypeSize(type);
        if (pos + n > bytes.size())
          throw std::runtime_error(who + ": truncated: element '" + d.name + "' row " + std::to_string(row) + " of " + std::to_string(d.count));
        const double v = ReadBinary(bytes.data() + pos, type, swap);
        pos += n;
        return v;
      };
      for (const Target& t : targets) {
        if (t.scalars) {
          t.scalars->push_back(next(t.decl->type));
        } else {
          const double n = next(t.decl->count_type);
          if (!(n >= 0 && n < 1e6)) throw std::runtime_error(who + ": element '" + d.name + "' row " + std::to_string(row) + ": bad list length");
          for (int k = 0; k < static_cast<int>(n); ++k) {
            const double value = next(t.decl->type);
            if (!(std::abs(value) < 9.2e18))  // NaN, inf or beyond long long: no index
              throw std::runtime_error(who + ": element '" + d.name + "' row " + std::to_string(row) + ": list '" +
                                       t.decl->name + "' value " + std::to_string(value) + " is not an integer in range");
            t.values->push_back(static_cast<long long>(value));
          }
          t.offsets->push_back(t.values->size());
        }
      }
    }
    out.elements.push_back(std::move(e));
  }
  return out;
}

}  // namespace

namespace mesh_io {

std::vector<MeshPart> ReadPlyParts(const std::filesystem::path& path, std::vector<std::string>& warnings) {
  const std::string who = path.string();
  const PlyData ply = ReadPlyData(path);
  const PlyData::Element* v = ply.Find("vertex");
  if (!v || !v->scalars.count("x") || !v->scalars.count("y") || !v->scalars.count("z"))
    throw std::runtime_error(who + ": no vertex element with x, y, z");
  MeshPart part;
  const auto &x = v->scalars.at("x"), &y = v->scalars.at("y"), &z = v->scalars.at("z");
  for (size_t i = 0; i < v->count; ++i) part.vertices.emplace_back(float(x[i]), float(y[i]), float(z[i]));
  for (const char* prefix : {"", "diffuse_"}) {
    const std::string r = std::string(prefix) + "red", g = std::string(prefix) + "green", b = std::string(prefix) + "blue";
    if (!part.colors.empty() || !v->scalars.count(r) || !v->scalars.count(g) || !v->scalars.count(b)) continue;
    double peak = 0;
    for (const auto& c : {r, g, b})
      for (double val : v->scalars.at(c)) peak = std::max(peak, val);
    const float s = peak > 1.0 ? 1.f / 255.f : 1.f;  // uchar colours, or floats in [0, 1]
    part.colors_srgb = true;  // display colours (Blender's importer: a byte colour layer, sRGB)
    for (size_t i = 0; i < v->count; ++i)
      part.colors.emplace_back(s * float(v->scalars.at(r)[i]), s * float(v->scalars.at(g)[i]), s * float(v->scalars.at(b)[i]));
  }
  for (const auto& [u, w] : {std::pair<const char*, const char*>{"texture_u", "texture_v"}, {"s", "t"}, {"u", "v"}}) {
    if (!part.uvs.empty() || !v->scalars.count(u) || !v->scalars.count(w)) continue;
    for (size_t i = 0; i < v->count; ++i)
      part.uvs.emplace_back(float(v->scalars.at(u)[i]), 1.f - float(v->scalars.at(w)[i]));
  }
  const PlyData::Element* f = ply.Find("face");
  if (f) {
    const char* key = f->lists.count("vertex_indices") ? "vertex_indices" : f->lists.count("vertex_index") ? "vertex_index" : nullptr;
    if (!key) throw std::runtime_error(who + ": face element has no vertex_indices list");
    const auto& idx = f->lists.at(key);
    const auto& off = f->list_offsets.at(key);
    for (size_t row = 0; row < f->count; ++row) {
      for (size_t k = off[row] + 2; k < off[row + 1]; ++k) {
        // Checked as read (long long), before narrowing: an index of 2^32 must not wrap to 0.
        const long long corner[3] = {idx[off[row]], idx[k - 1], idx[k]};
        for (long long c : corner) {
          if (c < 0 || c >= static_cast<long long>(v->count))
            throw std::runtime_error(who + ": face " + std::to_string(row) + " indexes vertex " + std::to_string(c) + " of " + std::to_string(v->count));
        }
        part.faces.emplace_back(static_cast<int>(corner[0]), static_cast<int>(corner[1]), static_cast<int>(corner[2]));
      }
    }
  }
  for (const std::string& c : ply.comments) {
    if (c.rfind("TextureFile ", 0) != 0) continue;
    const std::filesystem::path tex = path.parent_path() / c.substr(12);
    std::string bytes;
    try {
      bytes = ReadFileBytes(tex);
    } catch (const std::exception&) {
      warnings.push_back("texture " + tex.string() + " not found");
      break;
    }
    auto img = std::make_shared<Image8>(DecodeImageRgb(reinterpret_cast<const unsigned char*>(bytes.data()), bytes.size()));
    if (img->empty()) warnings.push_back("texture " + tex.string() + " cannot be decoded");
    else {
      part.texture = img;
      part.texture_key = tex.string();
    }
    break;
  }
  return {part};
}

}  // namespace mesh_io
}  // namespace gtforge
