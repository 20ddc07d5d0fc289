// A GT annotation's stored mask, mask_visib and depth against the re-render of its object at its
// pose (render/annotation_rerender.h), for `gtforge validate`'s pose checks.
//
// - mask IoU: stored mask vs the rendered silhouette (the part inside the image).
// - visib IoU: stored mask_visib vs the expected visible part, by bop_toolkit's visibility rule
//   on the stored depth: rendered silhouette pixels where this object is the front-most annotated
//   object and the stored depth is 0 (no depth) or within `tolerance` of the rendered depth.
//   Unannotated occluders (distractors) are excluded through the stored depth.
// - depth: over stored mask_visib pixels with stored depth > 0, the share whose rendered depth of
//   this object agrees within `tolerance`, the median of stored - rendered [m] and the median of
//   stored / rendered (10 = depth_scale 10x too large, 1000 = a millimetre/metre mix-up), and the
//   95th percentile of |stored - rendered| over the agreeing pixels (exact synthetic depth: the
//   quantisation step; a pose rotated by 1 degree: a ramp of about a millimetre).
#pragma once

#include "libdata/image.h"
#include "render/annotation_rerender.h"

namespace gtforge {

struct GtRenderComparison {
  long long mask_px = 0, rendered_px = 0;  // stored mask, rendered silhouette (in the image)
  double mask_iou = 1;                     // 1 when both are empty
  long long visib_px = 0, expected_visib_px = 0;
  double visib_iou = 1;
  long long depth_px = 0, depth_agree_px = 0;  // compared mask_visib pixels, agreeing ones
  double depth_share = 1;                      // depth_agree_px / depth_px (1 when none compared)
  double median_offset = 0;                    // stored - rendered [m], over the compared pixels
  double median_ratio = 1;                     // stored / rendered
  double p95_abs_residual = 0;  // 95th percentile of |stored - rendered| [m] over the agreeing pixels
};

// `stored_mask`, `stored_visib`: 0/1; `stored_depth`: metres, 0 = no depth.
GtRenderComparison CompareWithRender(const AnnotationRender& render, int g, const Image8& stored_mask,
                                     const Image8& stored_visib, const ImageF& stored_depth, double tolerance);

// IoU of two 0/1 masks of the same size (1 when both are empty).
double MaskIoU(const Image8& a, const Image8& b);

// The integer shift (dx, dy), |dx|, |dy| <= radius, that maximises IoU(stored shifted by (dx, dy),
// reference): stored(x, y) moved to (x + dx, y + dy).
struct MaskShift {
  int dx = 0, dy = 0;
  double iou = 0;
};
MaskShift BestMaskShift(const Image8& stored, const Image8& reference, int radius);

}  // namespace gtforge
