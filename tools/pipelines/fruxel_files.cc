#include "tools/pipelines/fruxel_files.h"

#include <Eigen/Core>
#include <cmath>
#include <filesystem>
#include <nlohmann/json.hpp>
#include <stdexcept>

#include "formats/atomic_file.h"
#include "formats/bop_io.h"
#include "formats/fruxel_sheet.h"
#include "formats/image_io.h"
#include "formats/json_reader.h"
#include "formats/npy.h"
#include "formats/npz.h"
#include "formats/output_folder.h"
#include "libdata/fruxel_convert.h"
#include "tools/pipelines/usage_error.h"

namespace gtforge {

namespace {

namespace fs = std::filesystem;

bool HasExtension(const std::string& path, const char* ext) { return fs::path(path).extension() == ext; }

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
FruxelGrid ResolveGrid(const FruxelGridSource& a, const std::string& file, int W, int H, int D, bool need_camera) {
  const SceneMeta meta = file.empty() ? SceneMeta{} : FindSceneMeta(file);
  FruxelGrid g;
  g.slices = D;
  g.z_near = a.z_near.value_or(0.3);
  g.z_far = a.z_far.value_or(1.5);
  g.downsample = a.downsample.value_or(1);
  const std::string json_path = (fs::path(file).parent_path().parent_path() / "scene_fruxel.json").string();
  try {
    if (meta.found && !a.z_near) g.z_near = meta.fruxel.at("z_near").get<double>();
    if (meta.found && !a.z_far) g.z_far = meta.fruxel.at("z_far").get<double>();
    if (meta.found && !a.downsample) g.downsample = meta.fruxel.at("downsample").get<int>();
  } catch (const nlohmann::json::exception& e) {
    throw std::runtime_error(json_path + ": " + e.what());
  }
  if (a.downsample && *a.downsample < 1) throw UsageError("fruxel: --downsample must be >= 1");
  if (g.downsample < 1) throw std::runtime_error(json_path + ": fruxel.downsample must be >= 1");
  const int iw = W * g.downsample, ih = H * g.downsample;
  if (!a.K.empty() && a.fov_deg != 0) throw UsageError("fruxel: give --K or --fov, not both");
  if (!a.K.empty()) {
    g.camera = PinholeCamera::FromK((Eigen::Matrix3d() << a.K[0], 0, a.K[2], 0, a.K[1], a.K[3], 0, 0, 1).finished(), iw, ih);
  } else if (a.fov_deg != 0) {
    g.camera = PinholeCamera::FromHorizontalFov(a.fov_deg * M_PI / 180, iw, ih);
  } else if (meta.K) {
    g.camera = PinholeCamera::FromK(*meta.K, iw, ih);
  } else if (need_camera) {
    throw UsageError((file.empty() ? std::string("fruxel") : file) +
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

LoadedFruxel LoadFruxel(const std::string& file, const FruxelGridSource& a, bool need_camera) {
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

VoxelGrid ResolveVoxelGrid(const VoxelGridSource& a, const FruxelGrid& fruxels) {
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

}  // namespace

FruxelGrid ResolveFruxelGrid(const FruxelGridSource& source, const std::string& file, int W, int H, int D) {
  return ResolveGrid(source, file, W, H, D, /*need_camera=*/true);
}

FruxelConvertSummary RunFruxelConvert(const FruxelConvertOptions& options) {
  const FruxelConvertOptions* a = &options;
  const bool png = HasExtension(a->output, ".png");
  FruxelConvertSummary summary;
  StagedFile out(a->output, a->overwrite);  // checked now, published at the end
  if (a->from_voxel) {
    if (a->fruxel_dims.empty()) throw UsageError("fruxel convert: --from-voxel needs --fruxel-dims W,H,D");
    if (png) throw UsageError(a->output + ": a fruxel volume is written as .npy or .npz");
    for (int d : a->fruxel_dims)
      if (d <= 0) throw UsageError("fruxel convert: --fruxel-dims must be positive");
    const NpyArray arr = ReadNpyOrNpz(a->input);
    VoxelVolume vox;
    vox.labels = Labels(arr, a->input, "(NY, NX, NZ)");
    vox.kind = arr.dtype == NpyDtype::kU1 ? FruxelLabels::kOccupancy : FruxelLabels::kInstance;
    const FruxelGrid g = ResolveGrid(a->grid, "", a->fruxel_dims[0], a->fruxel_dims[1], a->fruxel_dims[2], true);
    VoxelGridSource va = a->voxel;
    const std::vector<int> shape_dims{int(arr.shape[1]), int(arr.shape[0]), int(arr.shape[2])};
    if (!va.dims.empty() && va.dims != shape_dims)
      throw UsageError(a->input + ": shape (" + std::to_string(arr.shape[0]) + ", " + std::to_string(arr.shape[1]) +
                       ", " + std::to_string(arr.shape[2]) + ") does not match --voxel-dims (NY, NX, NZ order)");
    va.dims = shape_dims;
    vox.grid = ResolveVoxelGrid(va, g);
    const FruxelVolume f = VoxelsToFruxel(vox, g);
    WriteLabels(out.path().string(), arr.dtype, {size_t(g.height()), size_t(g.width()), size_t(g.slices)}, f.labels, "fruxel");
    out.Commit();
    for (uint16_t l : f.labels) summary.nonzero += l != 0;
    summary.width = g.width();
    summary.height = g.height();
    summary.slices = g.slices;
    return summary;
  }
  const LoadedFruxel in = LoadFruxel(a->input, a->grid, a->to == FruxelTarget::kVoxel);
  const FruxelVolume& v = in.volume;
  if (a->to == FruxelTarget::kVoxel) {
    if (png) throw UsageError(a->output + ": a voxel grid is written as .npy or .npz");
    const VoxelGrid grid = ResolveVoxelGrid(a->voxel, v.grid);
    const VoxelVolume vox = FruxelToVoxels(v, grid);
    WriteLabels(out.path().string(), in.dtype, {size_t(grid.ny), size_t(grid.nx), size_t(grid.nz)}, vox.labels, "voxels");
    for (uint16_t l : vox.labels) summary.nonzero += l != 0;
    summary.voxel_grid = grid;
  } else if (a->to == FruxelTarget::kSilhouette) {
    if (!png) throw UsageError(a->output + ": a silhouette is written as .png");
    Image8 s = FruxelSilhouette(v);
    for (auto& x : s.data) x = x ? 255 : 0;
    WritePng(out.path(), s);
  } else {
    const ImageF d = FruxelDepth(v);
    if (png) {
      Image16 d16(d.width, d.height, 1, 0);
      for (size_t p = 0; p < d.data.size(); ++p) d16.data[p] = static_cast<uint16_t>(std::lround(d.data[p] * 1e4));
      WritePng16(out.path(), d16);
    } else if (HasExtension(a->output, ".npz")) {
      WriteNpz(out.path(), "depth", NpyDtype::kF4, {size_t(d.height), size_t(d.width)}, d.data.data(), d.data.size() * 4);
    } else {
      WriteNpy(out.path(), NpyDtype::kF4, {size_t(d.height), size_t(d.width)}, d.data.data(), d.data.size() * 4);
    }
  }
  out.Commit();
  return summary;
}

FruxelShowSummary RunFruxelShow(const FruxelShowOptions& options) {
  const FruxelShowOptions* a = &options;
  if (!HasExtension(a->output, ".png")) throw UsageError(a->output + ": fruxel show writes a .png");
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
  StagedFile out(a->output, a->overwrite);
  WritePng(out.path(), sheet);
  out.Commit();
  return {sheet.width, sheet.height, o.slices.size(), rgb_path};
}

}  // namespace gtforge
