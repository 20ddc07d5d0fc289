// Conversions of fruxel volumes (DESIGN.md §3.2, Z-GAN, Knyaz et al. 2018, §4.1).
//
// Depth: the paper's P(x, y) = argmax_i[F_i(x, y) = 1] * s_z is the index of the frontmost
// occupied slice times s_z (a depth from the near plane, quantised to the slice's front). gtforge
// reports metric camera depth at the slice centre, z_n + (i + 0.5) s_z, and 0 for empty columns,
// so it is within s_z / 2 of the true first-surface depth when the surface lies inside the grid.
// Silhouette: the paper writes the object annotation as a product over slices, which is 1 only
// for columns that are occupied in every slice: that is not a silhouette. gtforge's silhouette
// is the OR over slices (any occupied slice); SilhouetteProduct gives the paper's formula.
#pragma once

#include <cstdint>

#include "libdata/fruxel_grid.h"
#include "libdata/image.h"

namespace gtforge {

// W x H metric depth of the frontmost non-zero cell per column (slice centre); 0 = empty.
inline ImageF FruxelDepth(const FruxelVolume& v) {
  const FruxelGrid& g = v.grid;
  ImageF out(g.width(), g.height(), 1, 0.f);
  for (int j = 0; j < g.height(); ++j)
    for (int i = 0; i < g.width(); ++i)
      for (int k = 0; k < g.slices; ++k)
        if (v.at(i, j, k)) {
          out.at(i, j) = static_cast<float>(g.SliceCentre(k));
          break;
        }
  return out;
}

// W x H label of the frontmost non-zero cell per column (0 = empty): the OR over slices, and
// for instance/class volumes the label of the first object met.
inline ImageI FruxelFrontLabel(const FruxelVolume& v) {
  const FruxelGrid& g = v.grid;
  ImageI out(g.width(), g.height(), 1, 0);
  for (int j = 0; j < g.height(); ++j)
    for (int i = 0; i < g.width(); ++i)
      for (int k = 0; k < g.slices; ++k)
        if (v.at(i, j, k)) {
          out.at(i, j) = v.at(i, j, k);
          break;
        }
  return out;
}

// W x H silhouette: 1 where any slice of the column is non-zero (OR over slices).
inline Image8 FruxelSilhouette(const FruxelVolume& v) {
  const ImageI front = FruxelFrontLabel(v);
  Image8 out(front.width, front.height, 1, 0);
  for (size_t p = 0; p < front.data.size(); ++p) out.data[p] = front.data[p] != 0;
  return out;
}

// The paper's literal product over slices: 1 only where every slice is non-zero.
inline Image8 SilhouetteProduct(const FruxelVolume& v) {
  const FruxelGrid& g = v.grid;
  Image8 out(g.width(), g.height(), 1, 1);
  for (int j = 0; j < g.height(); ++j)
    for (int i = 0; i < g.width(); ++i)
      for (int k = 0; k < g.slices; ++k)
        if (!v.at(i, j, k)) {
          out.at(i, j) = 0;
          break;
        }
  return out;
}

}  // namespace gtforge
