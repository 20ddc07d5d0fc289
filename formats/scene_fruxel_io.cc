#include "formats/scene_fruxel_io.h"

#include <stdexcept>
#include <string>

#include "formats/dataset_paths.h"
#include "formats/json_reader.h"
#include "formats/npz.h"

namespace gtforge {
namespace fs = std::filesystem;

SceneFruxelInfo ReadSceneFruxel(const fs::path& path) {
  const nlohmann::json root = ParseJsonFile(path);
  const JsonRef r(root, path.string());
  SceneFruxelInfo info;
  info.z_near = r["z_near"].NumberIn(1e-9, 1e9);
  info.z_far = r["z_far"].NumberIn(1e-9, 1e9);
  if (!(info.z_near < info.z_far)) r["z_far"].Fail("expected z_far > z_near (" + std::to_string(info.z_near) + ")");
  info.slices = r["slices"].IntIn(1, 65535);
  info.downsample = r["downsample"].IntIn(1, 1 << 16);
  info.width = r["width"].IntIn(1, 1 << 20);
  info.height = r["height"].IntIn(1, 1 << 20);
  if (auto l = r.Find("labels")) {
    const std::string s = l->String();
    if (s == "occupancy") info.labels = FruxelLabels::kOccupancy;
    else if (s == "instance") info.labels = FruxelLabels::kInstance;
    else if (s == "class") info.labels = FruxelLabels::kClass;
    else if (s == "fraction") info.labels = FruxelLabels::kFraction;
    else l->Fail("expected occupancy, instance, class or fraction, got \"" + s + "\"");
  }
  if (auto f = r.Find("files")) info.npz = f->String().find(".npz") != std::string::npos;
  return info;
}

fs::path FruxelFilePath(const fs::path& scene_dir, const SceneFruxelInfo& info, int im_id) {
  return scene_dir / "fruxel" / (PadId(im_id, 6) + (info.npz ? ".npz" : ".npy"));
}

FruxelVolume ReadFrameFruxel(const fs::path& scene_dir, const SceneFruxelInfo& info, int im_id,
                             const Eigen::Matrix3d& K, int width, int height) {
  const fs::path file = FruxelFilePath(scene_dir, info, im_id);
  if (!fs::is_regular_file(file))
    throw std::runtime_error(file.string() + ": missing (scene_fruxel.json is there; run `gtforge fruxel DATASET "
                             "--overwrite` to write every frame's volume)");
  FruxelVolume v;
  v.kind = info.labels;
  v.grid.z_near = info.z_near;
  v.grid.z_far = info.z_far;
  v.grid.slices = info.slices;
  v.grid.downsample = info.downsample;
  v.grid.camera = PinholeCamera::FromK(K, width, height);
  try {
    v.grid.Check();
  } catch (const std::invalid_argument& e) {
    throw std::runtime_error((scene_dir / "scene_fruxel.json").string() + ": " + e.what());
  }
  if (v.grid.width() != info.width || v.grid.height() != info.height)
    throw std::runtime_error((scene_dir / "scene_fruxel.json").string() + ": width x height " +
                             std::to_string(info.width) + "x" + std::to_string(info.height) + " is not the image " +
                             std::to_string(width) + "x" + std::to_string(height) + " / downsample " +
                             std::to_string(info.downsample));
  const NpyArray a = ReadNpyOrNpz(file, "fruxel");
  const std::vector<size_t> shape{size_t(info.height), size_t(info.width), size_t(info.slices)};
  if (a.shape != shape || (a.dtype != NpyDtype::kU1 && a.dtype != NpyDtype::kU2))
    throw std::runtime_error(file.string() + ": expected a '|u1' or '<u2' array of shape (" +
                             std::to_string(shape[0]) + ", " + std::to_string(shape[1]) + ", " +
                             std::to_string(shape[2]) + ") as scene_fruxel.json says");
  v.labels.resize(a.size());
  const auto* b = reinterpret_cast<const uint8_t*>(a.data.data());
  if (a.dtype == NpyDtype::kU1)
    for (size_t c = 0; c < v.labels.size(); ++c) v.labels[c] = b[c];
  else
    for (size_t c = 0; c < v.labels.size(); ++c) v.labels[c] = static_cast<uint16_t>(b[2 * c] | (b[2 * c + 1] << 8));
  return v;
}

}  // namespace gtforge
