#include "formats/scene_spec_json.h"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <map>
#include <sstream>
#include <stdexcept>
#include <vector>

#include "formats/atomic_file.h"

namespace gtforge {
namespace {

using nlohmann::json;
namespace fs = std::filesystem;

std::string Quote(const std::string& s) { return "\"" + s + "\""; }

// Ranges of the numbers that reach rays, poses and depth images (DESIGN.md §2: numbers from files
// are checked, with the range in the message).
constexpr double kMaxCoordinate = 1e5;                    // metres: positions, translations, sizes
constexpr double kMinFocal = 1e-2, kMaxFocal = 1e7;       // pixels: fx, fy
constexpr double kMaxPrincipal = 1e6;                     // pixels: |cx|, |cy|
constexpr double kMinScale = 1e-6, kMaxScale = 1e6;       // model scale factors
constexpr double kMinDepthScale = 1e-3, kMaxDepthScale = 1e3;  // mm per depth PNG unit
constexpr double kMaxIntensity = 1e6;

std::string Num(double v) {
  std::ostringstream os;
  os << v;
  return os.str();
}

// A spec value with its key path: JsonRef's checked getters plus the spec's own kinds of number
// (lengths and points in metres, colours, files relative to the spec).
class Node : public JsonRef {
 public:
  explicit Node(const JsonRef& ref) : JsonRef(ref) {}

  const json& j() const { return value(); }

  Node operator[](const char* key) const { return Node(JsonRef::operator[](key)); }
  Node At(size_t i) const { return Node(JsonRef::operator[](i)); }

  // Checks this is an object whose keys are all in `allowed`; suggests the nearest one.
  void Object(const std::vector<std::string>& allowed) const { ExpectKeys(allowed); }
  void Require(const char* key) const {
    if (!Has(key)) Fail("missing required key " + Quote(key));
  }

