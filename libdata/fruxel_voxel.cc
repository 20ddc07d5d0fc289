#include "libdata/fruxel_voxel.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

namespace gtforge {

void VoxelGrid::Check() const {
  if (!(size > 0) || !std::isfinite(size))
    throw std::invalid_argument("voxel grid: size must be a finite length > 0 (got " + std::to_string(size) + ")");
  if (!origin.allFinite()) throw std::invalid_argument("voxel grid: origin must be finite");
  if (nx <= 0 || ny <= 0 || nz <= 0)
    throw std::invalid_argument("voxel grid: dims must be >= 1 (got " + std::to_string(nx) + "x" +
                                std::to_string(ny) + "x" + std::to_string(nz) + ")");
  if (static_cast<double>(nx) * ny * nz > 2147483647.0)
    throw std::invalid_argument("voxel grid: more than 2^31 voxels");
}

bool VoxelGrid::Locate(const Eigen::Vector3d& p, int* x, int* y, int* z) const {
  const Eigen::Vector3d q = (p - origin) / size;
  const double fx = std::floor(q.x()), fy = std::floor(q.y()), fz = std::floor(q.z());
  if (!(fx >= 0 && fx < nx && fy >= 0 && fy < ny && fz >= 0 && fz < nz)) return false;
  *x = static_cast<int>(fx);
  *y = static_cast<int>(fy);
  *z = static_cast<int>(fz);
  return true;
}

double FruxelSliceScale(const FruxelGrid& g, int n) {
  if (n < 1) throw std::invalid_argument("FruxelSliceScale: n must be >= 1");
  return g.SliceNear(n - 1) / g.SliceNear(n);
}

double FruxelColumnSize(const FruxelGrid& g, double z) {
  return g.downsample * z / std::max(g.camera.fx, g.camera.fy);
}

double DefaultVoxelSize(const FruxelGrid& g) { return FruxelColumnSize(g, 0.5 * (g.z_near + g.z_far)); }

VoxelGrid FrustumVoxelGrid(const FruxelGrid& g, double size) {
  g.Check();
  if (!(size > 0) || !std::isfinite(size))
    throw std::invalid_argument("voxel grid: size must be a finite length > 0 (got " + std::to_string(size) + ")");
  // The frustum's extreme rays go through the image's outer pixel edges.
  const PinholeCamera& c = g.camera;
  const double x0 = (-0.5 - c.cx) / c.fx, x1 = (c.width - 0.5 - c.cx) / c.fx;
  const double y0 = (-0.5 - c.cy) / c.fy, y1 = (c.height - 0.5 - c.cy) / c.fy;
  Eigen::Vector3d lo = Eigen::Vector3d::Constant(INFINITY), hi = -lo;
  for (double z : {g.z_near, g.z_far})
    for (double x : {x0, x1})
      for (double y : {y0, y1}) {
        const Eigen::Vector3d p(x * z, y * z, z);
        lo = lo.cwiseMin(p);
        hi = hi.cwiseMax(p);
      }
  VoxelGrid v;
  v.size = size;
  Eigen::Vector3d n;
  for (int a = 0; a < 3; ++a) {
    v.origin[a] = std::floor(lo[a] / size) * size;
    n[a] = std::max(1.0, std::ceil((hi[a] - v.origin[a]) / size - 1e-9));
  }
  if (n.prod() > 2147483647.0)
    throw std::invalid_argument("voxel grid: the frustum needs more than 2^31 voxels of size " + std::to_string(size));
  v.nx = static_cast<int>(n.x());
  v.ny = static_cast<int>(n.y());
  v.nz = static_cast<int>(n.z());
  return v;
}

bool LocateFruxel(const FruxelGrid& g, const Eigen::Vector3d& p, int* i, int* j, int* k) {
  if (!(p.z() > 0)) return false;
  const double f = g.downsample;
  const double u = g.camera.fx * p.x() / p.z() + g.camera.cx, v = g.camera.fy * p.y() / p.z() + g.camera.cy;
  const double ci = std::floor((u + 0.5) / f), cj = std::floor((v + 0.5) / f);
  const double ck = std::floor((p.z() - g.z_near) / g.slice_thickness());
  if (!(ci >= 0 && ci < g.width() && cj >= 0 && cj < g.height() && ck >= 0 && ck < g.slices)) return false;
  *i = static_cast<int>(ci);
  *j = static_cast<int>(cj);
  *k = static_cast<int>(ck);
  return true;
}

VoxelVolume FruxelToVoxels(const FruxelVolume& fruxels, const VoxelGrid& voxels) {
  fruxels.grid.Check();
  voxels.Check();
  if (fruxels.labels.size() != fruxels.grid.cell_count())
    throw std::invalid_argument("FruxelToVoxels: " + std::to_string(fruxels.labels.size()) +
                                " labels for a grid of " + std::to_string(fruxels.grid.cell_count()) + " cells");
  VoxelVolume out;
  out.grid = voxels;
  out.kind = fruxels.kind;
  out.labels.assign(voxels.voxel_count(), 0);
  for (int y = 0; y < voxels.ny; ++y)
    for (int x = 0; x < voxels.nx; ++x)
      for (int z = 0; z < voxels.nz; ++z) {
        int i, j, k;
        if (LocateFruxel(fruxels.grid, voxels.Centre(x, y, z), &i, &j, &k))
          out.labels[voxels.Index(x, y, z)] = fruxels.at(i, j, k);
      }
  return out;
}

FruxelVolume VoxelsToFruxel(const VoxelVolume& voxels, const FruxelGrid& fruxels) {
  fruxels.Check();
  voxels.grid.Check();
  if (voxels.labels.size() != voxels.grid.voxel_count())
    throw std::invalid_argument("VoxelsToFruxel: " + std::to_string(voxels.labels.size()) +
                                " labels for a grid of " + std::to_string(voxels.grid.voxel_count()) + " voxels");
  FruxelVolume out;
  out.grid = fruxels;
  out.kind = voxels.kind;
  out.labels.assign(fruxels.cell_count(), 0);
  for (int j = 0; j < fruxels.height(); ++j)
    for (int i = 0; i < fruxels.width(); ++i) {
      const Eigen::Vector3d dir = fruxels.ColumnDirection(i, j);
      for (int k = 0; k < fruxels.slices; ++k) {
        int x, y, z;
        if (voxels.grid.Locate(dir * fruxels.SliceCentre(k), &x, &y, &z))
          out.labels[fruxels.Index(i, j, k)] = voxels.at(x, y, z);
      }
    }
  return out;
}

}  // namespace gtforge
