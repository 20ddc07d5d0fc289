// Seeded training augmentations of a BopFrame that keep its geometry exact (DESIGN.md §4.8b):
//   zoom / shift: u' = s (u - c) + c + d with c the image centre ((W-1)/2, (H-1)/2), s drawn in
//     [scale_min, scale_max], d in [-shift, shift] x (W, H); same output size (a random crop and
//     resize when s > 1, a padded shrink when s < 1). K' = M K (M the PixelMap).
//   horizontal flip: u'' = W - 1 - u'. A flipped image is the image of the mirrored scene
//     (x -> -x in the camera frame) seen by a camera with positive focal lengths, K'' = M K D
//     (D = diag(-1, 1, 1): cx'' = W - 1 - cx for a plain flip); poses become (D R D, D t), which
//     are rotations again and hold for the mirrored models (x -> -x in the model frame): the
//     frame is marked `mirrored`, and the pose encoder mirrors model points and keypoints, so
//     projecting them still lands on the flipped masks. (Chiral objects change their handedness:
//     leave flips off for pose training of objects that are not mirror-symmetric.)
//   colour jitter: factors b, c, s drawn in [1 - strength, 1 + strength], applied in this fixed
//     order to the RGB image: brightness v *= b; contrast v = g + c (v - g) with g the image's
//     mean grey; saturation v = y + s (v - y) with y the pixel's grey (0.299 R + 0.587 G +
//     0.114 B), rounded and clamped to [0, 255].
// Images are resampled bilinearly, depth, masks nearest (libdata/image_warp.h); bbox_obj is
// mapped (unclipped, as BOP keeps it), bbox_visib recomputed from the warped mask_visib (mapped
// and clipped when the masks were not read). A fruxel volume follows a flip exactly (column
// i -> W' - 1 - i); zooms and shifts would resample its columns, so they are refused with one.
// Every draw takes the same numbers from the generator whatever the options, in the order
// scale, shift x, shift y, flip, brightness, contrast, saturation.
#pragma once

#include "libdata/bop_frame.h"
#include "libdata/image_warp.h"
#include "libdata/random.h"

namespace gtforge {

struct AugmentOptions {
  double flip = 0;                      // probability of a horizontal flip
  double scale_min = 1, scale_max = 1;  // zoom factor range (> 1 zooms in)
  double shift = 0;                     // largest shift, a fraction of the image size
  double brightness = 0, contrast = 0, saturation = 0;  // jitter strengths in [0, 1]

  // Throws std::invalid_argument naming the bad option.
  void Check() const;
  bool Geometric() const { return flip > 0 || scale_min != 1 || scale_max != 1 || shift != 0; }
};

struct AugmentDraw {
  double scale = 1, shift_x = 0, shift_y = 0;  // shift in pixels
  bool flip = false;
  double brightness = 1, contrast = 1, saturation = 1;
  // The pixel map of a width x height image (zoom and shift, then the flip).
  PixelMap Map(int width, int height) const;
};

AugmentDraw DrawAugment(const AugmentOptions& options, int width, int height, Random& rng);

// Applies `draw` to every part of `frame` that was read (rgb, depth, masks, boxes, K, poses,
// fruxel volume). Throws std::invalid_argument for a zoom or shift of a frame with a fruxel volume.
void ApplyAugment(const AugmentDraw& draw, BopFrame& frame);

// The colour jitter part alone (RGB or RGBA; alpha untouched).
void ColourJitter(Image8& rgb, double brightness, double contrast, double saturation);

}  // namespace gtforge
