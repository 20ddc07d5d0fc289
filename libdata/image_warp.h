// Axis-aligned resampling of images for crops, resizes and flips that keep the geometry exact:
// a PixelMap takes OpenCV pixel coordinates (pixel centres at integers) of the source to those
// of the destination, u' = sx u + tx, v' = sy v + ty (sx < 0 flips horizontally). A camera
// K becomes Matrix() * K; a box [x, y, w, h] maps corner to corner. Destination pixel (x', y')
// samples the source at the map's inverse of its centre: bilinear (colour; no area filtering,
// so strong minification aliases; weights in 1/256 steps) or nearest (depth, masks, labels: floor(u + 0.5)). Source
// points outside [-0.5, W - 0.5] x [-0.5, H - 0.5] give 0; inside, border pixels extend.
#pragma once

#include <Eigen/Core>

#include "libdata/bop_frame.h"
#include "libdata/image.h"

namespace gtforge {

struct PixelMap {
  double sx = 1, sy = 1, tx = 0, ty = 0;

  Eigen::Matrix3d Matrix() const {
    Eigen::Matrix3d m;
    m << sx, 0, tx, 0, sy, ty, 0, 0, 1;
    return m;
  }
  Eigen::Vector2d Apply(const Eigen::Vector2d& p) const { return {sx * p.x() + tx, sy * p.y() + ty}; }
  PixelMap Inverse() const { return {1 / sx, 1 / sy, -tx / sx, -ty / sy}; }
  // (this after first): p -> this(first(p)).
  PixelMap After(const PixelMap& first) const { return {sx * first.sx, sy * first.sy, sx * first.tx + tx, sy * first.ty + ty}; }
  // The box spanned by the two mapped corners; an unknown box stays unknown.
  PixelBox Apply(const PixelBox& b) const {
    if (!BoxKnown(b)) return b;
    const double x0 = sx * b[0] + tx, x1 = sx * (b[0] + b[2]) + tx, y0 = sy * b[1] + ty, y1 = sy * (b[1] + b[3]) + ty;
    return {x0 < x1 ? x0 : x1, y0 < y1 ? y0 : y1, x0 < x1 ? x1 - x0 : x0 - x1, y0 < y1 ? y1 - y0 : y0 - y1};
  }
};

// width x height destination, every channel of `source` (rounded half up).
Image8 WarpBilinear(const Image8& source, const PixelMap& dest_from_source, int width, int height);
template <typename T>
Image<T> WarpNearest(const Image<T>& source, const PixelMap& dest_from_source, int width, int height);

// `box` clipped to a width x height image's pixel centres [0, W-1] x [0, H-1]; unknown when
// nothing is left.
PixelBox ClipBox(const PixelBox& box, int width, int height);

}  // namespace gtforge
