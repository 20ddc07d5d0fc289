// Metrics of image-to-voxel predictions against ground-truth volumes (Z-GAN, 3D-R2N2; DESIGN.md
// §4.6), in memory: per-label IoU and a symmetric mean surface distance between the surface cells
// of two fruxel volumes, measured at the cells' true camera-frame centres (FruxelGrid::CellCentre),
// so it is in metres whatever the frustum's shape.
#pragma once

#include <Eigen/Core>
#include <cstdint>
#include <vector>

#include "libdata/fruxel_grid.h"

namespace gtforge {

struct LabelIou {
  int label = 0;
  long long gt_cells = 0, pred_cells = 0, intersection = 0, union_cells = 0;
  double iou = 0;  // intersection / union (union > 0 always: the label occurs in one of the two)
};

// For every label > 0 that occurs in `gt` or `pred` (same length), ascending:
// |gt == l and pred == l| / |gt == l or pred == l|. Label 0 is empty space and not scored.
std::vector<LabelIou> PerLabelIou(const std::vector<uint16_t>& gt, const std::vector<uint16_t>& pred);

// The surface cells of an occupancy volume on `grid` ((H, W, D) order, occupied != 0): occupied
// cells with at least one of their 6 face neighbours empty or outside the grid; their centres.
std::vector<Eigen::Vector3d> SurfaceCellCentres(const FruxelGrid& grid, const std::vector<uint8_t>& occupied);

struct SurfaceDistance {
  double pred_to_gt = 0;  // mean over predicted surface cells of the distance to the nearest GT one [m]
  double gt_to_pred = 0;  // the same the other way
  double symmetric = 0;   // (pred_to_gt + gt_to_pred) / 2
  long long pred_cells = 0, gt_cells = 0;
};

// Mean nearest-neighbour distances between two point sets (exact, k-d tree); every field NaN
// when either set is empty (no surface to measure against).
SurfaceDistance MeanSurfaceDistance(const std::vector<Eigen::Vector3d>& pred, const std::vector<Eigen::Vector3d>& gt);

}  // namespace gtforge
