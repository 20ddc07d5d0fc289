// ImVoxelNet / ImVoxelENet targets (DESIGN.md §4.7, seed 000 §4.2-4.3), computed in float32 the way
// ImVoxelNet's torch code does, so indices agree with it bit for bit (up to the summation order
// of a BLAS matrix product, see BackProject):
//   ImVoxelExtrinsic   ScanNetMultiViewDataset.get_data_info: float32(inv(float32(A) @ camera_to_world))
//   ImVoxelProjection  ImVoxelNet._compute_projection: K[:3,:3] with rows 0-1 divided by
//                      ori_height / (img_height / stride), times extrinsic[:3]
//   GridPoints         get_points: point (i, j, k) = origin - n/2 * s + (i, j, k) * s (not the cell
//                      centre), stored (3, Nx, Ny, Nz); voxel v = (i * Ny + j) * Nz + k
//   BackProject        backproject: u = round(x / z), v = round(y / z) with round half to even
//                      (torch.round), valid iff 0 <= u < W, 0 <= v < H, z > 0 on the feature map
//                      W x H = img_width / stride x img_height / stride (integer division)
//   SampleRays         seed 000 §4.3, see below.
#pragma once

#include <Eigen/Core>
#include <array>
#include <cstddef>
#include <cstdint>
#include <vector>

#include "libdata/random.h"

namespace gtforge {

struct VoxelGridSpec {
  std::array<int, 3> n{{40, 40, 16}};
  std::array<float, 3> voxel_size{{0.16f, 0.16f, 0.16f}};
  std::array<float, 3> origin{{0.0f, 0.0f, 0.5f}};  // ImVoxelNet's ScanNet origin
  size_t count() const { return static_cast<size_t>(n[0]) * n[1] * n[2]; }
  // Throws std::invalid_argument naming the field: n in [1, 1024], s finite > 0, origin finite.
  void Check() const;
};

// (3, Nx, Ny, Nz) float32, C order.
std::vector<float> GridPoints(const VoxelGridSpec& grid);

using Extrinsic = std::array<float, 16>;   // 4x4 row-major, cam_from_aligned
using Projection = std::array<float, 12>;  // 3x4 row-major, feature pixels from aligned points

Extrinsic ImVoxelExtrinsic(const Eigen::Matrix4d& axis_align, const Eigen::Matrix4d& camera_to_world);
// `intrinsic`: the 4x4 (or 3x3 in the top-left) colour intrinsic of the original image of
// height ori_height; img_height: the height after ImVoxelNet's Resize. Throws on bad sizes.
Projection ImVoxelProjection(const Eigen::Matrix4d& intrinsic, const Extrinsic& extrinsic, int ori_height,
                             int img_height, int stride);

// The feature-map pixel each grid point takes its feature from, per view.
struct BackProjection {
  int views = 0, width = 0, height = 0;  // feature map W x H
  size_t voxels = 0;
  std::vector<int32_t> pixel;         // (views, voxels): v * W + u, or -1 where invalid
  std::vector<float> depth;           // (views, voxels): z (camera depth [m] for K' with row 2 = e3)
  std::vector<int32_t> valid_count;   // (voxels): number of views with a valid pixel (mask M);
                                      // int32, which torch 1.13 can hold (it has no uint16)
};

// `points`: GridPoints (3 x voxels). x = P[0]·[p;1] is summed left to right in float32, as a
// naive float32 loop does; a BLAS may sum in another order, so a u whose x / z lies within an ulp
// of a half-integer can round the other way there (the tests count such voxels: none or a few).
BackProjection BackProject(const std::vector<float>& points, const std::vector<Projection>& projections,
                           int width, int height);

// Seed 000 §4.3 ray sampling. A ray is a (view, feature pixel); it *meets* a voxel when that
// voxel's grid point back-projects to the pixel in that view (BackProjection.pixel), i.e. the
// voxels that take this pixel's feature. Along the ray the voxels are ordered by their depth z:
// `first` is the nearest (lowest voxel index among equal depths), `last` the farthest (highest
// voxel index among equal depths), so first != last whenever a ray meets >= 2 voxels.
// Candidates: every (view, pixel) of the pooled views whose ray meets >= 2 voxels, in (view, v, u)
// order. n_r of them are drawn distinct (the first steps of a seeded Fisher-Yates shuffle), or
// with replacement when there are fewer than n_r; none when there are no candidates.
struct SampledRays {
  size_t candidates = 0;            // rays meeting >= 2 voxels, before the draw
  std::vector<int32_t> view;        // (n)
  std::vector<int32_t> uv;          // (n, 2) feature pixel
  std::vector<int32_t> voxels_met;  // (n)
  std::vector<int32_t> voxel;       // (n, 2) first, last voxel index
  std::vector<int32_t> ijk;         // (n, 2, 3) grid indices of first, last
  std::vector<float> xyz;           // (n, 2, 3) grid point positions of first, last (aligned frame)
  size_t size() const { return view.size(); }
};

SampledRays SampleRays(const BackProjection& bp, const std::vector<float>& points, const VoxelGridSpec& grid,
                       size_t n_rays, Random& rng);

}  // namespace gtforge
