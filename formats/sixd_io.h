// SIXD 2017 (legacy, YAML) annotation files (DESIGN.md §3.1), in the layout sixd_toolkit's
// yaml.dump(..., width=10000) produced: maps of scalars in flow style (`{cx: 325.26, ...}`),
// lists of numbers in flow style (`cam_K: [572.41, 0.0, ...]`), nested maps in block style.
// Numbers are written as the shortest text that reads back exactly (sixd_toolkit's own writer
// used "%.8f"; any YAML reader accepts both); floats always carry a "." so PyYAML reads floats.
// Memory holds metres, the files millimetres. Readers parse any YAML with yaml-cpp; the writers
// stay hand-made so the files keep sixd_toolkit's layout byte for byte (yaml-cpp's emitter has
// its own spacing and float format).
#pragma once

#include <array>
#include <filesystem>
#include <map>
#include <nlohmann/json.hpp>
#include <string>
#include <string_view>
#include <vector>

#include "libdata/bop.h"

namespace gtforge {

// gt.yml as read: poses plus SIXD's obj_bb ([x, y, w, h]) per annotation, same order.
struct SixdGt {
  std::map<int, std::vector<GtPose>> poses;
  std::map<int, std::vector<std::array<int, 4>>> obj_bb;
};

// camera.yml: {cx, cy, depth_scale, fx, fy, height, width}; depth_scale optional when reading.
void WriteSixdCamera(const std::filesystem::path& path, const BopCamera& camera);
BopCamera ReadSixdCamera(const std::filesystem::path& path);

// models_info.yml: per obj_id {diameter, min_x.., size_x..} in mm. SIXD has no symmetries:
// they are not written and read back empty.
void WriteSixdModelsInfo(const std::filesystem::path& path, const std::map<int, ModelInfo>& models);
std::map<int, ModelInfo> ReadSixdModelsInfo(const std::filesystem::path& path);

// info.yml: per im_id cam_K, cam_R_w2c / cam_t_w2c (mm, when set), depth_scale (optional when
// reading, default 1; extra keys such as view_level are ignored).
void WriteSixdInfo(const std::filesystem::path& path, const std::map<int, FrameCamera>& cameras);
std::map<int, FrameCamera> ReadSixdInfo(const std::filesystem::path& path);

// gt.yml: per im_id a list of {cam_R_m2c, cam_t_m2c (mm), obj_bb, obj_id}. obj_bb is taken from
// GtInfo::bbox_obj, the box of the whole projected model as SIXD's format doc defines it ("2D
// bounding box of projection of the 3D object model at the ground truth pose"); it is
// [-1,-1,-1,-1] where gt_info has no entry for that image or the object is not visible.
// Throws std::invalid_argument when an image's gt_info list length differs from its gt list.
void WriteSixdGt(const std::filesystem::path& path, const std::map<int, std::vector<GtPose>>& gt,
                 const std::map<int, std::vector<GtInfo>>& gt_info);
SixdGt ReadSixdGt(const std::filesystem::path& path);

// Parses YAML (yaml-cpp) into JSON: plain scalars typed as PyYAML's safe loader types them
// (null, bool, int, float, else string), quoted scalars as strings, map keys as strings; throws
// std::runtime_error "<source>:<line>: <what>" on a syntax error or a duplicate key.
nlohmann::json ParseSixdYaml(std::string_view text, const std::string& source);

// A number as written to SIXD YAML: shortest exact text with a "." ("1.0", "1.0e-05").
std::string SixdYamlFloat(double v);

}  // namespace gtforge
