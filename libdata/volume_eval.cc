#include "libdata/volume_eval.h"

#include <cmath>
#include <limits>
#include <map>

#include "libdata/point_kd_tree.h"

namespace gtforge {

std::vector<LabelIou> PerLabelIou(const std::vector<uint16_t>& gt, const std::vector<uint16_t>& pred) {
  std::map<int, LabelIou> by_label;
  for (size_t c = 0; c < gt.size(); ++c) {
    const int g = gt[c], p = pred[c];
    if (g != 0) ++by_label[g].gt_cells;
    if (p != 0) ++by_label[p].pred_cells;
    if (g != 0 && g == p) ++by_label[g].intersection;
  }
  std::vector<LabelIou> out;
  for (auto& [label, s] : by_label) {
    s.label = label;
    s.union_cells = s.gt_cells + s.pred_cells - s.intersection;
    s.iou = static_cast<double>(s.intersection) / static_cast<double>(s.union_cells);
    out.push_back(s);
  }
  return out;
}

std::vector<Eigen::Vector3d> SurfaceCellCentres(const FruxelGrid& grid, const std::vector<uint8_t>& occupied) {
  const int W = grid.width(), H = grid.height(), D = grid.slices;
  const auto occ = [&](int i, int j, int k) {
    return i >= 0 && j >= 0 && k >= 0 && i < W && j < H && k < D && occupied[grid.Index(i, j, k)] != 0;
  };
  std::vector<Eigen::Vector3d> out;
  for (int j = 0; j < H; ++j)
    for (int i = 0; i < W; ++i)
      for (int k = 0; k < D; ++k) {
        if (!occ(i, j, k)) continue;
        const bool inner = occ(i - 1, j, k) && occ(i + 1, j, k) && occ(i, j - 1, k) && occ(i, j + 1, k) &&
                           occ(i, j, k - 1) && occ(i, j, k + 1);
        if (!inner) out.push_back(grid.CellCentre(i, j, k));
      }
  return out;
}

namespace {

double MeanNearest(const std::vector<Eigen::Vector3d>& from, const PointKdTree& to) {
  double sum = 0;
  for (const Eigen::Vector3d& p : from) sum += to.NearestDistance(p);
  return sum / static_cast<double>(from.size());
}

}  // namespace

SurfaceDistance MeanSurfaceDistance(const std::vector<Eigen::Vector3d>& pred, const std::vector<Eigen::Vector3d>& gt) {
  SurfaceDistance d;
  d.pred_cells = static_cast<long long>(pred.size());
  d.gt_cells = static_cast<long long>(gt.size());
  if (pred.empty() || gt.empty()) {
    d.pred_to_gt = d.gt_to_pred = d.symmetric = std::numeric_limits<double>::quiet_NaN();
    return d;
  }
  d.pred_to_gt = MeanNearest(pred, PointKdTree(gt));
  d.gt_to_pred = MeanNearest(gt, PointKdTree(pred));
  d.symmetric = 0.5 * (d.pred_to_gt + d.gt_to_pred);
  return d;
}

}  // namespace gtforge
