// The ImVoxelNet / ImVoxelENet encoder (DESIGN.md §4.7): one scene's drawn views -> the arrays a
// training step needs, all from libdata/imvoxel.h. With n views, N = Nx*Ny*Nz voxels, R rays,
// feature map H' x W' = img_height / stride x img_width / stride:
//   intrinsic    (4, 4)  f32  the colour intrinsic as read (ImVoxelNet lidar2img.intrinsic)
//   extrinsic    (n, 4, 4) f32  float32(inv(axis_align @ camera_to_world)) per view
//   projection   (n, 3, 4) f32  _compute_projection (intrinsic scaled to the feature stride)
//   feature_size (2)     i32  H', W'
//   points       (3, Nx, Ny, Nz) f32  get_points
//   pixel        (n, Nx, Ny, Nz) i32  v * W' + u of the feature each voxel takes, -1 invalid
//   valid_count  (Nx, Ny, Nz) i32  views with a valid pixel (the mask M is valid_count > 0)
//   ray_view (R) i32, ray_uv (R, 2) i32 feature pixel (u, v), ray_voxels_met (R) i32,
//   ray_voxel (R, 2) i32 first/last voxel index, ray_ijk (R, 2, 3) i32, ray_xyz (R, 2, 3) f32
//   info: ray_candidates (rays meeting >= 2 voxels before the draw)
#pragma once

#include <Eigen/Core>
#include <cstddef>
#include <vector>

#include "libdata/batch.h"
#include "libdata/imvoxel.h"
#include "libdata/random.h"

namespace gtforge {

struct ImVoxelCameras {
  Eigen::Matrix4d intrinsic = Eigen::Matrix4d::Identity();
  Eigen::Matrix4d axis_align = Eigen::Matrix4d::Identity();
  std::vector<Eigen::Matrix4d> camera_to_world;  // the drawn views, in draw order
  int ori_height = 0;                   // height of the images as stored (ori_shape[0])
  int img_width = 0, img_height = 0;    // after ImVoxelNet's Resize (img_shape)
  int stride = 4;
};

struct ImVoxelEncoderOptions {
  VoxelGridSpec grid;
  size_t rays = 1000;  // n_r; 0: no ray sampling
};

// Appends the arrays above to `batch`. Throws std::invalid_argument on inconsistent sizes.
void EncodeImVoxel(const ImVoxelCameras& cameras, const ImVoxelEncoderOptions& options, Random& ray_rng,
                   Batch& batch);

}  // namespace gtforge