  double Double() const { return Number(); }
  double Double(double lo, double hi, bool lo_open, bool hi_open) const {
    const double v = Double();
    const bool ok = (lo_open ? v > lo : v >= lo) && (hi_open ? v < hi : v <= hi);
    if (!ok) Fail("must be in " + std::string(lo_open ? "(" : "[") + Num(lo) + ", " + Num(hi) +
                  (hi_open ? ")" : "]") + ", got " + Num(v));
    return v;
  }
  // A number in [lo, hi]: "expected a finite number in [lo, hi], got v". The bounds keep every
  // value that reaches a ray, a pose or a depth conversion far from float overflow.
  double InRange(double lo, double hi) const { return NumberIn(lo, hi); }
  double Positive() const {
    const double v = Double();
    if (!(v > 0)) Fail("must be > 0, got " + Num(v));
    return v;
  }
  double NonNegative() const {
    const double v = Double();
    if (!(v >= 0)) Fail("must be >= 0, got " + Num(v));
    return v;
  }
  int Int(long long lo, long long hi) const { return IntIn(lo, hi); }
  size_t Array() const { return ArraySize(); }
  Eigen::Vector2d Vec2() const {
    const auto v = Numbers(2);
    return {v[0], v[1]};
  }
  // A point or offset in metres, each coordinate within +-kMaxCoordinate.
  Eigen::Vector3d Vec3() const {
    Numbers(3);
    Eigen::Vector3d v;
    for (int i = 0; i < 3; ++i) v[i] = At(i).InRange(-kMaxCoordinate, kMaxCoordinate);
    return v;
  }
  // Two sizes in metres, each in (0, kMaxCoordinate].
  Eigen::Vector2d PositiveVec2() const {
    const Eigen::Vector2d v = Vec2();
    for (int i = 0; i < 2; ++i) At(i).Length();
    return v;
  }
  // A length in metres in (0, kMaxCoordinate].
  double Length() const {
    Positive();
    return InRange(0, kMaxCoordinate);
  }
  Eigen::Vector3f Color() const {
    Numbers(3);
    Eigen::Vector3f c;
    for (int i = 0; i < 3; ++i) c[i] = static_cast<float>(At(i).Double(0, 1, false, false));
    return c;
  }
  // A file path, resolved against `base` and checked to exist.
  std::string File(const fs::path& base) const {
    const std::string s = String();
    if (s.empty()) Fail("expected a file path, got \"\"");
    fs::path p(s);
    if (p.is_relative()) p = base / p;
    p = fs::absolute(p).lexically_normal();
    std::error_code ec;
    if (!fs::is_regular_file(p, ec)) Fail("file not found: " + p.string());
    return p.string();
  }
};

constexpr double kRotationTolerance = 1e-4;

// {key:[16] row-major 4x4} or {R:[9] row-major, t:[3] metres}.
Rigid3 ParsePose(const Node& n, const char* matrix_key) {
  const bool has_m = n.Has(matrix_key), has_rt = n.Has("R") || n.Has("t");
  if (has_m == has_rt)
    n.Fail(std::string("give either ") + matrix_key + " (16 numbers, row-major 4x4) or R (9) and t (3)");
  Eigen::Matrix3d r;
  Eigen::Vector3d t;
  std::string rot_path;
  if (has_m) {
    const Node m = n[matrix_key];
    const auto v = m.Numbers(16);
    for (int i = 0; i < 3; ++i) {
      for (int k = 0; k < 3; ++k) r(i, k) = v[4 * i + k];
      t[i] = m.At(4 * i + 3).InRange(-kMaxCoordinate, kMaxCoordinate);
    }
    if (v[12] != 0 || v[13] != 0 || v[14] != 0 || v[15] != 1)
      m.Fail("last row must be [0, 0, 0, 1], got [" + Num(v[12]) + ", " + Num(v[13]) + ", " +
             Num(v[14]) + ", " + Num(v[15]) + "]");
    rot_path = matrix_key;
  } else {
    n.Require("R");
    n.Require("t");
    const auto v = n["R"].Numbers(9);
    for (int i = 0; i < 9; ++i) r(i / 3, i % 3) = v[i];
    t = n["t"].Vec3();
    rot_path = "R";
  }
  const double err = RotationError(r);
  if (!(err <= kRotationTolerance))
    n[rot_path.c_str()].Fail("rotation is not orthonormal with det +1 (error " + Num(err) +
                             ", tolerance " + Num(kRotationTolerance) + ")");
  return {r, t};
}

PinholeCamera ParseCamera(const Node& n) {
  n.Object({"K", "fx", "fy", "cx", "cy", "fov_deg", "width", "height"});
  n.Require("width");
  n.Require("height");
  const int width = n["width"].Int(1, 65535), height = n["height"].Int(1, 65535);
  const bool has_k = n.Has("K"), has_fov = n.Has("fov_deg");
  const bool has_f = n.Has("fx") || n.Has("fy") || n.Has("cx") || n.Has("cy");
  if (has_k + has_fov + has_f != 1)
    n.Fail("give exactly one of K (9 numbers, row-major), fx+fy+cx+cy, or fov_deg");
  PinholeCamera cam;
  if (has_k) {
    const Node k = n["K"];
    const auto v = k.Numbers(9);
    if (!(v[0] > 0)) k.At(0).Fail("fx must be > 0, got " + Num(v[0]));
    if (!(v[4] > 0)) k.At(4).Fail("fy must be > 0, got " + Num(v[4]));
    for (int i : {0, 4}) k.At(i).InRange(kMinFocal, kMaxFocal);            // fx, fy
    for (int i : {2, 5}) k.At(i).InRange(-kMaxPrincipal, kMaxPrincipal);  // cx, cy
    if (v[1] != 0) k.At(1).Fail("skew must be 0, got " + Num(v[1]));
    if (v[3] != 0 || v[6] != 0 || v[7] != 0 || v[8] != 1)
      k.Fail("expected [fx, 0, cx, 0, fy, cy, 0, 0, 1]");
    Eigen::Matrix3d km;
    for (int i = 0; i < 9; ++i) km(i / 3, i % 3) = v[i];
    cam = PinholeCamera::FromK(km, width, height);
  } else if (has_f) {
    for (const char* key : {"fx", "fy", "cx", "cy"}) n.Require(key);
    Eigen::Matrix3d km;
    for (const char* key : {"fx", "fy"}) {
      n[key].Positive();
      n[key].InRange(kMinFocal, kMaxFocal);
    }
    for (const char* key : {"cx", "cy"}) n[key].InRange(-kMaxPrincipal, kMaxPrincipal);
    km << n["fx"].Double(), 0, n["cx"].Double(), 0, n["fy"].Double(), n["cy"].Double(), 0, 0, 1;
    cam = PinholeCamera::FromK(km, width, height);
  } else {
    n["fov_deg"].Double(0, 180, true, true);
    const double fov = n["fov_deg"].InRange(1e-3, 180 - 1e-3);
    cam = PinholeCamera::FromHorizontalFov(fov * M_PI / 180.0, width, height);
  }
  try {
    cam.Check();
  } catch (const std::invalid_argument& e) {
    n.Fail(e.what());
  }
  return cam;
}

double Elevation(const Node& n) { return n.Double(0, 90, true, false); }

CameraSpec ParseCameras(const Node& n) {
  CameraSpec c;
  if (!n.j().is_object()) n.Expected("an object");
  n.Require("type");
  const Node type = n["type"];
  const std::string t = type.String();
  if (t == "explicit") {
    n.Object({"type", "poses"});
    c.mode = CameraMode::kExplicit;
    n.Require("poses");
    const Node poses = n["poses"];
    const size_t count = poses.Array();
    if (count == 0) poses.Fail("explicit cameras need at least 1 pose, got 0");
    for (size_t i = 0; i < count; ++i) {
      const Node p = poses.At(i);
      p.Object({"cam_from_world", "R", "t"});
      c.cam_from_world.push_back(ParsePose(p, "cam_from_world"));
    }
    return c;
  }
  if (t == "orbit") {
    n.Object({"type", "radius", "elevation_deg", "target", "jitter_deg"});
    c.mode = CameraMode::kOrbit;
    if (n.Has("radius")) c.radius = n["radius"].Length();
    if (n.Has("elevation_deg")) c.elevation_deg = Elevation(n["elevation_deg"]);
  } else if (t == "hemisphere") {
    n.Object({"type", "distance", "elevation_deg", "target", "jitter_deg"});
    c.mode = CameraMode::kHemisphere;
    if (n.Has("distance")) {
      const Node d = n["distance"];
      c.distance = d.PositiveVec2();
      if (c.distance[0] > c.distance[1])
        d.Fail("min must be <= max, got [" + Num(c.distance[0]) + ", " + Num(c.distance[1]) + "]");
    }
    if (n.Has("elevation_deg")) {
      const Node e = n["elevation_deg"];
      e.Numbers(2);
      c.elevation_range_deg = {Elevation(e.At(0)), Elevation(e.At(1))};
      if (c.elevation_range_deg[0] > c.elevation_range_deg[1])
        e.Fail("min must be <= max, got [" + Num(c.elevation_range_deg[0]) + ", " +
               Num(c.elevation_range_deg[1]) + "]");
    }
  } else {
    std::string best = "explicit";
    for (const char* name : {"orbit", "hemisphere"})
      if (EditDistance(t, name) < EditDistance(t, best)) best = name;
    type.Fail("unknown camera type " + Quote(t) + " (did you mean " + Quote(best) +
              "? valid types: explicit, orbit, hemisphere)");
  }
  if (n.Has("target")) c.target = n["target"].Vec3();
  if (n.Has("jitter_deg")) c.jitter_deg = n["jitter_deg"].Double(0, 90, false, true);
  return c;
}


// A [lo, hi] range inside [min, max].
Eigen::Vector2d Range(const Node& n, double min, double max) {
  n.Numbers(2);
  const Eigen::Vector2d r(n.At(0).InRange(min, max), n.At(1).InRange(min, max));
  if (r[0] > r[1]) n.Fail("min must be <= max, got [" + Num(r[0]) + ", " + Num(r[1]) + "]");
  return r;
}

MaterialSpec ParseMaterial(const Node& n) {
  n.Object({"base_color", "roughness", "metallic", "specular", "color_jitter", "roughness_range",
            "metallic_range"});
  MaterialSpec m;
  if (n.Has("base_color")) m.base_color = n["base_color"].Color();
  if (n.Has("roughness")) m.roughness = n["roughness"].InRange(0, 1);
  if (n.Has("metallic")) m.metallic = n["metallic"].InRange(0, 1);
  if (n.Has("specular")) m.specular = n["specular"].InRange(0, 1);
  if (n.Has("color_jitter")) m.color_jitter = n["color_jitter"].InRange(0, 1);
  if (n.Has("roughness_range")) m.roughness_range = Range(n["roughness_range"], 0, 1);
  if (n.Has("metallic_range")) m.metallic_range = Range(n["metallic_range"], 0, 1);
  if (m.roughness && m.roughness_range) n.Fail("give roughness or roughness_range, not both");
  if (m.metallic && m.metallic_range) n.Fail("give metallic or metallic_range, not both");
  return m;
}

// A unit direction from 3 numbers (not all 0).
Eigen::Vector3d Direction(const Node& n) {
  const Eigen::Vector3d v = n.Vec3();
  if (!(v.norm() > 1e-9)) n.Fail("expected a non-zero direction, got [0, 0, 0]");
  return v.normalized();
}

LightSpec ParseLight(const Node& l) {
  LightSpec light;
  std::string type = "point";
  if (l.Has("type")) {
    type = l["type"].String();
    if (type == "point") light.type = LightType::kPoint;
    else if (type == "spot") light.type = LightType::kSpot;
    else if (type == "quad") light.type = LightType::kQuad;
    else l["type"].Fail("unknown light type " + Quote(type) + " (valid types: point, spot, quad)");
  }
  std::vector<std::string> keys = {"type", "position", "intensity", "color", "intensity_range", "color_jitter",
                                   "position_jitter"};
  if (light.type != LightType::kPoint) keys.push_back("direction");
  if (light.type == LightType::kSpot) keys.insert(keys.end(), {"cone_deg", "falloff_deg"});
  if (light.type == LightType::kQuad) keys.push_back("size");
  l.Object(keys);
  if (l.Has("position")) light.position = l["position"].Vec3();
  if (l.Has("intensity")) {
    l["intensity"].NonNegative();
    light.intensity = l["intensity"].InRange(0, kMaxIntensity);
  }
  if (l.Has("color")) light.color = l["color"].Color();
  if (l.Has("intensity_range")) light.intensity_range = Range(l["intensity_range"], 0, kMaxIntensity);
  if (l.Has("intensity") && l.Has("intensity_range")) l.Fail("give intensity or intensity_range, not both");
  if (l.Has("color_jitter")) light.color_jitter = l["color_jitter"].InRange(0, 1);
  if (l.Has("position_jitter")) {
    const Node j = l["position_jitter"];
    j.Numbers(3);
    for (int i = 0; i < 3; ++i) light.position_jitter[i] = j.At(i).InRange(0, kMaxCoordinate);
  }
  if (l.Has("direction")) light.direction = Direction(l["direction"]);
  if (l.Has("cone_deg")) light.cone_deg = l["cone_deg"].Double(0, 90, true, false);
  if (l.Has("falloff_deg")) light.falloff_deg = l["falloff_deg"].Double(0, 90, false, false);
  if (light.type == LightType::kSpot && light.falloff_deg > light.cone_deg)
    l.Fail("falloff_deg must be <= cone_deg, got " + Num(light.falloff_deg) + " > " + Num(light.cone_deg));
  if (l.Has("size")) light.size = l["size"].PositiveVec2();
  return light;
}

// An equirect .exr / .hdr radiance map (its texels are checked when the renderer loads it).
std::string RadianceMapFile(const Node& n, const fs::path& base_dir) {
  const std::string path = n.File(base_dir);
  std::string ext = fs::path(path).extension().string();
  std::transform(ext.begin(), ext.end(), ext.begin(), [](unsigned char c) { return std::tolower(c); });
  if (ext != ".exr" && ext != ".hdr") n.Fail("expected an equirect .exr or .hdr file, got " + Quote(ext));
  return path;
}

void ParseEnvironment(const Node& e, const fs::path& base_dir, EnvironmentSpec& env) {
  e.Object({"color", "map", "maps", "intensity", "intensity_range", "rotation_deg", "rotation_deg_range"});
  if (e.Has("color") + e.Has("map") + e.Has("maps") > 1) e.Fail("give one of color, map or maps");
  if (e.Has("intensity") && e.Has("intensity_range")) e.Fail("give intensity or intensity_range, not both");
  if (e.Has("rotation_deg") && e.Has("rotation_deg_range")) e.Fail("give rotation_deg or rotation_deg_range, not both");
  if (e.Has("color")) {
    const Node c = e["color"];
    c.Numbers(3);
    Eigen::Vector3f v;
    for (int i = 0; i < 3; ++i) v[i] = static_cast<float>(c.At(i).InRange(0, kMaxIntensity));
    env.color = v;
  }
  if (e.Has("map")) env.maps = {RadianceMapFile(e["map"], base_dir)};
  if (e.Has("maps")) {
    const Node maps = e["maps"];
    if (maps.Array() == 0) maps.Fail("expected at least one map, got []");
    for (size_t i = 0; i < maps.Array(); ++i) env.maps.push_back(RadianceMapFile(maps.At(i), base_dir));
  }
  if (e.Has("intensity")) env.intensity = e["intensity"].InRange(0, kMaxIntensity);
  if (e.Has("intensity_range")) env.intensity_range = Range(e["intensity_range"], 0, kMaxIntensity);
  if (e.Has("rotation_deg")) env.rotation_deg = e["rotation_deg"].InRange(-360, 360);
  if (e.Has("rotation_deg_range")) {
    if (env.maps.empty()) e["rotation_deg_range"].Fail("needs map or maps (a uniform environment has no rotation)");
    env.rotation_deg_range = Range(e["rotation_deg_range"], -360, 360);
  }
}

void ParseRender(const Node& n, const fs::path& base_dir, RenderSpec& r) {
  const std::vector<std::string> path_keys = {"spp", "max_bounces", "exposure", "clamp", "denoise",
                                              "environment", "lens", "sensor_noise"};
  std::vector<std::string> keys = {"mode", "supersample", "normals", "depth_exr"};
  keys.insert(keys.end(), path_keys.begin(), path_keys.end());
  n.Object(keys);
  if (n.Has("mode")) {
    const std::string mode = n["mode"].String();
    if (mode == "fast") r.mode = RenderMode::kFast;
    else if (mode == "path") r.mode = RenderMode::kPath;
    else n["mode"].Fail("unknown render mode " + Quote(mode) + " (valid modes: fast, path)");
  }
  if (r.mode == RenderMode::kFast) {
    for (const std::string& key : path_keys)
      if (n.Has(key.c_str())) n[key.c_str()].Fail("needs \"mode\": \"path\"");
  } else if (n.Has("supersample")) {
    n["supersample"].Fail("is for mode fast; mode path anti-aliases through spp");
  }
  if (n.Has("supersample")) r.supersample = n["supersample"].Int(1, 8);
  if (n.Has("normals")) r.normals = n["normals"].Bool();
  if (n.Has("depth_exr")) r.depth_exr = n["depth_exr"].Bool();
  if (n.Has("spp")) r.spp = n["spp"].Int(1, 65536);
  if (n.Has("max_bounces")) r.max_bounces = n["max_bounces"].Int(0, 64);
  if (n.Has("exposure")) r.exposure = n["exposure"].InRange(-20, 20);
  if (n.Has("clamp")) r.clamp = n["clamp"].InRange(0, kMaxIntensity);
  if (n.Has("denoise")) r.denoise = n["denoise"].Bool();
  if (n.Has("lens")) {  // both keys: a lens without a focus is not a choice anyone makes
    const Node l = n["lens"];
    l.Object({"aperture_radius", "focus_distance"});
    l.Require("aperture_radius");
    l.Require("focus_distance");
    r.lens_radius = l["aperture_radius"].Double(0, 1, false, true);
    r.focus_distance = l["focus_distance"].Double(0, 1e4, true, true);
  }
  if (n.Has("sensor_noise")) {
    const Node sn = n["sensor_noise"];
    sn.Object({"read", "shot"});
    if (sn.Has("read")) r.noise_read = sn["read"].Double(0, 1, false, false);
    if (sn.Has("shot")) r.noise_shot = sn["shot"].Double(0, 1, false, false);
  }
  if (n.Has("environment")) ParseEnvironment(n["environment"], base_dir, r.environment);
}

}  // namespace

SceneSpec ParseSceneSpecJson(const json& spec, const fs::path& base_dir,
                             const std::string& source_name) {
  SceneSpec s;
  s.source = source_name;
  const Node root(JsonRef(spec, s.source));
  root.Object({"seed", "scenes", "frames_per_scene", "split", "camera", "depth_scale", "models",
               "distractors", "support", "objects", "placement", "cameras", "lights", "ambient",
               "background", "render"});
  if (root.Has("seed")) {
    const Node n = root["seed"];
    if (!n.j().is_number_unsigned()) n.Expected("a non-negative integer");
    s.seed = n.j().get<uint64_t>();
  }
  if (root.Has("scenes")) s.num_scenes = root["scenes"].Int(1, 999999);
  if (root.Has("split")) {
    const Node n = root["split"];
    s.split = n.String();
    const bool ok = !s.split.empty() && std::all_of(s.split.begin(), s.split.end(), [](char ch) {
      return std::isalnum(static_cast<unsigned char>(ch)) || ch == '_' || ch == '-';
    });
    if (!ok) n.Fail("expected a folder name of letters, digits, '_' or '-', got " + DescribeJson(n.j()));
  }
  root.Require("camera");
  s.camera = ParseCamera(root["camera"]);
  if (root.Has("render")) ParseRender(root["render"], base_dir, s.render);
  const bool path_mode = s.render.mode == RenderMode::kPath;
  const auto material = [&](const Node& n) {
    if (!path_mode) n.Fail("materials need \"render\": {\"mode\": \"path\"}");
    return ParseMaterial(n);
  };
  if (root.Has("depth_scale")) {
    root["depth_scale"].Positive();
    s.depth_scale = root["depth_scale"].InRange(kMinDepthScale, kMaxDepthScale);
  }

  // models
  root.Require("models");
  const Node models = root["models"];
  if (models.Array() == 0) models.Fail("at least one model is required, got []");
  std::map<int, size_t> model_index;
  for (size_t i = 0; i < models.j().size(); ++i) {
    const Node m = models.At(i);
    m.Object({"obj_id", "path", "scale", "scannet_label", "material"});
    m.Require("obj_id");
    m.Require("path");
    ModelSpec ms;
    const Node id = m["obj_id"];
    ms.obj_id = id.Int(1, 999999);
    const auto [it, fresh] = model_index.emplace(ms.obj_id, i);
    if (!fresh)
      id.Fail("duplicate obj_id " + std::to_string(ms.obj_id) + " (also models[" +
              std::to_string(it->second) + "])");
    ms.path = m["path"].File(base_dir);
    if (m.Has("scale")) {
      m["scale"].Positive();
      ms.scale = m["scale"].InRange(kMinScale, kMaxScale);
    }
    if (m.Has("scannet_label")) {
      ms.scannet_label = m["scannet_label"].String();
      if (ms.scannet_label.empty()) m["scannet_label"].Fail("expected a ScanNet raw category, got \"\"");
    }
    if (m.Has("material")) ms.material = material(m["material"]);
    s.models.push_back(ms);
  }
  std::string model_ids;
  for (const auto& [id, index] : model_index) model_ids += (model_ids.empty() ? "" : ", ") + std::to_string(id);
  const auto check_model_id = [&](const Node& n) {
    const int id = n.Int(1, 999999);
    if (!model_index.count(id))
      n.Fail("obj_id " + std::to_string(id) + " is not in models (valid: " + model_ids + ")");
    return id;
  };

  if (root.Has("distractors")) {
    const Node ds = root["distractors"];
    for (size_t i = 0; i < ds.Array(); ++i) {
      const Node d = ds.At(i);
      d.Object({"path", "scale", "material"});
      d.Require("path");
      DistractorSpec dspec;
      dspec.path = d["path"].File(base_dir);
      if (d.Has("scale")) {
        d["scale"].Positive();
        dspec.scale = d["scale"].InRange(kMinScale, kMaxScale);
      }
      if (d.Has("material")) dspec.material = material(d["material"]);
      s.distractors.push_back(dspec);
    }
  }

  if (root.Has("support")) {
    const Node n = root["support"];
    if (n.j().is_null() || (n.j().is_boolean() && !n.j().get<bool>())) {
      s.has_support = false;
    } else if (!n.j().is_boolean()) {  // true keeps the defaults
      n.Object({"visible", "size", "color", "texture", "material"});
      if (n.Has("visible")) s.support.visible = n["visible"].Bool();
      if (n.Has("size")) s.support.size = n["size"].PositiveVec2();
      if (n.Has("color")) s.support.color = n["color"].Color();
      if (n.Has("texture")) s.support.texture = n["texture"].File(base_dir);
      if (n.Has("material")) s.support.material = material(n["material"]);
    }
  }

  if (root.Has("objects")) {
    const Node os = root["objects"];
    for (size_t i = 0; i < os.Array(); ++i) {
      const Node o = os.At(i);
      o.Object({"obj_id", "world_from_model", "R", "t"});
      o.Require("obj_id");
      ObjectPose op;
      op.obj_id = check_model_id(o["obj_id"]);
      op.world_from_model = ParsePose(o, "world_from_model");
      s.objects.push_back(op);
    }
  }

  if (root.Has("placement")) {
    const Node n = root["placement"];
    n.Object({"count", "obj_ids", "num_distractors", "area", "min_gap", "max_tries"});
    PlacementSpec& p = s.placement;
    if (n.Has("count")) p.count = n["count"].Int(0, 10000);
    if (n.Has("obj_ids")) {
      const Node ids = n["obj_ids"];
      for (size_t i = 0; i < ids.Array(); ++i) p.obj_ids.push_back(check_model_id(ids.At(i)));
    }
    if (n.Has("num_distractors")) {
      const Node nd = n["num_distractors"];
      p.num_distractors = nd.Int(0, 10000);
      if (p.num_distractors > 0 && s.distractors.empty())
        nd.Fail("must be 0 when no distractors are listed, got " + std::to_string(p.num_distractors));
    }
    if (n.Has("area")) p.area = n["area"].PositiveVec2();
    if (n.Has("min_gap")) {
      n["min_gap"].NonNegative();
      p.min_gap = n["min_gap"].InRange(0, kMaxCoordinate);
    }
    if (n.Has("max_tries")) p.max_tries = n["max_tries"].Int(1, 100000000);
  }

  if (root.Has("cameras")) s.cameras = ParseCameras(root["cameras"]);
  if (s.cameras.mode == CameraMode::kExplicit) {
    const int poses = static_cast<int>(s.cameras.cam_from_world.size());
    if (root.Has("frames_per_scene")) {
      const Node f = root["frames_per_scene"];
      if (f.Int(1, 999999) != poses)
        f.Fail("must equal the number of explicit camera poses (" + std::to_string(poses) +
               "), got " + std::to_string(f.Int(1, 999999)) + "; leave it out");
    }
    s.frames_per_scene = poses;
  } else if (root.Has("frames_per_scene")) {
    s.frames_per_scene = root["frames_per_scene"].Int(1, 999999);
  }

  if (root.Has("lights")) {
    const Node ls = root["lights"];
    for (size_t i = 0; i < ls.Array(); ++i) {
      s.lights.push_back(ParseLight(ls.At(i)));
      if (!path_mode && s.lights.back().type != LightType::kPoint)
        ls.At(i)["type"].Fail("spot and quad lights need \"render\": {\"mode\": \"path\"}");
      if (!path_mode && ls.At(i).Has("color"))
        ls.At(i)["color"].Fail("light colours need \"render\": {\"mode\": \"path\"}");
      for (const char* key : {"intensity_range", "color_jitter", "position_jitter"})
        if (!path_mode && ls.At(i).Has(key)) ls.At(i)[key].Fail("light randomisation needs \"render\": {\"mode\": \"path\"}");
    }
  } else {
    s.lights.push_back(LightSpec{});  // no "lights" key: one default light
  }
  if (root.Has("ambient")) s.ambient = root["ambient"].Double(0, 1, false, false);

  if (root.Has("background")) {
    const Node n = root["background"];
    n.Object({"color", "images"});
    if (n.Has("color")) s.background.color = n["color"].Color();
    if (n.Has("images")) {
      const Node imgs = n["images"];
      for (size_t i = 0; i < imgs.Array(); ++i) s.background.images.push_back(imgs.At(i).File(base_dir));
    }
  }
  return s;
}

SceneSpec ParseSceneSpec(const fs::path& spec_file) {
  const std::string source = spec_file.string();
  std::error_code ec;
  if (!fs::is_regular_file(spec_file, ec)) throw std::runtime_error(source + ": cannot open the scene spec");
  const json j = ParseJsonText(ReadFileBytes(spec_file), source, /*ignore_comments=*/true);
  fs::path base = spec_file.parent_path();
  if (base.empty()) base = ".";
  return ParseSceneSpecJson(j, fs::absolute(base), source);
}

}  // namespace gtforge
