// gtforge fruxel DATASET (fruxel volumes for a BOP dataset), fruxel convert (fruxel -> depth map,
// silhouette or Cartesian voxel grid, and voxel grid -> fruxel) and fruxel show (a PNG contact
// sheet). The benchmark is `gtforge bench fruxel` (tools/fruxel_bench.h).
#include <cmath>
#include <cstdio>
#include <fstream>
#include <iostream>
#include <nlohmann/json.hpp>

#include "formats/atomic_file.h"
#include "formats/bop_io.h"
#include "formats/fruxel_sheet.h"
#include "formats/image_io.h"
#include "formats/json_error.h"
#include "formats/npy.h"
#include "formats/npz.h"
#include "libdata/fruxel_convert.h"
#include "libdata/fruxel_voxel.h"
#include "libdata/parallel.h"
#include "tools/cli.h"
#include "tools/fruxel_cli.h"
#include "tools/fruxel_dataset.h"

namespace gtforge {

namespace {

namespace fs = std::filesystem;

bool HasExtension(const std::string& path, const char* ext) { return fs::path(path).extension() == ext; }

// What describes a fruxel file's grid: explicit options, else the gtforge scene folder it sits in
// ({scene}/fruxel/{im_id}.npy with {scene}/scene_fruxel.json and {scene}/scene_camera.json).
struct GridArgs {
  double z_near = 0.3, z_far = 1.5, fov_deg = 0;
  int downsample = 1;
  std::vector<double> K;  // fx, fy, cx, cy of the image
  CLI::Option *near_opt = nullptr, *far_opt = nullptr, *ds_opt = nullptr;
};

void AddGridOptions(CLI::App* cmd, GridArgs& g) {
  g.near_opt = cmd->add_option("--near", g.z_near, "z_near of the volume [m] (default: the scene's scene_fruxel.json, else 0.3)");
  g.far_opt = cmd->add_option("--far", g.z_far, "z_far of the volume [m] (default: the scene's scene_fruxel.json, else 1.5)");
  cmd->add_option("--K", g.K, "image intrinsics fx,fy,cx,cy [px] (default: the scene's scene_camera.json for im_id = the file name)")
      ->delimiter(',')->expected(4);
  cmd->add_option("--fov", g.fov_deg, "instead of --K: the paper's symmetric field of view across the width [deg]");
  g.ds_opt = cmd->add_option("--downsample", g.downsample, "image pixels per fruxel column side (default: scene_fruxel.json, else 1)");
}

struct SceneMeta {
  bool found = false;
  nlohmann::json fruxel;  // scene_fruxel.json
  std::optional<Eigen::Matrix3d> K;
  int im_id = -1;
};

SceneMeta FindSceneMeta(const fs::path& file) {
  SceneMeta m;
  const fs::path scene = file.parent_path().parent_path();
  if (file.parent_path().filename() != "fruxel" || !fs::exists(scene / "scene_fruxel.json")) return m;
  m.found = true;
  try {
    m.fruxel = ParseJsonFile(scene / "scene_fruxel.json");
  } catch (const nlohmann::json::exception& e) {
    throw std::runtime_error((scene / "scene_fruxel.json").string() + ": " + e.what());
  }
  const std::string stem = file.stem().string();
  if (!stem.empty() && stem.find_first_not_of("0123456789") == std::string::npos && fs::exists(scene / "scene_camera.json")) {
    m.im_id = std::stoi(stem);
    const auto cams = ReadSceneCamera(scene / "scene_camera.json");
    const auto c = cams.find(m.im_id);
    if (c != cams.end()) m.K = c->second.K;
  }
  return m;
}

// The fruxel grid of a W x H x D volume. need_camera: K matters (voxel conversions).
FruxelGrid ResolveGrid(const GridArgs& a, const std::string& file, int W, int H, int D, bool need_camera) {
  const SceneMeta meta = file.empty() ? SceneMeta{} : FindSceneMeta(file);
  FruxelGrid g;
  g.slices = D;
  g.z_near = a.z_near;
  g.z_far = a.z_far;
  g.downsample = a.downsample;
  const std::string json_path = (fs::path(file).parent_path().parent_path() / "scene_fruxel.json").string();
  try {
    if (meta.found && !a.near_opt->count()) g.z_near = meta.fruxel.at("z_near").get<double>();
    if (meta.found && !a.far_opt->count()) g.z_far = meta.fruxel.at("z_far").get<double>();
    if (meta.found && !a.ds_opt->count()) g.downsample = meta.fruxel.at("downsample").get<int>();
  } catch (const nlohmann::json::exception& e) {
    throw std::runtime_error(json_path + ": " + e.what());
  }
  if (g.downsample < 1) throw std::invalid_argument("fruxel: --downsample must be >= 1");
  const int iw = W * g.downsample, ih = H * g.downsample;
  if (!a.K.empty() && a.fov_deg != 0) throw std::invalid_argument("fruxel: give --K or --fov, not both");
  if (!a.K.empty()) {
    g.camera = PinholeCamera::FromK((Eigen::Matrix3d() << a.K[0], 0, a.K[2], 0, a.K[1], a.K[3], 0, 0, 1).finished(), iw, ih);
  } else if (a.fov_deg != 0) {
    g.camera = PinholeCamera::FromHorizontalFov(a.fov_deg * M_PI / 180, iw, ih);
  } else if (meta.K) {
    g.camera = PinholeCamera::FromK(*meta.K, iw, ih);
  } else if (need_camera) {
    throw std::invalid_argument((file.empty() ? std::string("fruxel") : file) +
                                ": the voxel conversion needs the camera: --K fx,fy,cx,cy or --fov DEG "
                                "(found automatically for {scene}/fruxel/{im_id}.npy in a gtforge scene folder)");
  } else {
    g.camera = PinholeCamera::FromK(Eigen::Matrix3d::Identity(), iw, ih);  // only the grid size matters
  }
  try {
    g.Check();
  } catch (const std::invalid_argument& e) {
    throw std::invalid_argument((file.empty() ? std::string("fruxel") : file) + ": " + e.what());
  }
  return g;
}

FruxelLabels KindOf(NpyDtype dtype, const SceneMeta& meta) {
  if (meta.found && meta.fruxel.contains("labels")) {
    const std::string l = meta.fruxel["labels"].get<std::string>();
    if (l == "instance") return FruxelLabels::kInstance;
    if (l == "class") return FruxelLabels::kClass;
    if (l == "fraction") return FruxelLabels::kFraction;
    return FruxelLabels::kOccupancy;
  }
  return dtype == NpyDtype::kU1 ? FruxelLabels::kOccupancy : FruxelLabels::kInstance;
}

// uint8 / uint16 labels of a 3-D '|u1' or '<u2' array.
std::vector<uint16_t> Labels(const NpyArray& arr, const std::string& file, const char* expected_shape) {
  if (arr.shape.size() != 3 || (arr.dtype != NpyDtype::kU1 && arr.dtype != NpyDtype::kU2))
    throw std::runtime_error(file + ": expected a '|u1' or '<u2' array of shape " + expected_shape);
  std::vector<uint16_t> l(arr.size());
  for (size_t c = 0; c < l.size(); ++c)
    l[c] = arr.dtype == NpyDtype::kU1 ? static_cast<uint8_t>(arr.data[c])
                                      : static_cast<uint16_t>(static_cast<uint8_t>(arr.data[2 * c]) |
                                                              (static_cast<uint8_t>(arr.data[2 * c + 1]) << 8));
  return l;
}

struct LoadedFruxel {
  FruxelVolume volume;
  NpyDtype dtype = NpyDtype::kU1;
};

LoadedFruxel LoadFruxel(const std::string& file, const GridArgs& a, bool need_camera) {
  const NpyArray arr = ReadNpyOrNpz(file);
  LoadedFruxel out;
  out.volume.labels = Labels(arr, file, "(H, W, D)");
  out.dtype = arr.dtype;
  out.volume.grid = ResolveGrid(a, file, static_cast<int>(arr.shape[1]), static_cast<int>(arr.shape[0]),
                                static_cast<int>(arr.shape[2]), need_camera);
  out.volume.kind = KindOf(arr.dtype, FindSceneMeta(file));
  return out;
}

// Writes labels as `dtype` (.npy, or .npz with member `name` by the extension).
void WriteLabels(const std::string& path, NpyDtype dtype, const std::vector<size_t>& shape,
                 const std::vector<uint16_t>& labels, const char* name) {
  std::string b;
  if (dtype == NpyDtype::kU2) {
    b.assign(reinterpret_cast<const char*>(labels.data()), labels.size() * 2);
  } else {
    b.resize(labels.size());
    for (size_t c = 0; c < b.size(); ++c) b[c] = static_cast<char>(std::min<uint16_t>(labels[c], 255));
  }
  if (HasExtension(path, ".npz")) WriteNpz(path, name, dtype, shape, b.data(), b.size());
  else WriteNpy(path, dtype, shape, b.data(), b.size());
}

struct VoxelArgs {
  double size = 0;
  std::vector<int> dims;
  std::vector<double> origin;
};

void AddVoxelOptions(CLI::App* cmd, VoxelArgs& v) {
  cmd->add_option("--voxel-size", v.size, "voxel edge [m] (default: the fruxel column size at mid depth, "
                                          "(z_near + z_far) / 2 * downsample / fx)");
  cmd->add_option("--voxel-dims", v.dims, "NX,NY,NZ voxels (default: enough to hold the frustum; --from-voxel: the file's shape)")
      ->delimiter(',')->expected(3);
  cmd->add_option("--voxel-origin", v.origin, "X,Y,Z camera-frame corner of voxel (0,0,0) [m] (default: the frustum's "
                                              "bounding box, floored to a multiple of the voxel size)")
      ->delimiter(',')->expected(3);
}

VoxelGrid ResolveVoxelGrid(const VoxelArgs& a, const FruxelGrid& fruxels) {
  const double size = a.size != 0 ? a.size : DefaultVoxelSize(fruxels);
  VoxelGrid v = FrustumVoxelGrid(fruxels, size);
  if (!a.origin.empty()) v.origin = Eigen::Vector3d(a.origin[0], a.origin[1], a.origin[2]);
  if (!a.dims.empty()) {
    v.nx = a.dims[0];
    v.ny = a.dims[1];
    v.nz = a.dims[2];
  }
  v.Check();
  return v;
}

void PrintVoxelGrid(const VoxelGrid& v, long long occupied) {
  std::printf("voxel grid: --voxel-origin %.9g,%.9g,%.9g --voxel-size %.9g --voxel-dims %d,%d,%d "
              "(camera frame, shape (NY, NX, NZ)); %lld non-zero voxels\n",
              v.origin.x(), v.origin.y(), v.origin.z(), v.size, v.nx, v.ny, v.nz, occupied);
}

void AddConvert(CLI::App& fruxel, int& exit_code) {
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
    std::string input, output, to = "depth";
    bool from_voxel = false;
    std::vector<int> fruxel_dims;
    GridArgs grid;
    VoxelArgs voxel;
  };
  auto a = std::make_shared<Args>();
  cmd->add_option("input", a->input, "fruxel .npy/.npz ('|u1' or '<u2', shape (H, W, D)); with --from-voxel a voxel "
                                     ".npy/.npz (shape (NY, NX, NZ))")->required()->check(CLI::ExistingFile);
  cmd->add_option("-o,--output", a->output, "depth: .npy/.npz ('<f4', metres, shape (H, W)) or .png (16-bit, 0.1 mm); "
                                            "silhouette: .png (8-bit 0/255); voxel and fruxel: .npy or .npz (input's dtype)")
      ->required();
  cmd->add_option("--to", a->to, "depth, silhouette or voxel")->check(CLI::IsMember({"depth", "silhouette", "voxel"}));
  cmd->add_flag("--from-voxel", a->from_voxel, "the input is a voxel grid: write the fruxel volume");
  cmd->add_option("--fruxel-dims", a->fruxel_dims, "--from-voxel: W,H,D of the fruxel volume to write")->delimiter(',')->expected(3);
  AddGridOptions(cmd, a->grid);
  AddVoxelOptions(cmd, a->voxel);
  cmd->callback([a, &exit_code] {
    const bool png = HasExtension(a->output, ".png");
    if (a->from_voxel) {
      if (a->fruxel_dims.empty()) throw std::invalid_argument("fruxel convert: --from-voxel needs --fruxel-dims W,H,D");
      if (png) throw std::invalid_argument(a->output + ": a fruxel volume is written as .npy or .npz");
      for (int d : a->fruxel_dims)
        if (d <= 0) throw std::invalid_argument("fruxel convert: --fruxel-dims must be positive");
      const NpyArray arr = ReadNpyOrNpz(a->input);
      VoxelVolume vox;
      vox.labels = Labels(arr, a->input, "(NY, NX, NZ)");
      vox.kind = arr.dtype == NpyDtype::kU1 ? FruxelLabels::kOccupancy : FruxelLabels::kInstance;
      const FruxelGrid g = ResolveGrid(a->grid, "", a->fruxel_dims[0], a->fruxel_dims[1], a->fruxel_dims[2], true);
      VoxelArgs va = a->voxel;
      const std::vector<int> shape_dims{int(arr.shape[1]), int(arr.shape[0]), int(arr.shape[2])};
      if (!va.dims.empty() && va.dims != shape_dims)
        throw std::invalid_argument(a->input + ": shape (" + std::to_string(arr.shape[0]) + ", " + std::to_string(arr.shape[1]) +
                                    ", " + std::to_string(arr.shape[2]) + ") does not match --voxel-dims (NY, NX, NZ order)");
      va.dims = shape_dims;
      vox.grid = ResolveVoxelGrid(va, g);
      const FruxelVolume f = VoxelsToFruxel(vox, g);
      WriteLabels(a->output, arr.dtype, {size_t(g.height()), size_t(g.width()), size_t(g.slices)}, f.labels, "fruxel");
      long long on = 0;
      for (uint16_t l : f.labels) on += l != 0;
      std::printf("wrote %s: fruxel (%d, %d, %d), %lld non-zero cells\n", a->output.c_str(), g.height(), g.width(),
                  g.slices, on);
      exit_code = 0;
      return;
    }
    const LoadedFruxel in = LoadFruxel(a->input, a->grid, a->to == "voxel");
    const FruxelVolume& v = in.volume;
    if (a->to == "voxel") {
      if (png) throw std::invalid_argument(a->output + ": a voxel grid is written as .npy or .npz");
      const VoxelGrid grid = ResolveVoxelGrid(a->voxel, v.grid);
      const VoxelVolume vox = FruxelToVoxels(v, grid);
      WriteLabels(a->output, in.dtype, {size_t(grid.ny), size_t(grid.nx), size_t(grid.nz)}, vox.labels, "voxels");
      long long on = 0;
      for (uint16_t l : vox.labels) on += l != 0;
      PrintVoxelGrid(grid, on);
    } else if (a->to == "silhouette") {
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
      } else if (HasExtension(a->output, ".npz")) {
        WriteNpz(a->output, "depth", NpyDtype::kF4, {size_t(d.height), size_t(d.width)}, d.data.data(), d.data.size() * 4);
      } else {
        WriteNpy(a->output, NpyDtype::kF4, {size_t(d.height), size_t(d.width)}, d.data.data(), d.data.size() * 4);
      }
    }
    exit_code = 0;
  });
}

