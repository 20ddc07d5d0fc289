// Reading the fruxel volumes `gtforge fruxel DATASET` writes into BOP scene folders
// (tools/pipelines/fruxel_dataset.h): {scene}/scene_fruxel.json with the grid parameters and
// {scene}/fruxel/{im_id:06d}.npy (or .npz, member 'fruxel'), shape (H, W, D), '|u1' or '<u2'.
#pragma once

#include <Eigen/Core>
#include <filesystem>

#include "libdata/fruxel_grid.h"

namespace gtforge {

// The members of scene_fruxel.json a reader needs.
struct SceneFruxelInfo {
  double z_near = 0, z_far = 0;
  int slices = 0, downsample = 1, width = 0, height = 0;  // width, height: fruxel columns (W, H)
  FruxelLabels labels = FruxelLabels::kOccupancy;
  bool npz = false;  // files are fruxel/{im_id:06d}.npz
};

// Throws std::runtime_error naming the file and the field (finite near < far, slices in
// [1, 65535], downsample >= 1, labels one of occupancy|instance|class|fraction).
SceneFruxelInfo ReadSceneFruxel(const std::filesystem::path& path);

// fruxel/{im_id:06d}.npy or .npz of `scene_dir`, as `info` says.
std::filesystem::path FruxelFilePath(const std::filesystem::path& scene_dir, const SceneFruxelInfo& info, int im_id);

// The volume of frame `im_id`: its grid from `info`, the frame's K and the image size
// (width x height pixels, which the downsample must divide into info's W x H); throws
// std::runtime_error naming the file when it is missing or its dtype or shape disagree.
FruxelVolume ReadFrameFruxel(const std::filesystem::path& scene_dir, const SceneFruxelInfo& info, int im_id,
                             const Eigen::Matrix3d& K, int width, int height);

}  // namespace gtforge
