// A labelled point cloud from a PLY file (ascii or binary, via formats/ply_reader.h): vertex
// x y z plus one per-vertex instance property and one label property, of any scalar type
// (integers, or floats holding integral values).
#pragma once

#include <Eigen/Core>
#include <filesystem>
#include <string>
#include <vector>

namespace gtforge {

struct LabelledCloud {
  std::vector<Eigen::Vector3d> points;
  std::vector<long long> instance;  // one per point
  std::vector<long long> label;     // one per point
};

// Throws std::runtime_error "<path>: ..." when: the file is no PLY or is truncated; there is no
// vertex element or it is empty; x, y, z or a named property is missing (the message lists the
// vertex properties there are); a coordinate is not finite or a label/instance value is not an
// integer (naming the vertex index and the value).
LabelledCloud ReadLabelledPly(const std::filesystem::path& path, const std::string& instance_property,
                              const std::string& label_property);

}  // namespace gtforge