void AddShow(CLI::App& fruxel, int& exit_code) {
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
    std::string input, output, rgb;
    std::vector<int> slices;
    int count = 8, scale = 0, columns = 4;
    GridArgs grid;
  };
  auto a = std::make_shared<Args>();
  cmd->add_option("input", a->input, "fruxel .npy/.npz ('|u1' or '<u2', shape (H, W, D))")->required()->check(CLI::ExistingFile);
  cmd->add_option("-o,--output", a->output, "the PNG to write")->required();
  cmd->add_option("--rgb", a->rgb, "the frame's colour image (default: {scene}/rgb/{im_id}.png|jpg for a file in a scene "
                                   "folder)")->check(CLI::ExistingFile);
  cmd->add_option("--slices", a->slices, "slice indices to show, e.g. 0,16,32 (default: --count slices spread over "
                                         "the occupied range)")->delimiter(',');
  cmd->add_option("--count", a->count, "how many slices by default (8)")->check(CLI::PositiveNumber);
  cmd->add_option("--scale", a->scale, "pixels per fruxel column side (default: thumbnails at least 160 px wide)")
      ->check(CLI::PositiveNumber);
  cmd->add_option("--columns", a->columns, "thumbnails per row (4)")->check(CLI::PositiveNumber);
  AddGridOptions(cmd, a->grid);
  cmd->callback([a, &exit_code] {
    if (!HasExtension(a->output, ".png")) throw std::invalid_argument(a->output + ": fruxel show writes a .png");
    const LoadedFruxel in = LoadFruxel(a->input, a->grid, false);
    const FruxelVolume& v = in.volume;
    Image8 rgb;
    std::string rgb_path = a->rgb;
    if (rgb_path.empty()) {
      const fs::path file(a->input), scene = file.parent_path().parent_path();
      if (file.parent_path().filename() == "fruxel")
        for (const char* ext : {".png", ".jpg"})
          if (fs::exists(scene / "rgb" / (file.stem().string() + ext))) {
            rgb_path = (scene / "rgb" / (file.stem().string() + ext)).string();
            break;
          }
    }
    if (!rgb_path.empty()) rgb = ReadPng8(rgb_path);
    FruxelSheetOptions o;
    o.slices = a->slices.empty() ? DefaultSheetSlices(v, a->count) : a->slices;
    o.scale = a->scale > 0 ? a->scale : std::max(1, (160 + v.grid.width() - 1) / v.grid.width());
    o.columns = a->columns;
    o.rgb = rgb.empty() ? nullptr : &rgb;
    const Image8 sheet = DrawFruxelSheet(v, o);
    WritePng(a->output, sheet);
    std::printf("wrote %s: %dx%d, %zu slice(s)%s%s\n", a->output.c_str(), sheet.width, sheet.height, o.slices.size(),
                rgb_path.empty() ? "" : " next to ", rgb_path.c_str());
    exit_code = 0;
  });
}

}  // namespace

