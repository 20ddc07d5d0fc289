#include "formats/sixd_io.h"

#include <cerrno>
#include <cstdlib>
#include <stdexcept>
#include <yaml-cpp/yaml.h>

#include "formats/atomic_file.h"
#include "formats/bop_io.h"
#include "formats/json_reader.h"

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

// A YAML scalar as JSON, the way PyYAML's safe loader types plain scalars in SIXD files:
// null/~, true/false, integers, floats; everything else (and every quoted scalar) is a string.
json YamlScalar(const YAML::Node& node) {
  const std::string& t = node.Scalar();
  if (node.Tag() == "!") return t;  // quoted
  if (t == "null" || t == "~" || t.empty()) return nullptr;
  if (t == "true") return true;
  if (t == "false") return false;
  const char* begin = t.c_str();
  char* end = nullptr;
  const bool digits_only = t.find_first_not_of("+-0123456789") == std::string::npos &&
                           t.find_first_of("0123456789") != std::string::npos;
  if (digits_only) {
    errno = 0;
    const long long v = std::strtoll(begin, &end, 10);
    if (*end == '\0' && errno == 0) return v;
  }
  if (t.find_first_not_of("+-0123456789.eE") == std::string::npos) {
    errno = 0;
    const double v = std::strtod(begin, &end);
    if (*end == '\0' && end != begin && errno == 0) return v;
  }
  return t;
}

// "<source>:<line>: <what>" (1-based line, as the YAML parser reports it).
[[noreturn]] void YamlFail(const std::string& source, const YAML::Mark& mark, const std::string& what) {
  throw std::runtime_error(source + ":" + std::to_string(mark.line + 1) + ": " + what);
}

json YamlToJson(const YAML::Node& node, const std::string& source) {
  switch (node.Type()) {
    case YAML::NodeType::Null:
    case YAML::NodeType::Undefined:
      return nullptr;
    case YAML::NodeType::Scalar:
      return YamlScalar(node);
    case YAML::NodeType::Sequence: {
      json a = json::array();
      for (const YAML::Node& e : node) a.push_back(YamlToJson(e, source));
      return a;
    }
    case YAML::NodeType::Map: {
      json m = json::object();
      for (const auto& kv : node) {
        if (!kv.first.IsScalar()) YamlFail(source, kv.first.Mark(), "map keys must be scalars");
        const std::string key = kv.first.Scalar();
        if (m.contains(key)) YamlFail(source, kv.first.Mark(), "duplicate key \"" + key + "\"");
        m[key] = YamlToJson(kv.second, source);
      }
      return m;
    }
  }
  return nullptr;
}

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
  YAML::Node doc;
  try {
    doc = YAML::Load(std::string(text));
  } catch (const YAML::Exception& e) {
    YamlFail(source, e.mark, e.msg);
  }
  if (doc.IsNull()) return json::object();  // an empty document is an empty map
  return YamlToJson(doc, source);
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
  ForEachId(doc, path, "(im_id)",
            [&](int im_id, const JsonRef& e) { out[im_id] = ReadFrameCamera(e, /*depth_scale_required=*/false); });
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
