// Fruxel (frustum voxel) grids, Z-GAN convention (DESIGN.md §3.2, Z-GAN, Knyaz et al. 2018, §4.1).
//
// A fruxel grid cuts the camera frustum into W x H columns and D depth slices:
// - XY: the image grid (camera K, width x height) downsampled by an integer factor f. Column
//   (i, j) (i across, j down) is the block of image pixels [f i, f i + f) x [f j, f j + f); its
//   centre in OpenCV pixel coordinates (pixel centres at integers, DESIGN.md §2) is
//   u = f i + (f - 1) / 2, v = f j + (f - 1) / 2, and the column's ray is K^-1 (u, v, 1).
//   The block covers u in [f i - 0.5, f i + f - 0.5].
// - Z: camera depth (not distance along the ray), s_z = (z_far - z_near) / D; slice k covers
//   [z_near + k s_z, z_near + (k + 1) s_z), slice 0 nearest.
// The paper's {z_n, z_f, d, alpha} is FromFov: a square N x N image with a symmetric field of
// view alpha across it and f = 1.
// Volumes are stored (H, W, D) in C order: label(i, j, k) at index (j W + i) D + k.
#pragma once

#include <cmath>
#include <cstddef>
#include <cstdint>
#include <stdexcept>
#include <string>
#include <vector>

#include "libdata/camera.h"

namespace gtforge {

struct FruxelGrid {
  double z_near = 0.3, z_far = 1.5;  // metres, camera depth
  int slices = 128;                  // D
  PinholeCamera camera;              // the image the grid is aligned with
  int downsample = 1;                // f: image pixels per column side

  // Throws std::invalid_argument naming the bad parameter.
  void Check() const {
    if (!std::isfinite(z_near) || !std::isfinite(z_far) || !(z_near > 0))
      throw std::invalid_argument("fruxel grid: near must be a finite depth > 0 (got " + std::to_string(z_near) + ")");
    if (!(z_near < z_far))
      throw std::invalid_argument("fruxel grid: near (" + std::to_string(z_near) +
                                  ") must be less than far (" + std::to_string(z_far) + ")");
    if (slices <= 0) throw std::invalid_argument("fruxel grid: slices must be >= 1 (got " + std::to_string(slices) + ")");
    if (slices > 65535) throw std::invalid_argument("fruxel grid: slices must be <= 65535");
    camera.Check();
    if (downsample <= 0)
      throw std::invalid_argument("fruxel grid: downsample must be >= 1 (got " + std::to_string(downsample) + ")");
    if (camera.width % downsample != 0 || camera.height % downsample != 0)
      throw std::invalid_argument("fruxel grid: downsample " + std::to_string(downsample) +
                                  " does not divide the image size " + std::to_string(camera.width) +
                                  "x" + std::to_string(camera.height));
  }
  int width() const { return camera.width / downsample; }    // W
  int height() const { return camera.height / downsample; }  // H
  size_t cell_count() const { return static_cast<size_t>(width()) * height() * slices; }
  double slice_thickness() const { return (z_far - z_near) / slices; }  // s_z
  double SliceNear(int k) const { return z_near + k * slice_thickness(); }
  double SliceCentre(int k) const { return z_near + (k + 0.5) * slice_thickness(); }
  // Image coordinate of the centre of column index i (same formula for u and v).
  double ColumnCentre(int i) const { return downsample * i + 0.5 * (downsample - 1); }
  // Camera-frame ray (x, y, 1) through the centre of column (i, j): t is camera depth.
  Eigen::Vector3d ColumnDirection(int i, int j) const {
    return camera.RayDirection(ColumnCentre(i), ColumnCentre(j));
  }
  // Camera-frame centre of cell (i, j, k): the column ray at the slice's centre depth.
  Eigen::Vector3d CellCentre(int i, int j, int k) const { return ColumnDirection(i, j) * SliceCentre(k); }
  // A W x H camera whose pixel centres are the column centres (pixel (i, j) = column (i, j)).
  PinholeCamera ColumnCamera() const {
    PinholeCamera c = camera;
    const double f = downsample, shift = 0.5 * (f - 1);
    c.fx /= f;
    c.fy /= f;
    c.cx = (camera.cx - shift) / f;
    c.cy = (camera.cy - shift) / f;
    c.width = width();
    c.height = height();
    return c;
  }
  size_t Index(int i, int j, int k) const {
    return (static_cast<size_t>(j) * width() + i) * slices + k;
  }

  // The paper's {z_n, z_f, d, alpha}: square resolution x resolution, fov across the width.
  static FruxelGrid FromFov(double z_n, double z_f, int d, double alpha_rad, int resolution) {
    FruxelGrid g;
    g.z_near = z_n;
    g.z_far = z_f;
    g.slices = d;
    g.camera = PinholeCamera::FromHorizontalFov(alpha_rad, resolution, resolution);
    g.downsample = 1;
    return g;
  }
};

// What the labels of a volume mean (0 is always empty).
enum class FruxelLabels {
  kOccupancy,  // 1 = inside any object
  kInstance,   // gt_id + 1 (index in the frame's scene_gt list + 1)
  kClass,      // obj_id
  kFraction,   // supersampled occupancy fraction, round(255 * inside rays / all rays)
};

struct FruxelVolume {
  FruxelGrid grid;
  FruxelLabels kind = FruxelLabels::kOccupancy;
  std::vector<uint16_t> labels;  // (H, W, D) C order, grid.cell_count() values

  uint16_t at(int i, int j, int k) const { return labels[grid.Index(i, j, k)]; }
  uint16_t& at(int i, int j, int k) { return labels[grid.Index(i, j, k)]; }
};

}  // namespace gtforge