void AddFruxelCommand(CLI::App& app, int& exit_code) {
  auto* cmd = app.add_subcommand(
      "fruxel",
      "Fruxel (frustum voxel, Z-GAN) volumes for every frame of a BOP dataset by all-hits ray casting: "
      "DATASET/{split}/{scene}/fruxel/{im_id}.npy (shape (H, W, D), slice 0 nearest) + scene_fruxel.json, "
      "and/or the Z-GAN layout ColorImages/ + FruxelModels/. Subcommands: convert, show "
      "(the benchmark is `gtforge bench fruxel`).");
  cmd->footer(
      "Examples:\n"
      "  gtforge fruxel out/demo --near 0.3 --far 1.5 --slices 128 --downsample 4\n"
      "  gtforge fruxel out/demo --zgan out/zgan --zgan-only          # Z-GAN's ColorImages/ + FruxelModels/\n"
      "  gtforge fruxel out/demo --labels instance --npz --overwrite  # compressed, gt_id + 1 per cell");
  cmd->require_subcommand(0, 1);
  struct Args {
    std::string dataset;
    int threads = DefaultThreadCount();
  };
  auto a = std::make_shared<Args>();
  auto f = std::make_shared<FruxelCliArgs>();
  cmd->add_option("dataset", a->dataset, "BOP dataset folder (camera.json, models/, {split}/{scene}/)");
  AddFruxelCliOptions(cmd, f, "--");
  cmd->add_option("-j,--threads", a->threads, "worker threads (default: all cores)")->check(CLI::PositiveNumber);
  cmd->add_flag("--overwrite", f->o.overwrite, "replace existing fruxel outputs");
  cmd->add_flag("-q,--quiet", f->o.quiet, "no progress output");
  AddConvert(*cmd, exit_code);
  AddShow(*cmd, exit_code);
  cmd->callback([cmd, a, f, &exit_code] {
    if (!cmd->get_subcommands().empty()) return;
    if (a->dataset.empty()) throw CLI::RequiredError("dataset");
    if (a->dataset == "bench" && !fs::exists(a->dataset))
      throw std::invalid_argument("fruxel: the benchmark moved: run `gtforge bench fruxel`");
    FruxelDatasetOptions o = ToFruxelDatasetOptions(*f, "--");
    o.dataset = a->dataset;
    o.slicer.threads = a->threads;
    const FruxelDatasetSummary s = RunFruxelDataset(o);
    std::printf("fruxel: %d scene(s), %d frame(s), %lld rays (%lld unbalanced), %.2f s (%.1f volumes/s)\n", s.scenes,
                s.frames, s.rays, s.unbalanced_rays, s.seconds, s.frames / std::max(s.seconds, 1e-9));
    exit_code = 0;
  });
}

}  // namespace gtforge
