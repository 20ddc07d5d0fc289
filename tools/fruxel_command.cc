// gtforge fruxel DATASET (fruxel volumes for a BOP dataset), fruxel convert (fruxel -> depth map
// or silhouette) and fruxel bench (all-hits slicing vs one parity ray per cell).
#include <cstdio>
#include <iostream>

#include "formats/image_io.h"
#include "formats/npy.h"
#include "libdata/fruxel_convert.h"
#include "libdata/parallel.h"
#include "tools/cli.h"
#include "tools/fruxel_bench.h"
#include "tools/fruxel_dataset.h"

namespace gtforge {

namespace {

void AddConvert(CLI::App& fruxel, int& exit_code) {
  auto* cmd = fruxel.add_subcommand(
      "convert",
      "Fruxel volume (.npy, shape (H, W, D)) -> depth map or silhouette. Depth: metric camera depth "
      "z_near + (k + 0.5) s_z of the frontmost non-zero slice k, 0 = empty (the paper's k * s_z, "
      "reported at the slice centre). Silhouette: OR over slices (the paper's product over slices "
      "is 1 only for columns full in every slice; it is not a silhouette).");
  struct Args {
    std::string input, output, to = "depth";
    double z_near = 0.3, z_far = 1.5;
  };
  auto a = std::make_shared<Args>();
  cmd->add_option("input", a->input, "fruxel .npy ('|u1' or '<u2', shape (H, W, D))")->required()->check(CLI::ExistingFile);
  cmd->add_option("-o,--output", a->output, "depth: .npy ('<f4', metres, shape (H, W)) or .png (16-bit, 0.1 mm); "
                                            "silhouette: .png (8-bit 0/255)")->required();
  cmd->add_option("--to", a->to, "depth or silhouette")->check(CLI::IsMember({"depth", "silhouette"}));
  cmd->add_option("--near", a->z_near, "z_near of the volume [m]");
  cmd->add_option("--far", a->z_far, "z_far of the volume [m]");
  cmd->callback([a, &exit_code] {
    const NpyArray arr = ReadNpy(a->input);
    if (arr.shape.size() != 3 || (arr.dtype != NpyDtype::kU1 && arr.dtype != NpyDtype::kU2))
      throw std::runtime_error(a->input + ": expected a '|u1' or '<u2' array of shape (H, W, D)");
    FruxelVolume v;
    v.grid.z_near = a->z_near;
    v.grid.z_far = a->z_far;
    v.grid.slices = static_cast<int>(arr.shape[2]);
    v.grid.camera.fx = v.grid.camera.fy = 1;  // only the grid size matters here
    v.grid.camera.width = static_cast<int>(arr.shape[1]);
    v.grid.camera.height = static_cast<int>(arr.shape[0]);
    v.grid.Check();
    v.labels.resize(arr.size());
    for (size_t c = 0; c < v.labels.size(); ++c)
      v.labels[c] = arr.dtype == NpyDtype::kU1 ? static_cast<uint8_t>(arr.data[c])
                                               : static_cast<uint16_t>(static_cast<uint8_t>(arr.data[2 * c]) |
                                                                       (static_cast<uint8_t>(arr.data[2 * c + 1]) << 8));
    const bool png = a->output.size() > 4 && a->output.substr(a->output.size() - 4) == ".png";
    if (a->to == "silhouette") {
      if (!png) throw std::invalid_argument(a->output + ": a silhouette is written as .png");
      Image8 s = FruxelSilhouette(v);
      for (auto& x : s.data) x = x ? 255 : 0;
      WritePng(a->output, s);
    } else {
      const ImageF d = FruxelDepth(v);
      if (png) {
        Image16 d16(d.width, d.height, 1, 0);
        for (size_t p = 0; p < d.data.size(); ++p) d16.data[p] = static_cast<uint16_t>(std::lround(d.data[p] * 1e4));
        WritePng16(a->output, d16);
      } else {
        WriteNpy(a->output, NpyDtype::kF4, {arr.shape[0], arr.shape[1]}, d.data.data(), d.data.size() * 4);
      }
    }
    exit_code = 0;
  });
}

}  // namespace

void AddFruxelCommand(CLI::App& app, int& exit_code) {
  auto* cmd = app.add_subcommand(
      "fruxel",
      "Fruxel (frustum voxel, Z-GAN) volumes for every frame of a BOP dataset by all-hits ray casting: "
      "DATASET/{split}/{scene}/fruxel/{im_id}.npy (shape (H, W, D), slice 0 nearest) + scene_fruxel.json, "
      "and/or the Z-GAN layout ColorImages/ + FruxelModels/. Subcommands: convert, bench.");
  cmd->require_subcommand(0, 1);
  struct Args {
    FruxelDatasetOptions o;
    std::string dataset, labels = "occupancy", rule = "center", z_test = "overlap", zgan, open_mesh = "error";
    bool fraction = false, no_scene_output = false;
    int threads = DefaultThreadCount();
  };
  auto a = std::make_shared<Args>();
  cmd->add_option("dataset", a->dataset, "BOP dataset folder (camera.json, models/, {split}/{scene}/)");
  cmd->add_option("--near", a->o.z_near, "near plane z_n [m] (default 0.3)");
  cmd->add_option("--far", a->o.z_far, "far plane z_f [m] (default 1.5)");
  cmd->add_option("--slices", a->o.slices, "depth slices d (default 128)");
  cmd->add_option("--downsample", a->o.downsample, "image pixels per column side; must divide width and height (default 4)");
  cmd->add_option("--labels", a->labels, "occupancy ('|u1' 0/1), instance ('<u2' gt_id + 1) or class ('<u2' obj_id)")
      ->check(CLI::IsMember({"occupancy", "instance", "class"}));
  cmd->add_option("--rule", a->rule, "center (one ray per column) or supersample (S x S rays, >= half occupied)")
      ->check(CLI::IsMember({"center", "supersample"}));
  cmd->add_option("--samples", a->o.slicer.samples, "S for --rule supersample (default 2)");
  cmd->add_flag("--fraction", a->fraction, "supersample: store round(255 * occupied fraction) ('|u1') instead");
  cmd->add_option("--z-test", a->z_test, "overlap (slice marked when an inside interval overlaps it) or midpoint "
                                         "(when the slice centre is inside)")->check(CLI::IsMember({"overlap", "midpoint"}));
  cmd->add_option("--zgan", a->zgan, "also write the Z-GAN layout (ColorImages/, FruxelModels/) into this folder");
  cmd->add_flag("--zgan-only", a->no_scene_output, "write only the Z-GAN layout, nothing into the dataset");
  cmd->add_option("--open-mesh", a->open_mesh,
                  "error (default): a model that does not bound a volume is an error; drop: slice it anyway, "
                  "dropping entering crossings that no leaving crossing closes (under-fills behind holes)")
      ->check(CLI::IsMember({"error", "drop"}));
  cmd->add_option("-j,--threads", a->threads, "worker threads (default: all cores)")->check(CLI::PositiveNumber);
  cmd->add_flag("--overwrite", a->o.overwrite, "replace existing fruxel outputs");
  cmd->add_flag("-q,--quiet", a->o.quiet, "no progress output");
  AddConvert(*cmd, exit_code);
  AddFruxelBench(*cmd, exit_code);
  cmd->callback([cmd, a, &exit_code] {
    if (!cmd->get_subcommands().empty()) return;
    if (a->dataset.empty()) throw CLI::RequiredError("dataset");
    FruxelDatasetOptions o = a->o;
    o.dataset = a->dataset;
    o.slicer.labels = a->labels == "instance" ? FruxelLabels::kInstance
                      : a->labels == "class"  ? FruxelLabels::kClass
                                              : FruxelLabels::kOccupancy;
    o.slicer.rule = a->rule == "supersample" ? FruxelOptions::Rule::kSupersample : FruxelOptions::Rule::kCenter;
    o.slicer.store_fraction = a->fraction;
    o.slicer.z_test = a->z_test == "midpoint" ? FruxelOptions::ZTest::kMidpoint : FruxelOptions::ZTest::kOverlap;
    o.slicer.threads = a->threads;
    o.zgan_dir = a->zgan;
    o.scene_output = !a->no_scene_output;
    o.open_mesh_drop = a->open_mesh == "drop";
    if (a->fraction && a->labels != "occupancy")
      throw std::invalid_argument("fruxel: --fraction stores occupancy fractions; it cannot go with --labels " + a->labels);
    if (a->fraction && a->rule != "supersample") throw std::invalid_argument("fruxel: --fraction needs --rule supersample");
    if (o.slicer.samples < 1 || o.slicer.samples > 16) throw std::invalid_argument("fruxel: --samples must be in [1, 16]");
    const FruxelDatasetSummary s = RunFruxelDataset(o);
    std::printf("fruxel: %d scene(s), %d frame(s), %lld rays (%lld unbalanced), %.2f s (%.1f volumes/s)\n", s.scenes,
                s.frames, s.rays, s.unbalanced_rays, s.seconds, s.frames / std::max(s.seconds, 1e-9));
    exit_code = 0;
  });
}

}  // namespace gtforge
