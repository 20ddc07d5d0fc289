// gtforge boxes: labelled point clouds (PLY with per-vertex instance/label properties, or ScanNet
// scan folders) -> per-instance axis-aligned, upright and oriented boxes as JSON and npy
// (annotate/instance_boxes.h computes, formats/instance_boxes_io.h writes).
#include <cstdio>
#include <memory>
#include <set>
#include <stdexcept>

#include "annotate/instance_boxes.h"
#include "formats/atomic_file.h"
#include "formats/instance_boxes_io.h"
#include "formats/labelled_cloud_io.h"
#include "formats/scannet_io.h"
#include "libdata/parallel.h"
#include "libdata/scannet_boxes.h"
#include "tools/boxes_bench.h"
#include "tools/cli.h"
#include "tools/progress.h"
#include "tools/scannet_labels.h"

namespace gtforge {
namespace fs = std::filesystem;

namespace {

struct BoxesArgs {
  std::vector<std::string> inputs;
  std::string output, instance_property = "instance", label_property = "label", scannet_frame = "aligned", labels;
  long long ignore_instance = 0, ignore_label = 0;
  bool keep_all = false;
  size_t min_points = 1;
  int threads = DefaultThreadCount();
  bool overwrite = false, quiet = false;
};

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

void AddBoxesCommand(CLI::App& app, int& exit_code) {
  auto* cmd = app.add_subcommand(
      "boxes", "Labelled point clouds (PLY or ScanNet scans) -> per-instance axis-aligned, upright and oriented boxes.");
  cmd->footer(
      "Each INPUT is a PLY file whose vertices carry an instance and a label property (any scalar type; floats must\n"
      "hold integers; ascii or binary), or a ScanNet scan folder (sceneXXXX_YY: per-vertex nyu40 labels and\n"
      "instance ids objectId+1 exactly as `scannet export` derives them; axis-aligned unless --scannet-frame raw).\n"
      "An instance is all points with one instance id; its label is its points' most frequent label (ties: the\n"
      "smallest). Points of instance --ignore-instance (default 0 = unannotated) and instances whose label is\n"
      "--ignore-label (default 0) are skipped (--keep-all keeps them), and so are instances with < --min-points.\n"
      "Outputs per INPUT (NAME = the PLY's stem or the scene), rows in ascending instance id:\n"
      "  NAME_boxes.json   {source, frame, instances: [{instance, label, [raw_label,] points, label_points,\n"
      "                     aabb {centre, size}, upright {centre, size, yaw}, obb {centre, size, rotation}}]}\n"
      "  NAME_aabb.npy     (M,7)  <f8 cx cy cz dx dy dz label      centre and size of the min/max (VoteNet)\n"
      "  NAME_upright.npy  (M,8)  <f8 cx cy cz dx dy dz yaw label  minimum-area xy rectangle, z from min/max\n"
      "  NAME_obb.npy      (M,15) <f8 cx cy cz sx sy sz R(9)       oriented box, R row-major\n"
      "Upright: yaw in [-pi/4, pi/4) from +x (counter-clockwise seen from +z); dx along the box axis at angle yaw,\n"
      "dy along yaw + pi/2 (dx may be < dy); p is inside when |Rz(-yaw)(p - c)| <= size/2. Axis-aligned input\n"
      "gives yaw 0 and the aabb's sizes.\n"
      "Oriented: p = c + R q with |q| <= size/2; sx >= sy >= sz, R's columns are the matching box axes (the first\n"
      "two with their largest component positive, det R = +1). It is the smaller-volume box of CGAL's\n"
      "oriented_bounding_box (seeded, deterministic) and the upright box, refitted to hold every point, so\n"
      "volume(obb) <= volume(upright) <= volume(aabb).\n"
      "Example:\n"
      "  gtforge boxes samples/scannet/scene0000_00 -o out/boxes\n"
      "  gtforge boxes cloud.ply --instance-property instance_id --label-property class -o out/boxes\n"
      "Exit codes: 0 ok, 1 bad input (nothing is written), 2 usage error.");
  auto args = std::make_shared<BoxesArgs>();
  cmd->add_option("inputs", args->inputs, "PLY files and/or ScanNet scan folders")->required();
  cmd->add_option("-o,--output", args->output, "output folder")->required();
  cmd->add_option("--instance-property", args->instance_property, "PLY vertex property of the instance id")
      ->capture_default_str();
  cmd->add_option("--label-property", args->label_property, "PLY vertex property of the label")->capture_default_str();
  cmd->add_option("--ignore-instance", args->ignore_instance, "instance id that is no object (unannotated)")
      ->capture_default_str();
  cmd->add_option("--ignore-label", args->ignore_label, "drop instances with this label")->capture_default_str();
  cmd->add_flag("--keep-all", args->keep_all, "ignore no instance id and no label");
  cmd->add_option("--min-points", args->min_points, "drop instances with fewer points")
      ->capture_default_str()
      ->check(CLI::PositiveNumber);
  cmd->add_option("--scannet-frame", args->scannet_frame, "ScanNet scans: aligned (axisAlignment applied) or raw")
      ->check(CLI::IsMember({"aligned", "raw"}))
      ->capture_default_str();
  cmd->add_option("--labels", args->labels,
                  "ScanNet scans: scannetv2-labels.combined.tsv (default: the repository's samples/scannet copy)");
  cmd->add_option("-j,--threads", args->threads, "worker threads (default: all cores)")->check(CLI::PositiveNumber);
  cmd->add_flag("--overwrite", args->overwrite, "replace output files gtforge wrote");
  cmd->add_flag("-q,--quiet", args->quiet, "no progress");
  cmd->callback([args, &exit_code] {
    const BoxesArgs& a = *args;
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
    size_t instances = 0, ignored_points = 0, ignored_label = 0, small = 0, mixed = 0;
    Progress progress("boxes", static_cast<long long>(a.inputs.size()), a.quiet);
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
      instances += set.boxes.size();
      ignored_points += set.ignored_points;
      ignored_label += set.ignored_label_instances;
      small += set.small_instances;
      mixed += set.mixed_label_instances;
      progress.Advance();
    }
    progress.Finish();
    WriteOutputFiles(out, files, a.overwrite);
    std::printf("wrote %s: %zu input(s), %zu instance box(es); skipped %zu point(s) of the ignored instance id, "
                "%zu instance(s) of the ignored label, %zu with fewer than %zu points; %zu instance(s) with mixed "
                "labels (labelled by their most frequent one)\n",
                out.string().c_str(), a.inputs.size(), instances, ignored_points, ignored_label, small, a.min_points,
                mixed);
    exit_code = 0;
  });
  AddBoxesBench(app, exit_code);
}

}  // namespace gtforge
