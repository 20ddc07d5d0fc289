#include "formats/bop_io.h"

#include <cerrno>
#include <cmath>
#include <cstdlib>
#include <sstream>
#include <stdexcept>

#include "formats/atomic_file.h"
#include "formats/json_reader.h"

namespace gtforge {

namespace fs = std::filesystem;
using nlohmann::json;

namespace {

constexpr double kMmPerM = 1000.0;
// Ranges of the camera numbers that reach rays and depth conversions (as the scene spec checks).
constexpr double kMinFocal = 1e-2, kMaxFocal = 1e7;            // pixels
constexpr double kMaxPrincipal = 1e6;                          // pixels
constexpr double kMinDepthScale = 1e-3, kMaxDepthScale = 1e3;  // mm per depth PNG unit

json Mat4Json(const Eigen::Matrix4d& m) {
  json a = json::array();
  for (int r = 0; r < 4; ++r)
    for (int c = 0; c < 4; ++c) a.push_back(c == 3 && r < 3 ? m(r, c) * kMmPerM : m(r, c));
  return a;
}

json IntArray(const std::array<int, 4>& v) { return json::array({v[0], v[1], v[2], v[3]}); }

std::array<int, 4> ReadBox(const JsonRef& ref) {
  const std::vector<int> v = ref.Ints(4);
  return {v[0], v[1], v[2], v[3]};
}

// bop_toolkit's text of an object keyed by decimal id in numeric order (Python sorts its int keys),
// as BopJsonObjectText writes it; each member is converted and printed in turn, so only one
// member's JSON is in memory at a time (scene files of thousands of frames).
template <typename T, typename F>
std::string IdObjectText(const std::map<int, T>& m, F to_json) {
  std::string out = "{\n";
  size_t i = 0;
  for (const auto& [id, value] : m) {
    if (id < 0) throw std::invalid_argument("BOP ids must be >= 0, got " + std::to_string(id));
    out += "  \"" + std::to_string(id) + "\": " + PythonJsonDumps(to_json(value));
    out += ++i < m.size() ? ",\n" : "\n";
  }
  return out + "}";
}

// Calls f(id, member) for each member of the root object, whose keys must be ids.
template <typename F>
void ForEachId(const JsonRef& root, const char* what, F f) {
  for (const auto& [key, member] : root.Items()) f(ParseIdKey(root, key, what), member);
}

void WriteText(const fs::path& path, const std::string& text) { WriteFileAtomic(path, text); }

json GtInfoJson(const GtInfo& g) {
  return json{{"bbox_obj", IntArray(g.bbox_obj)},
              {"bbox_visib", IntArray(g.bbox_visib)},
              {"px_count_all", g.px_count_all},
              {"px_count_valid", g.px_count_valid},
              {"px_count_visib", g.px_count_visib},
              {"visib_fract", g.visib_fract}};
}

std::string Trim(const std::string& s) {
  const size_t b = s.find_first_not_of(" \t\r");
  if (b == std::string::npos) return "";
  return s.substr(b, s.find_last_not_of(" \t\r") - b + 1);
}

}  // namespace

std::string PythonJsonDumps(const json& v) {
  if (v.is_array()) {
    std::string out = "[";
    for (size_t i = 0; i < v.size(); ++i) out += (i ? ", " : "") + PythonJsonDumps(v[i]);
    return out + "]";
  }
  if (v.is_object()) {
    std::string out = "{";
    bool first = true;
    for (auto it = v.begin(); it != v.end(); ++it) {  // nlohmann objects are sorted by key
      out += (first ? "" : ", ") + json(it.key()).dump() + ": " + PythonJsonDumps(it.value());
      first = false;
    }
    return out + "}";
  }
  if (v.is_number_float()) return FormatDouble(v.get<double>());
  return v.dump();
}

std::string BopJsonObjectText(const std::vector<std::pair<std::string, json>>& members) {
  std::string out = "{\n";
  for (size_t i = 0; i < members.size(); ++i) {
    out += "  " + json(members[i].first).dump() + ": " + PythonJsonDumps(members[i].second);
    out += i + 1 < members.size() ? ",\n" : "\n";
  }
  return out + "}";
}

std::string BopJsonListText(const std::vector<json>& elements) {
  std::string out = "[\n";
  for (size_t i = 0; i < elements.size(); ++i) {
    out += "  " + PythonJsonDumps(elements[i]);
    out += i + 1 < elements.size() ? ",\n" : "\n";
  }
  return out + "]";
}

// ---- camera.json -------------------------------------------------------------------------------

void WriteBopCamera(const fs::path& path, const BopCamera& camera) {
  const PinholeCamera& c = camera.camera;
  WriteText(path, BopJsonObjectText({{"cx", c.cx},
                                     {"cy", c.cy},
                                     {"depth_scale", camera.depth_scale},
                                     {"fx", c.fx},
                                     {"fy", c.fy},
                                     {"height", c.height},
                                     {"width", c.width}}));
}

BopCamera ReadBopCamera(const fs::path& path) {
  const json doc = ParseJsonFile(path);
  return ReadCameraFields(JsonRef(doc, path.string()));
}

BopCamera ReadCameraFields(const JsonRef& root) {
  BopCamera out;
  out.camera.cx = root["cx"].NumberIn(-kMaxPrincipal, kMaxPrincipal);
  out.camera.cy = root["cy"].NumberIn(-kMaxPrincipal, kMaxPrincipal);
  out.camera.fx = root["fx"].NumberIn(kMinFocal, kMaxFocal);
  out.camera.fy = root["fy"].NumberIn(kMinFocal, kMaxFocal);
  out.camera.width = root["width"].Int();
  out.camera.height = root["height"].Int();
  if (auto d = root.Find("depth_scale"))  // optional in bop_toolkit
    out.depth_scale = d->NumberIn(kMinDepthScale, kMaxDepthScale);
  return out;
}

// ---- scene_camera.json -------------------------------------------------------------------------

void WriteSceneCamera(const fs::path& path, const std::map<int, FrameCamera>& cameras) {
  WriteText(path, IdObjectText(cameras, [](const FrameCamera& f) {
              json j{{"cam_K", Mat3Json(f.K)}, {"depth_scale", f.depth_scale}};
              if (f.cam_from_world) {
                j["cam_R_w2c"] = Mat3Json(f.cam_from_world->rotation);
                j["cam_t_w2c"] = Vec3Json(f.cam_from_world->translation, kMmPerM);
              }
              return j;
            }));
}

FrameCamera ReadFrameCamera(const JsonRef& e, bool depth_scale_required) {
  FrameCamera f;
  f.K = ReadMat3(e["cam_K"]);
  const JsonRef k = e["cam_K"];  // fx, fy and cx, cy reach rays (the fruxel pass, visibility)
  k[0].NumberIn(kMinFocal, kMaxFocal);
  k[4].NumberIn(kMinFocal, kMaxFocal);
  k[2].NumberIn(-kMaxPrincipal, kMaxPrincipal);
  k[5].NumberIn(-kMaxPrincipal, kMaxPrincipal);
  if (depth_scale_required) f.depth_scale = e["depth_scale"].NumberIn(kMinDepthScale, kMaxDepthScale);
  else if (auto d = e.Find("depth_scale")) f.depth_scale = d->NumberIn(kMinDepthScale, kMaxDepthScale);
  const auto r = e.Find("cam_R_w2c");
  const auto t = e.Find("cam_t_w2c");
  if (r.has_value() != t.has_value()) e.Fail("cam_R_w2c and cam_t_w2c must come together");
  if (r) f.cam_from_world = Rigid3(ReadMat3(*r), ReadVec3(*t, 1.0 / kMmPerM));
  return f;
}

std::map<int, FrameCamera> ReadSceneCamera(const fs::path& path) {
  const json doc = ParseJsonFile(path);
  std::map<int, FrameCamera> out;
  ForEachId(JsonRef(doc, path.string()), "(im_id)",
            [&](int im_id, const JsonRef& e) { out[im_id] = ReadFrameCamera(e, /*depth_scale_required=*/true); });
  return out;
}

// ---- scene_gt.json -----------------------------------------------------------------------------

void WriteSceneGt(const fs::path& path, const std::map<int, std::vector<GtPose>>& gt) {
  WriteText(path, IdObjectText(gt, [](const std::vector<GtPose>& poses) {
              json list = json::array();
              for (const GtPose& p : poses) {
                list.push_back({{"cam_R_m2c", Mat3Json(p.cam_from_model.rotation)},
                                {"cam_t_m2c", Vec3Json(p.cam_from_model.translation, kMmPerM)},
                                {"obj_id", p.obj_id}});
              }
              return list;
            }));
}

std::map<int, std::vector<GtPose>> ReadSceneGt(const fs::path& path) {
  const json doc = ParseJsonFile(path);
  std::map<int, std::vector<GtPose>> out;
  ForEachId(JsonRef(doc, path.string()), "(im_id)", [&](int im_id, const JsonRef& list) {
    std::vector<GtPose>& poses = out[im_id];
    for (size_t i = 0, n = list.ArraySize(); i < n; ++i) {
      const JsonRef e = list[i];
      GtPose p;
      p.obj_id = e["obj_id"].Int();
      p.cam_from_model = Rigid3(ReadMat3(e["cam_R_m2c"]), ReadVec3(e["cam_t_m2c"], 1.0 / kMmPerM));
      poses.push_back(p);
    }
  });
  return out;
}

// ---- scene_gt_info.json ------------------------------------------------------------------------

void WriteSceneGtInfo(const fs::path& path, const std::map<int, std::vector<GtInfo>>& gt_info) {
  WriteText(path, IdObjectText(gt_info, [](const std::vector<GtInfo>& infos) {
              json list = json::array();
              for (const GtInfo& g : infos) list.push_back(GtInfoJson(g));
              return list;
            }));
}

std::map<int, std::vector<GtInfo>> ReadSceneGtInfo(const fs::path& path) {
  const json doc = ParseJsonFile(path);
  std::map<int, std::vector<GtInfo>> out;
  ForEachId(JsonRef(doc, path.string()), "(im_id)", [&](int im_id, const JsonRef& list) {
    std::vector<GtInfo>& infos = out[im_id];
    for (size_t i = 0, n = list.ArraySize(); i < n; ++i) {
      const JsonRef e = list[i];
      GtInfo g;
      g.bbox_obj = ReadBox(e["bbox_obj"]);
      g.bbox_visib = ReadBox(e["bbox_visib"]);
      g.px_count_all = e["px_count_all"].Int();
      g.px_count_valid = e["px_count_valid"].Int();
      g.px_count_visib = e["px_count_visib"].Int();
      g.visib_fract = e["visib_fract"].Number();
      infos.push_back(g);
    }
  });
  return out;
}

// ---- models_info.json --------------------------------------------------------------------------

void WriteModelsInfo(const fs::path& path, const std::map<int, ModelInfo>& models) {
  WriteText(path, IdObjectText(models, [](const ModelInfo& m) {
              json j{{"diameter", m.diameter * kMmPerM},
                     {"min_x", m.min.x() * kMmPerM},
                     {"min_y", m.min.y() * kMmPerM},
                     {"min_z", m.min.z() * kMmPerM},
                     {"size_x", m.size.x() * kMmPerM},
                     {"size_y", m.size.y() * kMmPerM},
                     {"size_z", m.size.z() * kMmPerM}};
              if (!m.symmetries_discrete.empty()) {
                json list = json::array();
                for (const Eigen::Matrix4d& s : m.symmetries_discrete) list.push_back(Mat4Json(s));
                j["symmetries_discrete"] = list;
              }
              if (!m.symmetries_continuous.empty()) {
                json list = json::array();
                for (const ContinuousSymmetry& s : m.symmetries_continuous) {
                  list.push_back({{"axis", Vec3Json(s.axis, 1.0)},
                                  {"offset", Vec3Json(s.offset, kMmPerM)}});
                }
                j["symmetries_continuous"] = list;
              }
              return j;
            }));
}

std::map<int, ModelInfo> ReadModelsInfo(const fs::path& path) {
  const json doc = ParseJsonFile(path);
  std::map<int, ModelInfo> out;
  ForEachId(JsonRef(doc, path.string()), "(obj_id)", [&](int obj_id, const JsonRef& e) {
    ModelInfo m;
    m.diameter = e["diameter"].Number() / kMmPerM;
    m.min = Eigen::Vector3d(e["min_x"].Number(), e["min_y"].Number(), e["min_z"].Number()) / kMmPerM;
    m.size = Eigen::Vector3d(e["size_x"].Number(), e["size_y"].Number(), e["size_z"].Number()) / kMmPerM;
    if (auto sd = e.Find("symmetries_discrete")) {
      for (size_t i = 0, n = sd->ArraySize(); i < n; ++i) {
        const std::vector<double> v = (*sd)[i].Numbers(16);
        Eigen::Matrix4d s;
        for (int r = 0; r < 4; ++r)
          for (int c = 0; c < 4; ++c) s(r, c) = v[r * 4 + c] / (c == 3 && r < 3 ? kMmPerM : 1.0);
        m.symmetries_discrete.push_back(s);
      }
    }
    if (auto sc = e.Find("symmetries_continuous")) {
      for (size_t i = 0, n = sc->ArraySize(); i < n; ++i) {
        const JsonRef s = (*sc)[i];
        ContinuousSymmetry c;
        c.axis = ReadVec3(s["axis"], 1.0);
        c.offset = ReadVec3(s["offset"], 1.0 / kMmPerM);
        m.symmetries_continuous.push_back(c);
      }
    }
    out[obj_id] = m;
  });
  return out;
}

// ---- test_targets_bop19.json -------------------------------------------------------------------

void WriteTestTargets(const fs::path& path, const std::vector<TestTarget>& targets) {
  std::vector<json> elements;
  for (const TestTarget& t : targets) {
    elements.push_back({{"im_id", t.im_id},
                        {"inst_count", t.inst_count},
                        {"obj_id", t.obj_id},
                        {"scene_id", t.scene_id}});
  }
  WriteText(path, BopJsonListText(elements));
}

std::vector<TestTarget> ReadTestTargets(const fs::path& path) {
  const json doc = ParseJsonFile(path);
  const JsonRef root(doc, path.string());
  std::vector<TestTarget> out;
  for (size_t i = 0, n = root.ArraySize(); i < n; ++i) {
    const JsonRef e = root[i];
    TestTarget t;
    t.scene_id = e["scene_id"].Int();
    t.im_id = e["im_id"].Int();
    t.obj_id = e["obj_id"].Int();
    t.inst_count = e["inst_count"].Int();
    out.push_back(t);
  }
  return out;
}

// ---- scene folder ------------------------------------------------------------------------------

BopScene ReadBopSceneFolder(const fs::path& scene_dir) {
  BopScene scene;
  const std::string name = scene_dir.filename().empty() ? scene_dir.parent_path().filename().string()
                                                        : scene_dir.filename().string();
  if (!name.empty() && name.size() <= 9 && name.find_first_not_of("0123456789") == std::string::npos) {
    scene.scene_id = std::stoi(name);
  }
  scene.camera = ReadSceneCamera(scene_dir / "scene_camera.json");
  scene.gt = ReadSceneGt(scene_dir / "scene_gt.json");
  const fs::path info_path = scene_dir / "scene_gt_info.json";
  if (fs::exists(info_path)) {
    scene.gt_info = ReadSceneGtInfo(info_path);
    for (const auto& [im_id, infos] : scene.gt_info) {
      auto it = scene.gt.find(im_id);
      const size_t want = it == scene.gt.end() ? 0 : it->second.size();
      if (it == scene.gt.end() || infos.size() != want) {
        throw std::runtime_error(info_path.string() + ": \"" + std::to_string(im_id) + "\": expected " +
                                 std::to_string(want) + " entries as in scene_gt.json, got " +
                                 std::to_string(infos.size()));
      }
    }
    for (const auto& [im_id, poses] : scene.gt) {
      if (!scene.gt_info.count(im_id)) {
        throw std::runtime_error(info_path.string() + ": missing im_id \"" + std::to_string(im_id) +
                                 "\" that scene_gt.json has");
      }
    }
  }
  return scene;
}

// ---- BOP19 results CSV -------------------------------------------------------------------------

void WriteBopResults(const fs::path& path, const std::vector<BopPoseResult>& results) {
  std::string out = "scene_id,im_id,obj_id,score,R,t,time";
  for (const BopPoseResult& r : results) {
    out += "\n" + std::to_string(r.scene_id) + "," + std::to_string(r.im_id) + "," +
           std::to_string(r.obj_id) + "," + FormatDouble(r.score) + ",";
    for (int i = 0; i < 9; ++i) {
      out += (i ? " " : "") + FormatDouble(r.cam_from_model.rotation(i / 3, i % 3));
    }
    out += ",";
    for (int i = 0; i < 3; ++i) out += (i ? " " : "") + FormatDouble(r.cam_from_model.translation(i) * kMmPerM);
    out += "," + FormatDouble(r.time);
  }
  WriteText(path, out);  // bop_toolkit joins lines with "\n" and ends without one
}

std::vector<BopPoseResult> ReadBopResults(const fs::path& path) {
  if (!fs::exists(path)) throw std::runtime_error(path.string() + ": file not found");
  std::istringstream in(ReadFileBytes(path));
  std::vector<BopPoseResult> out;
  std::string line;
  int line_no = 0;
  while (std::getline(in, line)) {
    ++line_no;
    if (!line.empty() && line.back() == '\r') line.pop_back();
    if (Trim(line).empty()) continue;
    if (line_no == 1 && line.find("scene_id,im_id,obj_id,score,R,t,time") != std::string::npos) continue;
    const std::string where = path.string() + ":" + std::to_string(line_no);
    std::vector<std::string> fields;
    std::stringstream ss(line);
    std::string field;
    while (std::getline(ss, field, ',')) fields.push_back(field);
    if (!line.empty() && line.back() == ',') fields.push_back("");
    if (fields.size() != 7) {
      throw std::runtime_error(where + ": expected 7 comma-separated fields, got " +
                               std::to_string(fields.size()));
    }
    auto numbers = [&](const std::string& text, size_t n, const char* name) {
      std::vector<double> v;
      std::istringstream fs_(text);
      std::string tok;
      while (fs_ >> tok) {
        char* end = nullptr;
        errno = 0;
        const double d = std::strtod(tok.c_str(), &end);
        if (end == tok.c_str() || *end != '\0' || errno == ERANGE) {
          throw std::runtime_error(where + ": " + name + ": \"" + tok + "\" is not a number");
        }
        if (!std::isfinite(d))  // strtod reads "nan" and "inf"
          throw std::runtime_error(where + ": " + name + ": \"" + tok + "\" is not a finite number");
        v.push_back(d);
      }
      if (v.size() != n) {
        throw std::runtime_error(where + ": " + name + ": expected " + std::to_string(n) +
                                 " numbers, got " + std::to_string(v.size()));
      }
      return v;
    };
    auto integer = [&](const std::string& text, const char* name) {
      const std::string t = Trim(text);
      if (t.empty() || t.size() > 9 || t.find_first_not_of("0123456789") != std::string::npos) {
        throw std::runtime_error(where + ": " + name + ": expected a non-negative integer, got \"" + t + "\"");
      }
      return std::stoi(t);
    };
    BopPoseResult r;
    r.line = line_no;
    r.scene_id = integer(fields[0], "scene_id");
    r.im_id = integer(fields[1], "im_id");
    r.obj_id = integer(fields[2], "obj_id");
    r.score = numbers(fields[3], 1, "score")[0];
    const std::vector<double> R = numbers(fields[4], 9, "R");
    const std::vector<double> t = numbers(fields[5], 3, "t");
    r.time = numbers(fields[6], 1, "time")[0];
    for (int i = 0; i < 9; ++i) r.cam_from_model.rotation(i / 3, i % 3) = R[i];
    r.cam_from_model.translation = Eigen::Vector3d(t[0], t[1], t[2]) / kMmPerM;
    out.push_back(r);
  }
  return out;
}

}  // namespace gtforge
