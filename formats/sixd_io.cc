#include "formats/sixd_io.h"

#include <cerrno>
#include <cstdlib>
#include <stdexcept>

#include "formats/atomic_file.h"
#include "formats/bop_io.h"
#include "formats/json_error.h"

namespace gtforge {

namespace fs = std::filesystem;
using nlohmann::json;

namespace {

constexpr double kMmPerM = 1000.0;

// ---- writing -----------------------------------------------------------------------------------

std::string FlowList(const std::vector<double>& v) {
  std::string out = "[";
  for (size_t i = 0; i < v.size(); ++i) out += (i ? ", " : "") + SixdYamlFloat(v[i]);
  return out + "]";
}

std::string FlowInts(const std::array<int, 4>& v) {
  return "[" + std::to_string(v[0]) + ", " + std::to_string(v[1]) + ", " + std::to_string(v[2]) +
         ", " + std::to_string(v[3]) + "]";
}

std::vector<double> Mat3List(const Eigen::Matrix3d& m) {
  std::vector<double> v;
  for (int r = 0; r < 3; ++r)
    for (int c = 0; c < 3; ++c) v.push_back(m(r, c));
  return v;
}

std::vector<double> Vec3List(const Eigen::Vector3d& t, double scale) {
  return {t.x() * scale, t.y() * scale, t.z() * scale};
}

void CheckId(int id) {
  if (id < 0) throw std::invalid_argument("SIXD ids must be >= 0, got " + std::to_string(id));
}

// ---- reading -----------------------------------------------------------------------------------

struct Line {
  int number;  // 1-based line in the file
  int indent;
  std::string text;  // without indentation and trailing blanks
};

class YamlParser {
 public:
  YamlParser(std::string_view text, std::string source) : source_(std::move(source)) { Split(text); }

  json Document() {
    if (lines_.empty()) return json::object();  // an empty file is an empty map
    if (lines_[0].indent != 0) Fail(lines_[0], "unexpected indentation");
    size_t i = 0;
    json doc = Block(i, 0);
    if (i < lines_.size()) Fail(lines_[i], "unexpected indentation");
    return doc;
  }

 private:
  [[noreturn]] void Fail(const Line& line, const std::string& what) const {
    throw std::runtime_error(source_ + ":" + std::to_string(line.number) + ": " + what);
  }

  // Splits into lines, dropping blanks, comments and document markers, and joins a flow
  // collection that spans lines into one.
  void Split(std::string_view text) {
    int number = 0;
    size_t pos = 0;
    while (pos <= text.size()) {
      size_t end = text.find('\n', pos);
      if (end == std::string_view::npos) end = text.size();
      std::string raw(text.substr(pos, end - pos));
      pos = end + 1;
      ++number;
      while (!raw.empty() && (raw.back() == '\r' || raw.back() == ' ' || raw.back() == '\t')) raw.pop_back();
      size_t indent = 0;
      while (indent < raw.size() && raw[indent] == ' ') ++indent;
      if (indent < raw.size() && raw[indent] == '\t') {
        Fail({number, 0, ""}, "tab in indentation");
      }
      std::string body = raw.substr(indent);
      if (body.empty() || body[0] == '#' || body == "---" || body == "...") continue;
      if (!lines_.empty() && open_ > 0) {
        lines_.back().text += " " + body;
      } else {
        lines_.push_back({number, static_cast<int>(indent), body});
      }
      for (char c : body) {
        if (c == '[' || c == '{') ++open_;
        if (c == ']' || c == '}') --open_;
      }
      if (open_ < 0) Fail(lines_.back(), "unbalanced ] or }");
    }
    if (open_ > 0) Fail(lines_.back(), "unclosed [ or { at end of file");
  }

  static bool IsSeqItem(const std::string& t) { return t == "-" || t.rfind("- ", 0) == 0; }

  // Position of the ':' ending a block-map key ("key: value" or "key:"), npos if none.
  static size_t KeyColon(const std::string& t) {
    if (t.empty() || t[0] == '[' || t[0] == '{' || t[0] == '"' || t[0] == '\'') return std::string::npos;
    for (size_t i = 0; i < t.size(); ++i) {
      if (t[i] == ':' && (i + 1 == t.size() || t[i + 1] == ' ')) return i;
      if (t[i] == '[' || t[i] == '{' || t[i] == ',') return std::string::npos;
    }
    return std::string::npos;
  }

  // The block collection starting at lines_[i] with indentation `indent`.
  json Block(size_t& i, int indent) {
    return IsSeqItem(lines_[i].text) ? Sequence(i, indent) : Mapping(i, indent);
  }

