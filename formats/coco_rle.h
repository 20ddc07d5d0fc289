// COCO's compressed RLE strings (pycocotools maskApi rleToString / rleFrString, written here
// from the format's description): each run count, from the fourth on as the difference to the
// count two before it, in LEB128-like groups of 5 bits, least significant first, as characters
// 48 + (bits | 0x20 when another group follows); the last group's bit 0x10 is the sign.
#pragma once

#include <string>
#include <string_view>
#include <vector>

#include "libdata/mask_rle.h"

namespace gtforge {

// The compressed string of `rle.counts`.
std::string EncodeCocoRleString(const MaskRle& rle);

// The RLE of a compressed string for a height x width mask. Throws std::runtime_error
// "<where>: ..." for a character outside '0'..'o', a string ending inside a count, a count that is
// negative or too large, or counts that do not sum to height * width.
MaskRle DecodeCocoRleString(std::string_view s, int height, int width, const std::string& where);

// An uncompressed RLE ("counts": [...]) checked the same way: non-negative counts summing to
// height * width.
MaskRle CocoRleFromCounts(const std::vector<long long>& counts, int height, int width, const std::string& where);

}  // namespace gtforge
