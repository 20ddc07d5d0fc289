// gtforge fruxel convert and fruxel show: options and summaries of tools/pipelines/fruxel_files.h.
#include <cstdio>
#include <memory>

#include "tools/cli/fruxel_options.h"
#include "tools/pipelines/fruxel_files.h"

namespace gtforge {

namespace {

void AddVoxelOptions(CLI::App* cmd, VoxelGridSource& v) {
  cmd->add_option("--voxel-size", v.size, "voxel edge [m] (default: the fruxel column size at mid depth, "
                                          "(z_near + z_far) / 2 * downsample / fx)");
  cmd->add_option("--voxel-dims", v.dims, "NX,NY,NZ voxels (default: enough to hold the frustum; --from-voxel: the file's shape)")
      ->delimiter(',')->expected(3);
  cmd->add_option("--voxel-origin", v.origin, "X,Y,Z camera-frame corner of voxel (0,0,0) [m] (default: the frustum's "
                                              "bounding box, floored to a multiple of the voxel size)")
      ->delimiter(',')->expected(3);
}

void PrintVoxelGrid(const VoxelGrid& v, long long occupied) {
  std::printf("voxel grid: --voxel-origin %.9g,%.9g,%.9g --voxel-size %.9g --voxel-dims %d,%d,%d "
              "(camera frame, shape (NY, NX, NZ)); %lld non-zero voxels\n",
              v.origin.x(), v.origin.y(), v.origin.z(), v.size, v.nx, v.ny, v.nz, occupied);
}

}  // namespace

void AddFruxelConvertCommand(CLI::App& fruxel, int& exit_code) {
  auto* cmd = fruxel.add_subcommand(
      "convert",
      "Fruxel volume (.npy or .npz, shape (H, W, D)) -> depth map, silhouette or Cartesian voxel grid; "
      "with --from-voxel, a voxel grid (shape (NY, NX, NZ)) -> fruxel volume. Depth: metric camera depth "
      "z_near + (k + 0.5) s_z of the frontmost non-zero slice k, 0 = empty (the paper's k * s_z, "
      "reported at the slice centre). Silhouette: OR over slices (the paper's product over slices "
      "is 1 only for columns full in every slice; it is not a silhouette). Voxel: each voxel centre "
      "projected through K takes the label of the fruxel cell it falls in (the paper's per-slice "
      "scaling k = z_n / (z_n + s_z), done exactly); voxel -> fruxel samples the voxel grid at the "
      "fruxel cell centres.");
  cmd->footer(
      "Examples:\n"
      "  gtforge fruxel convert out/demo/train_pbr/000000/fruxel/000000.npy --to depth -o depth.png\n"
      "  gtforge fruxel convert out/demo/train_pbr/000000/fruxel/000000.npy --to voxel -o vox.npy\n"
      "  gtforge fruxel convert vox.npy --from-voxel --K 572.4,572.4,319.5,239.5 --downsample 4 \\\n"
      "      --fruxel-dims 160,120,128 --voxel-origin ... --voxel-size ... -o back.npy\n"
      "K, near, far and downsample come from scene_fruxel.json / scene_camera.json for a file in a gtforge "
      "scene folder; elsewhere pass --K (or --fov), --near, --far, --downsample.");
  struct Args {
    FruxelConvertOptions o;
    std::string to = "depth";
    GridArgs grid;
  };
  auto a = std::make_shared<Args>();
  cmd->add_option("input", a->o.input, "fruxel .npy/.npz ('|u1' or '<u2', shape (H, W, D)); with --from-voxel a voxel "
                                     ".npy/.npz (shape (NY, NX, NZ))")->required()->check(CLI::ExistingFile);
  cmd->add_option("-o,--output", a->o.output, "depth: .npy/.npz ('<f4', metres, shape (H, W)) or .png (16-bit, 0.1 mm); "
                                            "silhouette: .png (8-bit 0/255); voxel and fruxel: .npy or .npz (input's dtype)")
      ->required();
  cmd->add_option("--to", a->to, "depth, silhouette or voxel")->check(CLI::IsMember({"depth", "silhouette", "voxel"}));
  cmd->add_flag("--from-voxel", a->o.from_voxel, "the input is a voxel grid: write the fruxel volume");
  cmd->add_option("--fruxel-dims", a->o.fruxel_dims, "--from-voxel: W,H,D of the fruxel volume to write")->delimiter(',')->expected(3);
  AddGridOptions(cmd, a->grid);
  AddVoxelOptions(cmd, a->o.voxel);
  cmd->add_flag("--overwrite", a->o.overwrite, "replace an output file gtforge wrote");
  cmd->callback([a, &exit_code] {
    a->o.to = a->to == "voxel" ? FruxelTarget::kVoxel : a->to == "silhouette" ? FruxelTarget::kSilhouette : FruxelTarget::kDepth;
    a->o.grid = a->grid.Source();
    const FruxelConvertSummary r = RunFruxelConvert(a->o);
    if (a->o.from_voxel)
      std::printf("wrote %s: fruxel (%d, %d, %d), %lld non-zero cells\n", a->o.output.c_str(), r.height, r.width,
                  r.slices, r.nonzero);
    else if (r.voxel_grid)
      PrintVoxelGrid(*r.voxel_grid, r.nonzero);
    exit_code = 0;
  });
}

void AddFruxelShowCommand(CLI::App& fruxel, int& exit_code) {
  auto* cmd = fruxel.add_subcommand(
      "show",
      "A PNG contact sheet of a fruxel volume: the frame's RGB image (when found or given) and the fruxel "
      "depth (TURBO colour map, near blue, far red, black empty) on top, then thumbnails of chosen slices "
      "(occupied cells in their slice's depth colour; instance/class labels one colour per label).");
  cmd->footer(
      "Examples:\n"
      "  gtforge fruxel show out/demo/train_pbr/000000/fruxel/000000.npy -o sheet.png\n"
      "  gtforge fruxel show zgan/FruxelModels/x.npy --near 0.3 --far 1.5 --rgb zgan/ColorImages/x.png --slices 10,20,30 -o s.png");
  struct Args {
    FruxelShowOptions o;
    GridArgs grid;
  };
  auto a = std::make_shared<Args>();
  cmd->add_option("input", a->o.input, "fruxel .npy/.npz ('|u1' or '<u2', shape (H, W, D))")->required()->check(CLI::ExistingFile);
  cmd->add_option("-o,--output", a->o.output, "the PNG to write")->required();
  cmd->add_option("--rgb", a->o.rgb, "the frame's colour image (default: {scene}/rgb/{im_id}.png|jpg for a file in a scene "
                                   "folder)")->check(CLI::ExistingFile);
  cmd->add_option("--slices", a->o.slices, "slice indices to show, e.g. 0,16,32 (default: --count slices spread over "
                                         "the occupied range)")->delimiter(',');
  cmd->add_option("--count", a->o.count, "how many slices by default (8)")->check(CLI::PositiveNumber);
  cmd->add_option("--scale", a->o.scale, "pixels per fruxel column side (default: thumbnails at least 160 px wide)")
      ->check(CLI::PositiveNumber);
  cmd->add_option("--columns", a->o.columns, "thumbnails per row (4)")->check(CLI::PositiveNumber);
  AddGridOptions(cmd, a->grid);
  cmd->add_flag("--overwrite", a->o.overwrite, "replace a sheet gtforge wrote");
  cmd->callback([a, &exit_code] {
    a->o.grid = a->grid.Source();
    const FruxelShowSummary r = RunFruxelShow(a->o);
    std::printf("wrote %s: %dx%d, %zu slice(s)%s%s\n", a->o.output.c_str(), r.width, r.height, r.slices,
                r.rgb.empty() ? "" : " next to ", r.rgb.c_str());
    exit_code = 0;
  });
}

}  // namespace gtforge