  json Sequence(size_t& i, int indent) {
    json seq = json::array();
    while (i < lines_.size() && lines_[i].indent == indent && IsSeqItem(lines_[i].text)) {
      Line& line = lines_[i];
      const std::string rest = line.text.size() > 2 ? line.text.substr(2) : "";
      size_t skip = 0;
      while (skip < rest.size() && rest[skip] == ' ') ++skip;
      const std::string item = rest.substr(skip);
      if (item.empty()) {
        ++i;
        if (i >= lines_.size() || lines_[i].indent <= indent) {
          seq.push_back(nullptr);
        } else {
          seq.push_back(Block(i, lines_[i].indent));
        }
      } else if (KeyColon(item) != std::string::npos || IsSeqItem(item)) {
        // "- key: value" opens a map whose keys sit under "key".
        line.indent = indent + 2 + static_cast<int>(skip);
        line.text = item;
        seq.push_back(Block(i, line.indent));
      } else {
        seq.push_back(Flow(line, item));
        ++i;
      }
    }
    if (i < lines_.size() && lines_[i].indent > indent) Fail(lines_[i], "unexpected indentation");
    return seq;
  }

  json Mapping(size_t& i, int indent) {
    json map = json::object();
    while (i < lines_.size() && lines_[i].indent == indent && !IsSeqItem(lines_[i].text)) {
      const Line& line = lines_[i];
      const size_t colon = KeyColon(line.text);
      if (colon == std::string::npos) {
        if (indent == 0 && i == 0 && (line.text[0] == '{' || line.text[0] == '[')) {
          ++i;
          if (i < lines_.size()) Fail(lines_[i], "content after a top-level flow collection");
          return Flow(line, line.text);  // a whole-document flow map such as camera.yml
        }
        Fail(line, "expected \"key: value\", got \"" + line.text + "\"");
      }
      std::string key = line.text.substr(0, colon);
      while (!key.empty() && key.back() == ' ') key.pop_back();
      if (map.contains(key)) Fail(line, "duplicate key \"" + key + "\"");
      std::string rest = line.text.substr(colon + 1);
      rest.erase(0, rest.find_first_not_of(' ') == std::string::npos ? rest.size() : rest.find_first_not_of(' '));
      ++i;
      if (!rest.empty()) {
        map[key] = Flow(line, rest);
      } else if (i < lines_.size() && (lines_[i].indent > indent ||
                                        (lines_[i].indent == indent && IsSeqItem(lines_[i].text)))) {
        map[key] = Block(i, lines_[i].indent);
      } else {
        map[key] = nullptr;
      }
    }
    if (i < lines_.size() && lines_[i].indent > indent) Fail(lines_[i], "unexpected indentation");
    return map;
  }

  // A flow value (scalar, [..] or {..}) filling all of `text`.
  json Flow(const Line& line, const std::string& text) {
    size_t pos = 0;
    json v = FlowValue(line, text, pos, false);
    SkipSpaces(text, pos);
    if (pos != text.size()) Fail(line, "unexpected \"" + text.substr(pos) + "\"");
    return v;
  }

  static void SkipSpaces(const std::string& s, size_t& pos) {
    while (pos < s.size() && s[pos] == ' ') ++pos;
  }

  json FlowValue(const Line& line, const std::string& s, size_t& pos, bool in_flow) {
    SkipSpaces(s, pos);
    if (pos >= s.size()) Fail(line, "missing value");
    if (s[pos] == '[') {
      ++pos;
      json list = json::array();
      SkipSpaces(s, pos);
      if (pos < s.size() && s[pos] == ']') return ++pos, list;
      while (true) {
        list.push_back(FlowValue(line, s, pos, true));
        SkipSpaces(s, pos);
        if (pos < s.size() && s[pos] == ',') { ++pos; continue; }
        if (pos < s.size() && s[pos] == ']') return ++pos, list;
        Fail(line, "expected ',' or ']' in a flow list");
      }
    }
    if (s[pos] == '{') {
      ++pos;
      json map = json::object();
      SkipSpaces(s, pos);
      if (pos < s.size() && s[pos] == '}') return ++pos, map;
      while (true) {
        SkipSpaces(s, pos);
        const size_t start = pos;
        while (pos < s.size() && s[pos] != ':' && s[pos] != ',' && s[pos] != '}') ++pos;
        if (pos >= s.size() || s[pos] != ':') Fail(line, "expected \"key: value\" in a flow map");
        std::string key = s.substr(start, pos - start);
        while (!key.empty() && key.back() == ' ') key.pop_back();
        if (key.empty()) Fail(line, "empty key in a flow map");
        if (map.contains(key)) Fail(line, "duplicate key \"" + key + "\"");
        ++pos;
        map[key] = FlowValue(line, s, pos, true);
        SkipSpaces(s, pos);
        if (pos < s.size() && s[pos] == ',') { ++pos; continue; }
        if (pos < s.size() && s[pos] == '}') return ++pos, map;
        Fail(line, "expected ',' or '}' in a flow map");
      }
    }
    if (s[pos] == '"' || s[pos] == '\'') {
      const char quote = s[pos++];
      std::string out;
      while (pos < s.size() && s[pos] != quote) {
        if (quote == '"' && s[pos] == '\\' && pos + 1 < s.size()) ++pos;
        out += s[pos++];
      }
      if (pos >= s.size()) Fail(line, "unterminated quoted string");
      ++pos;
      return out;
    }
    const size_t start = pos;
    while (pos < s.size() && !(in_flow && (s[pos] == ',' || s[pos] == ']' || s[pos] == '}'))) ++pos;
    std::string plain = s.substr(start, pos - start);
    while (!plain.empty() && plain.back() == ' ') plain.pop_back();
    return Scalar(plain);
  }

