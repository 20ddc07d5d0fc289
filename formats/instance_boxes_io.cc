#include "formats/instance_boxes_io.h"

#include <nlohmann/json.hpp>

#include "formats/npy.h"

namespace gtforge {

namespace {

std::vector<double> Vec(const Eigen::Vector3d& v) { return {v.x(), v.y(), v.z()}; }

std::vector<double> RowMajor(const Eigen::Matrix3d& m) {
  std::vector<double> out;
  for (int r = 0; r < 3; ++r)
    for (int c = 0; c < 3; ++c) out.push_back(m(r, c));
  return out;
}

std::string F8(size_t cols, const std::vector<double>& v) {
  static const double dummy = 0;
  return EncodeNpy(NpyDtype::kF8, {v.size() / cols, cols}, v.empty() ? &dummy : v.data(), v.size() * sizeof(double));
}

}  // namespace

std::vector<std::string> InstanceBoxFileSuffixes() {
  return {"_boxes.json", "_aabb.npy", "_upright.npy", "_obb.npy"};
}

std::vector<std::pair<std::string, std::string>> EncodeInstanceBoxFiles(const InstanceBoxSet& set,
                                                                        const InstanceBoxSource& source) {
  nlohmann::ordered_json instances = nlohmann::ordered_json::array();
  std::vector<double> aabb, upright, obb;
  for (const InstanceBox& b : set.boxes) {
    const std::vector<double> ac(b.aabb.centre.begin(), b.aabb.centre.end()), as(b.aabb.size.begin(), b.aabb.size.end());
    nlohmann::ordered_json j = {{"instance", b.instance}, {"label", b.label}};
    if (auto it = source.raw_labels.find(b.instance); it != source.raw_labels.end()) j["raw_label"] = it->second;
    j["points"] = b.points;
    j["label_points"] = b.label_points;
    j["aabb"] = {{"centre", ac}, {"size", as}};
    j["upright"] = {{"centre", Vec(b.upright.centre)}, {"size", Vec(b.upright.size)}, {"yaw", b.upright.yaw}};
    j["obb"] = {{"centre", Vec(b.obb.centre)}, {"size", Vec(b.obb.size)}, {"rotation", RowMajor(b.obb.rotation)}};
    instances.push_back(std::move(j));
    const double label = static_cast<double>(b.label);
    aabb.insert(aabb.end(), ac.begin(), ac.end());
    aabb.insert(aabb.end(), as.begin(), as.end());
    aabb.push_back(label);
    for (const Eigen::Vector3d* v : {&b.upright.centre, &b.upright.size}) upright.insert(upright.end(), v->data(), v->data() + 3);
    upright.push_back(b.upright.yaw);
    upright.push_back(label);
    for (const Eigen::Vector3d* v : {&b.obb.centre, &b.obb.size}) obb.insert(obb.end(), v->data(), v->data() + 3);
    const std::vector<double> r = RowMajor(b.obb.rotation);
    obb.insert(obb.end(), r.begin(), r.end());
  }
  const nlohmann::ordered_json doc = {{"source", source.source}, {"frame", source.frame}, {"instances", instances}};
  const std::vector<std::string> suffix = InstanceBoxFileSuffixes();
  return {{suffix[0], doc.dump(1) + "\n"}, {suffix[1], F8(7, aabb)}, {suffix[2], F8(8, upright)}, {suffix[3], F8(15, obb)}};
}

}  // namespace gtforge
