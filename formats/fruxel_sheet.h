// `gtforge fruxel show`: one contact-sheet image of a fruxel volume (drawn with OpenCV).
//
// Layout, with s = scale, tiles of (W s) x (H s) pixels (W x H fruxel columns, each column an
// s x s block), a label strip of kSheetLabel pixels above every tile and kSheetPad pixels
// between and around tiles:
// - top row: the frame's RGB image resized to the tile (when given), then the fruxel depth
//   (FruxelDepth, the frontmost occupied slice centre) colour-mapped with OpenCV's TURBO map from
//   z_near (blue) to z_far (red), black = empty column;
// - below, rows of `columns` thumbnails, one per chosen slice k (label "k=.. z=..m", the slice's
//   centre depth): empty cells black; occupancy cells in the TURBO colour of the slice's depth
//   (the paper's Fig. 1: slices coloured as a depth map); instance / class labels in a fixed
//   colour per label value; fractions as grey levels.
// Size: width = pad + C (W s + pad) with C = max(columns, top-row tiles), height =
// pad + (1 + R) (label + H s + pad) with R = ceil(slices / columns) (SheetSize).
#pragma once

#include <filesystem>
#include <vector>

#include "libdata/fruxel_grid.h"
#include "libdata/image.h"

namespace gtforge {

constexpr int kSheetPad = 6, kSheetLabel = 18;

struct FruxelSheetOptions {
  std::vector<int> slices;  // slice indices to show, each in [0, D)
  int scale = 1;            // pixels per fruxel column side
  int columns = 4;          // thumbnails per row
  const Image8* rgb = nullptr;  // the frame's colour image (1, 3 or 4 channels), optional
};

// Width and height of the sheet for a W x H grid (see above).
void SheetSize(int W, int H, const FruxelSheetOptions& options, int* width, int* height);

// The sheet as an RGB image; throws std::invalid_argument for a slice out of range, scale or
// columns < 1, or no slices.
Image8 DrawFruxelSheet(const FruxelVolume& volume, const FruxelSheetOptions& options);

// `count` slice indices spread evenly over the occupied slice range of `volume` (over all slices
// when it is empty), ascending, without repeats.
std::vector<int> DefaultSheetSlices(const FruxelVolume& volume, int count);

}  // namespace gtforge
