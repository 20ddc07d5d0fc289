#include "tools/cli/fruxel_options.h"

#include <stdexcept>

#include "tools/cli/cli.h"

namespace gtforge {

void AddFruxelCliOptions(CLI::App* cmd, const std::shared_ptr<FruxelCliArgs>& a, const std::string& p) {
  FruxelDatasetOptions& o = a->o;
  cmd->add_option(p + "near", o.z_near, "near plane z_n [m] (default 0.3)");
  cmd->add_option(p + "far", o.z_far, "far plane z_f [m] (default 1.5)");
  cmd->add_option(p + "slices", o.slices, "depth slices d (default 128)");
  cmd->add_option(p + "downsample", o.downsample, "image pixels per column side; must divide width and height (default 4)");
  cmd->add_option(p + "labels", a->labels, "occupancy ('|u1' 0/1), instance ('<u2' gt_id + 1) or class ('<u2' obj_id)")
      ->check(CLI::IsMember({"occupancy", "instance", "class"}));
  cmd->add_option(p + "rule", a->rule, "center (one ray per column) or supersample (S x S rays, >= half occupied)")
      ->check(CLI::IsMember({"center", "supersample"}));
  cmd->add_option(p + "samples", o.slicer.samples, "S for " + p + "rule supersample (default 2, at most 16)");
  cmd->add_flag(p + "fraction", a->fraction, "supersample: store round(255 * occupied fraction) ('|u1') instead");
  cmd->add_option(p + "z-test", a->z_test, "overlap (slice marked when an inside interval overlaps it) or midpoint "
                                           "(when the slice centre is inside)")->check(CLI::IsMember({"overlap", "midpoint"}));
  cmd->add_option(p + "zgan", a->zgan, "also write the Z-GAN layout (ColorImages/, FruxelModels/) into this folder");
  cmd->add_flag(p + "zgan-only", a->zgan_only, "write only the Z-GAN layout, nothing into the dataset");
  cmd->add_flag(p + "npz", a->npz, "scene output as fruxel/{im_id}.npz (zip, deflate; numpy.load(f)['fruxel']) "
                                   "instead of .npy (the Z-GAN layout stays .npy)");
  cmd->add_option(p + "open-mesh", a->open_mesh,
                  "error (default): a model that does not bound a volume is an error; drop: slice it anyway, "
                  "dropping crossings that do not pair up: an entering one no leaving one closes, or a leaving one "
                  "no entering one opens (under-fills where rays pass through holes)")
      ->check(CLI::IsMember({"error", "drop"}));
}

FruxelDatasetOptions ToFruxelDatasetOptions(const FruxelCliArgs& a, const std::string& p) {
  FruxelDatasetOptions o = a.o;
  o.slicer.labels = a.labels == "instance" ? FruxelLabels::kInstance
                    : a.labels == "class"  ? FruxelLabels::kClass
                                           : FruxelLabels::kOccupancy;
  o.slicer.rule = a.rule == "supersample" ? FruxelOptions::Rule::kSupersample : FruxelOptions::Rule::kCenter;
  o.slicer.store_fraction = a.fraction;
  o.slicer.z_test = a.z_test == "midpoint" ? FruxelOptions::ZTest::kMidpoint : FruxelOptions::ZTest::kOverlap;
  o.zgan_dir = a.zgan;
  o.scene_output = !a.zgan_only;
  o.npz = a.npz;
  o.open_mesh_drop = a.open_mesh == "drop";
  if (a.fraction && a.labels != "occupancy")
    throw UsageError(p + "fraction stores occupancy fractions; it cannot go with " + p + "labels " + a.labels);
  if (a.fraction && a.rule != "supersample") throw UsageError(p + "fraction needs " + p + "rule supersample");
  if (o.slicer.samples < 1 || o.slicer.samples > 16) throw UsageError(p + "samples must be in [1, 16]");
  if (a.zgan_only && a.zgan.empty()) throw UsageError(p + "zgan-only needs " + p + "zgan DIR");
  if (a.npz && a.zgan_only) throw UsageError(p + "npz applies to the scene output, which " + p + "zgan-only turns off");
  return o;
}

FruxelGridSource GridArgs::Source() const {
  FruxelGridSource g;
  if (near_opt->count()) g.z_near = z_near;
  if (far_opt->count()) g.z_far = z_far;
  if (ds_opt->count()) g.downsample = downsample;
  g.K = K;
  g.fov_deg = fov_deg;
  return g;
}

void AddGridOptions(CLI::App* cmd, GridArgs& g) {
  g.near_opt = cmd->add_option("--near", g.z_near, "z_near of the volume [m] (default: the scene's scene_fruxel.json, else 0.3)");
  g.far_opt = cmd->add_option("--far", g.z_far, "z_far of the volume [m] (default: the scene's scene_fruxel.json, else 1.5)");
  cmd->add_option("--K", g.K, "image intrinsics fx,fy,cx,cy [px] (default: the scene's scene_camera.json for im_id = the file name)")
      ->delimiter(',')->expected(4);
  cmd->add_option("--fov", g.fov_deg, "instead of --K: the paper's symmetric field of view across the width [deg]");
  g.ds_opt = cmd->add_option("--downsample", g.downsample, "image pixels per fruxel column side (default: scene_fruxel.json, else 1)");
}


}  // namespace gtforge
