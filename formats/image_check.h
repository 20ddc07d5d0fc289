// Checks of image bytes before they are copied or decoded (a .sens colour frame, an image of a
// sequence, a dataset PNG): OpenCV's decoder accepts a truncated or corrupt JPEG with a warning on
// stderr and returns a partly grey image, and libpng prints its own lines before failing, so
// gtforge checks first and reports one line naming the file.
//   - JpegStructureProblem: walks the marker structure from SOI through every segment and the
//     entropy-coded scan data to EOI (cheap: one pass over the bytes, no decoding). Catches
//     truncation, bad segment lengths, a missing frame header or scan, a missing EOI.
//   - JpegDecodeProblem: a full decode with libjpeg in which every libjpeg warning ("Corrupt JPEG
//     data", "Premature end of JPEG file") is an error. Catches damaged entropy-coded data too.
#pragma once

#include <string>
#include <string_view>

namespace gtforge {

struct JpegInfo {
  int width = 0, height = 0, components = 0;  // from the frame header (SOFn)
  int orientation = 1;  // EXIF Orientation (1 = as stored, 6 = display rotated 90 deg clockwise, ...)
};

// Empty when `bytes` is a structurally complete JPEG (SOI, segments, SOFn, SOS, EOI), else what is
// wrong, e.g. "truncated: ends inside the scan data at byte 5120 without EOI (FF D9)". Fills `info`
// (may be null) from the frame header.
std::string JpegStructureProblem(std::string_view bytes, JpegInfo* info = nullptr);

// Empty when libjpeg decodes `bytes` completely without a warning, else libjpeg's message.
std::string JpegDecodeProblem(std::string_view bytes);

// True when the bytes start like a JPEG (FF D8 FF).
bool LooksLikeJpeg(std::string_view bytes);

// True when the bytes start with the PNG signature (89 50 4E 47 0D 0A 1A 0A).
bool LooksLikePng(std::string_view bytes);

// Empty when `bytes` is a structurally complete PNG: signature, IHDR first, chunks whose lengths
// fit and whose CRCs match, at least one IDAT, and IEND; else what is wrong.
std::string PngStructureProblem(std::string_view bytes);

// Silences OpenCV's logging and its FFmpeg backend's, once: their lines ("[ERROR:0@0.04] ...
// VIDEOIO(GSTREAMER): raised OpenCV exception: ...", "[mov,mp4,...] moov atom not found") would
// otherwise leak onto stderr beside gtforge's one-line errors. Called by the image and video
// readers before they use OpenCV; gtforge reports every failure itself.
void QuietOpenCvLogging();

}  // namespace gtforge
