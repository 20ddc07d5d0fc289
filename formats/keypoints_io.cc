#include "formats/keypoints_io.h"

#include <cstdio>
#include <nlohmann/json.hpp>

#include "formats/atomic_file.h"
#include "formats/json_reader.h"

namespace gtforge {

namespace {

nlohmann::json Mm(const Eigen::Vector3f& p) {
  return nlohmann::json::array({p.x() * 1000.0, p.y() * 1000.0, p.z() * 1000.0});
}

Eigen::Vector3f FromMm(const JsonRef& ref) {
  const std::vector<double> v = ref.Numbers(3);
  return Eigen::Vector3f(static_cast<float>(v[0] / 1000.0), static_cast<float>(v[1] / 1000.0),
                         static_cast<float>(v[2] / 1000.0));
}

}  // namespace

void WriteKeypointsJson(const std::filesystem::path& path, const std::map<int, ModelKeypoints>& models) {
  nlohmann::json root = nlohmann::json::object();
  for (const auto& [obj_id, m] : models) {
    nlohmann::json fps = nlohmann::json::array(), corners = nlohmann::json::array();
    for (const auto& p : m.fps) fps.push_back(Mm(p));
    for (const auto& p : m.corners) corners.push_back(Mm(p));
    root[std::to_string(obj_id)] = {
        {"obj_id", obj_id},
        {"k", m.fps.size()},
        {"source", KeypointSourceName(m.source)},
        {"point_count", m.point_count},
        {"surface_samples", m.surface_samples},
        {"seed", m.seed},
        {"fps_indices", m.fps_indices},
        {"fps_mm", fps},
        {"centre_mm", Mm(m.centre)},
        {"corners_mm", corners},
        {"corner_order", "pvnet"},
    };
  }
  // nlohmann sorts keys as strings ("10" before "2"); list members in numeric obj_id order.
  std::string text = "{";
  bool first = true;
  for (const auto& [obj_id, m] : models) {
    (void)m;
    const std::string key = std::to_string(obj_id);
    text += (first ? "\n  \"" : ",\n  \"") + key + "\": " + root[key].dump();
    first = false;
  }
  text += first ? "}\n" : "\n}\n";
  WriteFileAtomic(path, text);
}

std::map<int, ModelKeypoints> ReadKeypointsJson(const std::filesystem::path& path) {
  const nlohmann::json j = ParseJsonFile(path);
  const JsonRef root(j, path.string());
  root.ExpectObject();
  std::map<int, ModelKeypoints> out;
  for (const auto& [key, ref] : root.Items()) {
    const int obj_id = ParseIdKey(root, key, "obj_id");
    ModelKeypoints m;
    const std::string source = ref["source"].String();
    if (source == "vertices") m.source = KeypointSource::kVertices;
    else if (source == "surface") m.source = KeypointSource::kSurface;
    else ref["source"].Fail("expected \"vertices\" or \"surface\", got \"" + source + "\"");
    m.point_count = ref["point_count"].Int();
    m.surface_samples = ref["surface_samples"].Int();
    m.seed = static_cast<unsigned long long>(ref["seed"].Number());
    const int k = ref["k"].Int();
    m.fps_indices = ref["fps_indices"].Ints(k);
    const JsonRef fps = ref["fps_mm"];
    if (fps.ArraySize() != static_cast<size_t>(k)) fps.Fail("expected " + std::to_string(k) + " points");
    for (int i = 0; i < k; ++i) m.fps.push_back(FromMm(fps[i]));
    m.centre = FromMm(ref["centre_mm"]);
    const JsonRef corners = ref["corners_mm"];
    if (corners.ArraySize() != 8) corners.Fail("expected 8 corners");
    for (size_t i = 0; i < 8; ++i) m.corners[i] = FromMm(corners[i]);
    if (ref["corner_order"].String() != "pvnet") ref["corner_order"].Fail("expected \"pvnet\"");
    out[obj_id] = m;
  }
  return out;
}

std::string PointsText(const std::vector<Eigen::Vector3f>& points, double scale) {
  std::string text;
  char line[128];
  for (const auto& p : points) {
    std::snprintf(line, sizeof line, "%.18e %.18e %.18e\n", p.x() * scale, p.y() * scale, p.z() * scale);
    text += line;
  }
  return text;
}

void WritePointsText(const std::filesystem::path& path, const std::vector<Eigen::Vector3f>& points,
                     double scale) {
  WriteFileAtomic(path, PointsText(points, scale));
}

}  // namespace gtforge
