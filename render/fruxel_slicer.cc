#include "render/fruxel_slicer.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>

#include "libdata/parallel.h"

namespace gtforge {

namespace {

// Slice range [k0, k1] marked by the interval (t_in, t_out); empty when k1 < k0.
void SliceRange(const FruxelGrid& g, FruxelOptions::ZTest z, double t_in, double t_out, int* k0, int* k1) {
  const double s = g.slice_thickness();
  const double a = (t_in - g.z_near) / s, b = (t_out - g.z_near) / s;
  double lo, hi;
  if (z == FruxelOptions::ZTest::kOverlap) {
    lo = std::floor(a);
    hi = std::ceil(b) - 1;
  } else {
    lo = std::ceil(a - 0.5);
    hi = std::ceil(b - 0.5) - 1;
  }
  lo = std::max(lo, 0.0);
  hi = std::min(hi, g.slices - 1.0);
  *k0 = static_cast<int>(lo);
  *k1 = hi < lo ? *k0 - 1 : static_cast<int>(hi);
}

uint16_t LabelOf(const FruxelOptions& o, int instance) {
  if (o.labels == FruxelLabels::kOccupancy) return 1;
  if (o.instance_labels.empty()) return static_cast<uint16_t>(instance + 1);
  return o.instance_labels[instance];
}

// Writes the labels of one ray into `column` (D values, zeroed by the caller).
void RayColumn(const AllHits& hits, const FruxelGrid& g, const FruxelOptions& o, uint16_t* column) {
  for (const InsideInterval& iv : hits.intervals) {
    if (!(iv.t_out > iv.t_in)) continue;
    const uint16_t label = LabelOf(o, iv.instance);
    if (label == 0) continue;
    int k0, k1;
    SliceRange(g, o.z_test, iv.t_in, iv.t_out, &k0, &k1);
    for (int k = k0; k <= k1; ++k)
      if (column[k] == 0) column[k] = label;
  }
}

// Vote over n sub-ray labels of one cell.
uint16_t Vote(const uint16_t* v, int n, int stride, bool fraction) {
  int occupied = 0;
  uint16_t first = 0;
  bool same = true;
  for (int a = 0; a < n; ++a) {
    const uint16_t x = v[a * stride];
    if (!x) continue;
    if (!occupied) first = x;
    same = same && x == first;
    ++occupied;
  }
  if (fraction) return static_cast<uint16_t>(std::lround(255.0 * occupied / n));
  if (2 * occupied < n) return 0;
  if (same) return first;
  uint16_t best = 0;
  int best_count = 0;
  for (int a = 0; a < n; ++a) {
    const uint16_t x = v[a * stride];
    if (!x) continue;
    int c = 0;
    for (int b = 0; b < n; ++b) c += v[b * stride] == x;
    if (c > best_count || (c == best_count && x < best)) best = x, best_count = c;
  }
  return best;
}

void CheckOptions(const AllHitsScene& scene, const FruxelGrid& grid, const FruxelOptions& o) {
  grid.Check();
  const size_t n = scene.ray_scene().instances().size();
  if (o.rule == FruxelOptions::Rule::kSupersample && (o.samples < 1 || o.samples > 16))
    throw std::invalid_argument("fruxel: supersample samples must be in [1, 16] (got " + std::to_string(o.samples) + ")");
  if (o.store_fraction && o.rule != FruxelOptions::Rule::kSupersample)
    throw std::invalid_argument("fruxel: fractions need the supersample rule");
  if (o.labels == FruxelLabels::kFraction)
    throw std::invalid_argument("fruxel: labels must be occupancy, instance or class (fractions: store_fraction)");
  if (!o.instance_labels.empty() && o.instance_labels.size() != n)
    throw std::invalid_argument("fruxel: " + std::to_string(o.instance_labels.size()) + " instance labels for " +
                                std::to_string(n) + " instances");
  if (o.labels == FruxelLabels::kClass && o.instance_labels.empty())
    throw std::invalid_argument("fruxel: class labels need a label per instance");
  if (o.labels == FruxelLabels::kInstance && o.instance_labels.empty() && n > 65535)
    throw std::invalid_argument("fruxel: more than 65535 instances");
}

}  // namespace

FruxelVolume SliceFruxels(const AllHitsScene& scene, const FruxelGrid& grid, const FruxelOptions& o,
                          FruxelStats* stats) {
  CheckOptions(scene, grid, o);
  const int W = grid.width(), H = grid.height(), D = grid.slices;
  const bool super = o.rule == FruxelOptions::Rule::kSupersample;
  const int S = super ? o.samples : 1, n_sub = S * S;
  const size_t n_inst = scene.ray_scene().instances().size();
  FruxelVolume vol;
  vol.grid = grid;
  vol.kind = o.store_fraction ? FruxelLabels::kFraction : o.labels;
  vol.labels.assign(grid.cell_count(), 0);
  std::vector<int64_t> row_hits(H, 0);
  std::vector<std::vector<int64_t>> row_unbalanced(H, std::vector<int64_t>(n_inst, 0));
  const float inf = std::numeric_limits<float>::infinity();

  ParallelFor(H, o.threads, [&](int j) {
    AllHits hits;
    std::vector<uint16_t> sub(super ? static_cast<size_t>(n_sub) * D : 0);
    for (int i = 0; i < W; ++i) {
      uint16_t* out = &vol.labels[grid.Index(i, j, 0)];
      auto trace = [&](double u, double v, uint16_t* column) {
        const Eigen::Vector3f dir = grid.camera.RayDirection(u, v).cast<float>();
        scene.Query(Eigen::Vector3f::Zero(), dir, 0.f, inf, &hits, &o.open_instances);
        row_hits[j] += hits.raw_hits;
        for (int inst : hits.unbalanced_instances) ++row_unbalanced[j][inst];
        RayColumn(hits, grid, o, column);
      };
      if (!super) {
        trace(grid.ColumnCentre(i), grid.ColumnCentre(j), out);
        continue;
      }
      std::fill(sub.begin(), sub.end(), 0);
      const double f = grid.downsample;
      for (int b = 0; b < S; ++b)
        for (int a = 0; a < S; ++a)
          trace(f * i - 0.5 + (a + 0.5) * f / S, f * j - 0.5 + (b + 0.5) * f / S, &sub[(b * S + a) * D]);
      for (int k = 0; k < D; ++k) out[k] = Vote(&sub[k], n_sub, D, o.store_fraction);
    }
  });

  if (stats) {
    stats->rays = static_cast<int64_t>(W) * H * n_sub;
    stats->raw_hits = 0;
    stats->unbalanced_rays.assign(n_inst, 0);
    for (int j = 0; j < H; ++j) {
      stats->raw_hits += row_hits[j];
      for (size_t k = 0; k < n_inst; ++k) stats->unbalanced_rays[k] += row_unbalanced[j][k];
    }
  }
  return vol;
}

}  // namespace gtforge
