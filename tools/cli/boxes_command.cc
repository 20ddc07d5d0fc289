// gtforge boxes: options and summary of tools/pipelines/boxes.h.
#include <cstdio>
#include <memory>

#include "libdata/parallel.h"
#include "tools/cli/cli.h"
#include "tools/cli/progress_bar.h"
#include "tools/pipelines/boxes.h"

namespace gtforge {

namespace {

struct BoxesArgs : BoxesOptions {
  BoxesArgs() { threads = DefaultThreadCount(); }
  bool quiet = false;
};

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
    ProgressBar progress("boxes", a.quiet);
    const BoxesSummary r = RunBoxes(a, progress);
    std::printf("wrote %s: %zu input(s), %zu instance box(es); skipped %zu point(s) of the ignored instance id, "
                "%zu instance(s) of the ignored label, %zu with fewer than %zu points; %zu instance(s) with mixed "
                "labels (labelled by their most frequent one)\n",
                a.output.c_str(), a.inputs.size(), r.instances, r.ignored_points, r.ignored_label_instances,
                r.small_instances, a.min_points, r.mixed_label_instances);
    exit_code = 0;
  });
}

}  // namespace gtforge