  static json Scalar(const std::string& t) {
    if (t == "null" || t == "~") return nullptr;
    if (t == "true") return true;
    if (t == "false") return false;
    const char* begin = t.c_str();
    char* end = nullptr;
    const bool digits_only = !t.empty() && t.find_first_not_of("+-0123456789") == std::string::npos &&
                             t.find_first_of("0123456789") != std::string::npos;
    if (digits_only) {
      errno = 0;
      const long long v = std::strtoll(begin, &end, 10);
      if (*end == '\0' && errno == 0) return v;
    }
    if (!t.empty() && t.find_first_not_of("+-0123456789.eE") == std::string::npos) {
      errno = 0;
      const double v = std::strtod(begin, &end);
      if (*end == '\0' && end != begin && errno == 0) return v;
    }
    return t;
  }

  std::string source_;
  std::vector<Line> lines_;
  int open_ = 0;
};

json ParseYamlFile(const fs::path& path) {
  if (!fs::exists(path)) throw std::runtime_error(path.string() + ": file not found");
  return ParseSixdYaml(ReadFileBytes(path), path.string());
}

// The root map, which must be keyed by ids; an empty document or "{}" is an empty map.
template <typename F>
void ForEachId(const json& doc, const fs::path& path, const char* what, F f) {
  const JsonRef root(doc, path.string());
  for (const auto& [key, member] : root.Items()) f(ParseIdKey(root, key, what), member);
}

}  // namespace

std::string SixdYamlFloat(double v) {
  std::string s = FormatDouble(v);
  if (s.find('.') == std::string::npos) {
    const size_t e = s.find('e');
    s.insert(e == std::string::npos ? s.size() : e, ".0");
  }
  return s;
}

json ParseSixdYaml(std::string_view text, const std::string& source) {
  return YamlParser(text, source).Document();
}

// ---- camera.yml --------------------------------------------------------------------------------

void WriteSixdCamera(const fs::path& path, const BopCamera& camera) {
  const PinholeCamera& c = camera.camera;
  WriteFileAtomic(path, "{cx: " + SixdYamlFloat(c.cx) + ", cy: " + SixdYamlFloat(c.cy) +
                            ", depth_scale: " + SixdYamlFloat(camera.depth_scale) +
                            ", fx: " + SixdYamlFloat(c.fx) + ", fy: " + SixdYamlFloat(c.fy) +
                            ", height: " + std::to_string(c.height) +
                            ", width: " + std::to_string(c.width) + "}\n");
}

BopCamera ReadSixdCamera(const fs::path& path) {
  const json doc = ParseYamlFile(path);
  return ReadCameraFields(JsonRef(doc, path.string()));
}

// ---- models_info.yml ---------------------------------------------------------------------------

void WriteSixdModelsInfo(const fs::path& path, const std::map<int, ModelInfo>& models) {
  std::string out;
  for (const auto& [obj_id, m] : models) {
    CheckId(obj_id);
    out += std::to_string(obj_id) + ": {diameter: " + SixdYamlFloat(m.diameter * kMmPerM) +
           ", min_x: " + SixdYamlFloat(m.min.x() * kMmPerM) + ", min_y: " + SixdYamlFloat(m.min.y() * kMmPerM) +
           ", min_z: " + SixdYamlFloat(m.min.z() * kMmPerM) + ", size_x: " + SixdYamlFloat(m.size.x() * kMmPerM) +
           ", size_y: " + SixdYamlFloat(m.size.y() * kMmPerM) + ", size_z: " + SixdYamlFloat(m.size.z() * kMmPerM) +
           "}\n";
  }
  WriteFileAtomic(path, out.empty() ? "{}\n" : out);
}

std::map<int, ModelInfo> ReadSixdModelsInfo(const fs::path& path) {
  const json doc = ParseYamlFile(path);
  std::map<int, ModelInfo> out;
  ForEachId(doc, path, "(obj_id)", [&](int obj_id, const JsonRef& e) {
    ModelInfo m;
    m.diameter = e["diameter"].Number() / kMmPerM;
    m.min = Eigen::Vector3d(e["min_x"].Number(), e["min_y"].Number(), e["min_z"].Number()) / kMmPerM;
    m.size = Eigen::Vector3d(e["size_x"].Number(), e["size_y"].Number(), e["size_z"].Number()) / kMmPerM;
    out[obj_id] = m;
  });
  return out;
}

// ---- info.yml ----------------------------------------------------------------------------------

void WriteSixdInfo(const fs::path& path, const std::map<int, FrameCamera>& cameras) {
  std::string out;
  for (const auto& [im_id, f] : cameras) {
    CheckId(im_id);
    out += std::to_string(im_id) + ":\n  cam_K: " + FlowList(Mat3List(f.K)) + "\n";
    if (f.cam_from_world) {
      out += "  cam_R_w2c: " + FlowList(Mat3List(f.cam_from_world->rotation)) + "\n";
      out += "  cam_t_w2c: " + FlowList(Vec3List(f.cam_from_world->translation, kMmPerM)) + "\n";
    }
    out += "  depth_scale: " + SixdYamlFloat(f.depth_scale) + "\n";
  }
  WriteFileAtomic(path, out.empty() ? "{}\n" : out);
}

std::map<int, FrameCamera> ReadSixdInfo(const fs::path& path) {
  const json doc = ParseYamlFile(path);
  std::map<int, FrameCamera> out;
  ForEachId(doc, path, "(im_id)", [&](int im_id, const JsonRef& e) {
    FrameCamera f;
    f.K = ReadMat3(e["cam_K"]);
    if (auto d = e.Find("depth_scale")) f.depth_scale = d->Number();
    const auto r = e.Find("cam_R_w2c");
    const auto t = e.Find("cam_t_w2c");
    if (r.has_value() != t.has_value()) e.Fail("cam_R_w2c and cam_t_w2c must come together");
    if (r) f.cam_from_world = Rigid3(ReadMat3(*r), ReadVec3(*t, 1.0 / kMmPerM));
    out[im_id] = f;
  });
  return out;
}

// ---- gt.yml ------------------------------------------------------------------------------------

void WriteSixdGt(const fs::path& path, const std::map<int, std::vector<GtPose>>& gt,
                 const std::map<int, std::vector<GtInfo>>& gt_info) {
  std::string out;
  for (const auto& [im_id, poses] : gt) {
    CheckId(im_id);
    const auto info = gt_info.find(im_id);
    if (info != gt_info.end() && info->second.size() != poses.size()) {
      throw std::invalid_argument(path.string() + ": im_id " + std::to_string(im_id) + " has " +
                                  std::to_string(poses.size()) + " poses but " +
                                  std::to_string(info->second.size()) + " gt_info entries");
    }
    if (poses.empty()) {
      out += std::to_string(im_id) + ": []\n";
      continue;
    }
    out += std::to_string(im_id) + ":\n";
    for (size_t i = 0; i < poses.size(); ++i) {
      const GtPose& p = poses[i];
      const std::array<int, 4> bb =
          info == gt_info.end() ? std::array<int, 4>{-1, -1, -1, -1} : info->second[i].bbox_obj;
      out += "- cam_R_m2c: " + FlowList(Mat3List(p.cam_from_model.rotation)) + "\n";
      out += "  cam_t_m2c: " + FlowList(Vec3List(p.cam_from_model.translation, kMmPerM)) + "\n";
      out += "  obj_bb: " + FlowInts(bb) + "\n";
      out += "  obj_id: " + std::to_string(p.obj_id) + "\n";
    }
  }
  WriteFileAtomic(path, out.empty() ? "{}\n" : out);
}

SixdGt ReadSixdGt(const fs::path& path) {
  const json doc = ParseYamlFile(path);
  SixdGt out;
  ForEachId(doc, path, "(im_id)", [&](int im_id, const JsonRef& list) {
    std::vector<GtPose>& poses = out.poses[im_id];
    std::vector<std::array<int, 4>>& boxes = out.obj_bb[im_id];
    for (size_t i = 0, n = list.ArraySize(); i < n; ++i) {
      const JsonRef e = list[i];
      GtPose p;
      p.obj_id = e["obj_id"].Int();
      p.cam_from_model = Rigid3(ReadMat3(e["cam_R_m2c"]), ReadVec3(e["cam_t_m2c"], 1.0 / kMmPerM));
      const std::vector<int> bb = e["obj_bb"].Ints(4);
      poses.push_back(p);
      boxes.push_back({bb[0], bb[1], bb[2], bb[3]});
    }
  });
  return out;
}

}  // namespace gtforge
