// Files of per-instance boxes (`gtforge boxes`), rows in ascending instance id, one per
// InstanceBox:
//   {name}_boxes.json   {"source", "frame", "instances": [{"instance", "label", ["raw_label",]
//                       "points", "label_points", "aabb": {"centre", "size"},
//                       "upright": {"centre", "size", "yaw"},
//                       "obb": {"centre", "size", "rotation" (9, row-major)}}]}
//   {name}_aabb.npy     (M, 7) <f8: cx cy cz dx dy dz label (VoteNet _bbox.npy layout)
//   {name}_upright.npy  (M, 8) <f8: cx cy cz dx dy dz yaw label
//   {name}_obb.npy      (M, 15) <f8: cx cy cz, sx sy sz, R row-major (9; columns = box axes)
// Conventions: libdata/upright_box.h (yaw) and libdata/instance_box.h (oriented box).
#pragma once

#include <map>
#include <string>
#include <utility>
#include <vector>

#include "libdata/instance_box.h"

namespace gtforge {

struct InstanceBoxSource {
  std::string source;                        // the input, for the JSON
  std::string frame;                         // what frame the coordinates are in, for the JSON
  std::map<long long, std::string> raw_labels;  // optional label names per instance id
};

// The file-name suffixes of the outputs, in the order EncodeInstanceBoxFiles returns them.
std::vector<std::string> InstanceBoxFileSuffixes();

// (suffix, file bytes) for every output above.
std::vector<std::pair<std::string, std::string>> EncodeInstanceBoxFiles(const InstanceBoxSet& set,
                                                                        const InstanceBoxSource& source);

}  // namespace gtforge
