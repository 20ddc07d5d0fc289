// `gtforge fruxel convert` and `gtforge fruxel show`: single fruxel files (shape (H, W, D),
// '|u1' or '<u2', .npy or .npz) converted to a depth map, a silhouette or a Cartesian voxel grid
// (and a voxel grid back to fruxels), or drawn as a PNG contact sheet (formats/fruxel_sheet.h).
// A file's grid comes from explicit values, else from the gtforge scene folder it sits in
// ({scene}/fruxel/{im_id}.npy beside {scene}/scene_fruxel.json and {scene}/scene_camera.json).
// The output file is written through StagedFile (replaced only with overwrite, if gtforge wrote it).
#pragma once

#include <optional>
#include <string>
#include <vector>

#include "libdata/fruxel_voxel.h"

namespace gtforge {

// What describes a fruxel file's grid; unset values come from the scene folder, else defaults.
struct FruxelGridSource {
  std::optional<double> z_near, z_far;  // defaults 0.3, 1.5 m
  std::optional<int> downsample;        // default 1
  std::vector<double> K;                // fx, fy, cx, cy of the image (or empty)
  double fov_deg = 0;                   // instead of K: the symmetric horizontal field of view
};

// The voxel grid of a conversion; zero / empty values are derived from the fruxel grid.
struct VoxelGridSource {
  double size = 0;             // default: the fruxel column size at mid depth
  std::vector<int> dims;       // NX, NY, NZ (default: enough to hold the frustum)
  std::vector<double> origin;  // camera-frame corner of voxel (0, 0, 0) [m]
};

// The grid of a W x H x D fruxel volume in `file`: the values given in `source`, else those of the
// gtforge scene folder the file sits in, else the defaults. The camera must be known (scene folder,
// K or fov): UsageError naming --K / --fov otherwise.
FruxelGrid ResolveFruxelGrid(const FruxelGridSource& source, const std::string& file, int W, int H, int D);

enum class FruxelTarget { kDepth, kSilhouette, kVoxel };

struct FruxelConvertOptions {
  std::string input, output;
  FruxelTarget to = FruxelTarget::kDepth;
  bool from_voxel = false;       // the input is a voxel grid (NY, NX, NZ): write fruxels
  std::vector<int> fruxel_dims;  // from_voxel: W, H, D of the fruxel volume
  FruxelGridSource grid;
  VoxelGridSource voxel;
  bool overwrite = false;
};

struct FruxelConvertSummary {
  long long nonzero = 0;                 // non-zero cells / voxels written (voxel and fruxel outputs)
  std::optional<VoxelGrid> voxel_grid;   // the grid written by --to voxel
  int width = 0, height = 0, slices = 0; // the fruxel volume written by from_voxel
};

FruxelConvertSummary RunFruxelConvert(const FruxelConvertOptions& options);

struct FruxelShowOptions {
  std::string input, output, rgb;  // rgb: default {scene}/rgb/{im_id}.png|jpg when found
  std::vector<int> slices;         // default: `count` spread over the occupied range
  int count = 8, scale = 0, columns = 4;
  FruxelGridSource grid;
  bool overwrite = false;
};

struct FruxelShowSummary {
  int width = 0, height = 0;
  size_t slices = 0;
  std::string rgb;  // the colour image drawn beside, if any
};

FruxelShowSummary RunFruxelShow(const FruxelShowOptions& options);

}  // namespace gtforge
