// Fruxel volume <-> Cartesian voxel grid in camera space (DESIGN.md §3.2, Z-GAN, Knyaz et al., "Image-to-Voxel Model Translation with Conditional Adversarial Networks", §4.1, eq. 1).
//
// Voxel grid: an axis-aligned box of Nx x Ny x Nz cubic voxels of edge `size` in the camera frame
// (OpenCV: x right, y down, z forward, metres). `origin` is the camera-frame position of the
// outer corner of voxel (0, 0, 0) (its minimum x, y, z); voxel (x, y, z) has its centre at
// origin + (x + 0.5, y + 0.5, z + 0.5) * size. Labels are stored (Ny, Nx, Nz) in C order, depth
// last like a fruxel volume: label(x, y, z) at index (y Nx + x) Nz + z. 0 = empty.
//
// Fruxel -> voxel (FruxelToVoxels): each voxel centre p = (X, Y, Z) is projected through the
// grid's camera K: u = fx X / Z + cx, v = fy Y / Z + cy; it falls in column
// i = floor((u + 0.5) / f), j = floor((v + 0.5) / f) (f = downsample; column i covers
// u in [f i - 0.5, f i + f - 0.5]) and slice k = floor((Z - z_n) / s_z); the voxel takes that
// fruxel cell's label, or 0 when p lies outside the frustum between z_n and z_f (or Z <= 0).
// Nearest-cell sampling: labels are never blended.
// This is the paper's "scale each deeper slice by k = z_n / (z_n + s_z)" done exactly: a fruxel
// slice at depth z covers a camera-space square that grows as z / fx, so, relative to the
// slice in front of it, slice n is scaled by (z_n + (n - 1) s_z) / (z_n + n s_z)
// (FruxelSliceScale); for n = 1 that is the paper's k. Compounding the constant k over n slices
// (k^n) is only a first-order approximation of the true z_n / (z_n + n s_z) and drifts badly on
// deep grids (z_n = 2, z_f = 12, d = 128: k^128 = 0.0075 against 2 / 12 = 0.167), so gtforge uses
// the projection, which is exact for every slice.
//
// Voxel -> fruxel (VoxelsToFruxel): each fruxel cell centre (the column ray at the slice's centre
// depth, FruxelGrid::CellCentre) takes the label of the voxel that contains it, or 0 outside the
// voxel box.
//
// Round trips: where voxels are no larger than the fruxel cells (in x, y and z), fruxel -> voxel
// -> fruxel is exact for every cell whose centre's voxel lies inside the box (the voxel containing
// a cell centre has its own centre within half a voxel of it, hence inside the same cell). Where
// voxels are larger (near the camera, the cells shrink with depth), some cells are skipped and
// the boundary loses cells. DefaultVoxelSize picks the lateral cell size at mid depth.
#pragma once

#include <Eigen/Core>
#include <cstddef>
#include <cstdint>
#include <vector>

#include "libdata/fruxel_grid.h"

namespace gtforge {

struct VoxelGrid {
  Eigen::Vector3d origin = Eigen::Vector3d::Zero();  // camera frame, corner of voxel (0, 0, 0) [m]
  double size = 0.01;                                // voxel edge [m]
  int nx = 0, ny = 0, nz = 0;

  // Throws std::invalid_argument naming the bad field.
  void Check() const;
  size_t voxel_count() const { return static_cast<size_t>(nx) * ny * nz; }
  size_t Index(int x, int y, int z) const { return (static_cast<size_t>(y) * nx + x) * nz + z; }
  Eigen::Vector3d Centre(int x, int y, int z) const {
    return origin + (Eigen::Vector3d(x, y, z) + Eigen::Vector3d::Constant(0.5)) * size;
  }
  // The voxel containing camera-frame point p; false when p is outside the box.
  bool Locate(const Eigen::Vector3d& p, int* x, int* y, int* z) const;
};

struct VoxelVolume {
  VoxelGrid grid;
  FruxelLabels kind = FruxelLabels::kOccupancy;
  std::vector<uint16_t> labels;  // (Ny, Nx, Nz) C order, grid.voxel_count() values

  uint16_t at(int x, int y, int z) const { return labels[grid.Index(x, y, z)]; }
};

// The scale of slice n's footprint relative to slice n - 1: (z_n + (n - 1) s_z) / (z_n + n s_z).
// For n = 1 this is the paper's k = z_n / (z_n + s_z). n >= 1.
double FruxelSliceScale(const FruxelGrid& grid, int n);

// Lateral size of a fruxel column at camera depth z [m]: f z / max(fx, fy) (the smaller side).
double FruxelColumnSize(const FruxelGrid& grid, double z);

// The lateral column size at mid depth (z_n + z_f) / 2: voxels of this size are as large as the
// fruxel cells in the middle of the grid.
double DefaultVoxelSize(const FruxelGrid& grid);

// The smallest voxel box of edge `size` (origin on multiples of `size`) that holds the whole
// frustum between z_n and z_f. Throws std::invalid_argument for a bad size or a box over 2^31
// voxels.
VoxelGrid FrustumVoxelGrid(const FruxelGrid& grid, double size);

// The cell (i, j, k) of `grid` that contains camera-frame point p; false outside the frustum.
bool LocateFruxel(const FruxelGrid& grid, const Eigen::Vector3d& p, int* i, int* j, int* k);

// Fruxel -> voxel (see above). Throws std::invalid_argument for bad grids or a label count that
// does not match the fruxel grid.
VoxelVolume FruxelToVoxels(const FruxelVolume& fruxels, const VoxelGrid& voxels);

// Voxel -> fruxel (see above).
FruxelVolume VoxelsToFruxel(const VoxelVolume& voxels, const FruxelGrid& fruxels);

}  // namespace gtforge
