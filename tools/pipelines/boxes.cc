#include "tools/pipelines/boxes.h"

#include <filesystem>
#include <memory>
#include <set>
#include <stdexcept>

#include "annotate/instance_boxes.h"
#include "formats/instance_boxes_io.h"
#include "formats/labelled_cloud_io.h"
#include "formats/output_folder.h"
#include "formats/scannet_io.h"
#include "libdata/scannet_boxes.h"
#include "tools/pipelines/scannet_labels.h"

namespace gtforge {
namespace fs = std::filesystem;

namespace {

struct LoadedCloud {
  std::string name;  // output file prefix
  LabelledCloud cloud;
  InstanceBoxSource source;
};

// A ScanNet scan folder as a labelled cloud: VoteNet's per-vertex nyu40 labels and instance ids
// (objectId + 1), points axis-aligned (as float32, as VoteNet's boxes) or raw.
LoadedCloud LoadScannet(const fs::path& folder, const ScannetLabelMap& label_map, bool aligned) {
  const ScannetRawScan raw = ReadScannetScan(folder);
  std::vector<ScannetObjectGroup> groups;
  for (const ScannetSegGroup& g : raw.groups) groups.push_back({g.object_id, g.label, g.segments});
  const ScannetExtraction ex =
      ExtractScannetBoxes(raw.scene, raw.xyzrgb, raw.seg_indices, groups, label_map, raw.axis_align);
  LoadedCloud c;
  c.name = raw.scene;
  const std::vector<float>& xyz = aligned ? ex.aligned_xyzrgb : raw.xyzrgb;
  c.cloud.points.resize(ex.num_vertices);
  for (size_t i = 0; i < ex.num_vertices; ++i) c.cloud.points[i] = {xyz[i * 6], xyz[i * 6 + 1], xyz[i * 6 + 2]};
  c.cloud.instance.assign(ex.instance.begin(), ex.instance.end());
  c.cloud.label.assign(ex.semantic.begin(), ex.semantic.end());
  c.source.source = folder.string();
  c.source.frame = aligned ? (raw.has_axis_align ? "scannet axis-aligned (axisAlignment of the meta file)"
                                                 : "scannet raw (no axisAlignment in the meta file: identity)")
                           : "scannet raw (mesh coordinates)";
  for (const ScannetSegGroup& g : raw.groups) c.source.raw_labels[g.object_id + 1] = g.label;
  return c;
}

}  // namespace

BoxesSummary RunBoxes(const BoxesOptions& a, ProgressReporter& reporter) {
  const fs::path out(a.output);
  std::unique_ptr<ScannetLabelMap> label_map;
  InstanceBoxOptions options;
  if (a.keep_all) {
    options.ignore_instance.reset();
    options.ignore_label.reset();
  } else {
    options.ignore_instance = a.ignore_instance;
    options.ignore_label = a.ignore_label;
  }
  options.min_points = a.min_points;
  options.threads = a.threads;

  // Everything is computed before anything is written: bad input leaves nothing behind.
  std::vector<std::pair<fs::path, std::string>> files;
  std::set<std::string> names;
  BoxesSummary summary;
  ProgressTask progress(reporter, "boxes", static_cast<long long>(a.inputs.size()));
  for (const std::string& input : a.inputs) {
    LoadedCloud c;
    if (fs::is_directory(input)) {
      if (!label_map)
        label_map = std::make_unique<ScannetLabelMap>(
            ReadScannetLabelMap(a.labels.empty() ? DefaultScannetLabelsTsv() : fs::path(a.labels)));
      c = LoadScannet(fs::path(input).lexically_normal(), *label_map, a.scannet_frame == "aligned");
    } else {
      if (!fs::is_regular_file(input)) throw std::runtime_error(input + ": no such file or folder");
      c.name = fs::path(input).stem().string();
      c.cloud = ReadLabelledPly(input, a.instance_property, a.label_property);
      c.source.source = input;
      c.source.frame = "the PLY's coordinates";
    }
    if (!names.insert(c.name).second)
      throw std::runtime_error(input + ": a second input named " + c.name + " (outputs would collide)");
    const InstanceBoxSet set = ComputeInstanceBoxes(c.cloud.points, c.cloud.instance, c.cloud.label, options);
    if (set.boxes.empty())
      throw std::runtime_error(input + ": no instance left to box (" + std::to_string(c.cloud.points.size()) +
                               " points, " + std::to_string(set.ignored_points) + " of them of the ignored instance id; " +
                               std::to_string(set.ignored_label_instances) + " instance(s) of the ignored label, " +
                               std::to_string(set.small_instances) + " with fewer than " +
                               std::to_string(a.min_points) + " points)");
    for (auto& [suffix, bytes] : EncodeInstanceBoxFiles(set, c.source)) {
      files.emplace_back(c.name + suffix, std::move(bytes));  // relative to out
    }
    summary.instances += set.boxes.size();
    summary.ignored_points += set.ignored_points;
    summary.ignored_label_instances += set.ignored_label_instances;
    summary.small_instances += set.small_instances;
    summary.mixed_label_instances += set.mixed_label_instances;
    progress.Advance();
  }
  progress.Finish();
  WriteOutputFiles(out, files, a.overwrite);
  return summary;
}

}  // namespace gtforge
