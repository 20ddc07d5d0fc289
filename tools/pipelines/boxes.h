// `gtforge boxes`: labelled point clouds (PLY with instance/label properties, or ScanNet scans
// read as `scannet export` does) -> per-instance axis-aligned, upright and oriented boxes
// (annotate/instance_boxes.h), as NAME_boxes.json and NAME_{aabb,upright,obb}.npy per input
// (formats/instance_boxes_io.h). Every input is boxed before anything is published.
#pragma once

#include <cstddef>
#include <string>
#include <vector>

#include "tools/pipelines/progress.h"

namespace gtforge {

struct BoxesOptions {
  std::vector<std::string> inputs;
  std::string output, instance_property = "instance", label_property = "label", scannet_frame = "aligned", labels;
  long long ignore_instance = 0, ignore_label = 0;
  bool keep_all = false;
  size_t min_points = 1;
  int threads = 1;
  bool overwrite = false;
};

struct BoxesSummary {
  size_t instances = 0, ignored_points = 0, ignored_label_instances = 0, small_instances = 0,
         mixed_label_instances = 0;
};

BoxesSummary RunBoxes(const BoxesOptions& options, ProgressReporter& progress = SilentProgress());

}  // namespace gtforge
