// Image files: PNG 8/16-bit and JPEG through OpenCV, single-channel float depth through OpenEXR.
// Memory holds RGB(A) channel order (OpenCV's BGR is converted here). Writers encode in memory
// and go through WriteFileAtomic; failures throw std::runtime_error naming the path and the cause.
#pragma once

#include <filesystem>
#include <string>

#include "libdata/image.h"

namespace gtforge {

// 8-bit PNG with 1 (grey), 3 (RGB) or 4 (RGBA) channels; zlib level 0..9 (deterministic output).
void WritePng(const std::filesystem::path& path, const Image8& image, int compression = 3);
// The bytes of that PNG file, in memory; `what` names the image in errors.
std::string EncodePng(const Image8& image, int compression, const std::string& what);

// Depth in metres -> uint16 in units of `unit_mm` millimetres (BOP depth_scale, ScanNet
// depthShift): round(z_mm / unit_mm); 0 where there is no depth or the value does not fit.
Image16 QuantizeDepth(const ImageF& depth_m, double unit_mm);
// Camera-frame unit normals (3 floats per pixel, all 0 = no hit) -> 8-bit RGB:
// channel = round((n + 1) / 2 * 255), 0 where there is no hit.
Image8 EncodeNormals8(const ImageF& normals);
// 16-bit single-channel PNG (BOP depth), encoded here (filter Up on every row, zlib level 0..9).
void WritePng16(const std::filesystem::path& path, const Image16& image, int compression = 3);
std::string EncodePng16(const Image16& image, int compression, const std::string& what);
// A 0/1 mask as a single-channel 8-bit 0/255 PNG (BOP mask / mask_visib), encoded here (filter Up
// on every row, zlib level 0..9): what bop_toolkit's inout.load_im reads as 0/255.
void WriteMaskPng(const std::filesystem::path& path, const Image8& mask01, int compression = 1);
std::string EncodeMaskPng(const Image8& mask01, int compression, const std::string& what);
// 8-bit JPEG with 1 or 3 (RGB) channels; quality 0..100 (bop_toolkit uses 95).
void WriteJpeg(const std::filesystem::path& path, const Image8& image, int quality = 95);
// The bytes of that JPEG file, in memory (e.g. for a ScanNet .sens frame); `what` names it in errors.
std::string EncodeJpeg(const Image8& image, int quality, const std::string& what);

// Any 8-bit PNG or JPEG as stored: 1, 3 (RGB) or 4 (RGBA) channels; a 16-bit file is an error.
Image8 ReadPng8(const std::filesystem::path& path);
// A 16-bit single-channel PNG; other bit depths or channel counts are an error.
Image16 ReadPng16(const std::filesystem::path& path);

// Single-channel 32-bit float EXR with channel "Z" (ZIP compression, lossless).
void WriteExrDepth(const std::filesystem::path& path, const ImageF& depth);
std::string EncodeExrDepth(const ImageF& depth, const std::string& what);
// Reads channel "Z" of an EXR (HALF or FLOAT); a file without "Z" is an error.
ImageF ReadExrDepth(const std::filesystem::path& path);
// 3-channel float EXR with channels "R", "G", "B" (ZIP), e.g. an environment map.
void WriteExrRgb(const std::filesystem::path& path, const ImageF& rgb);
// A linear RGB radiance map (environment): channels R, G, B of an .exr (HALF or FLOAT) or a
// Radiance .hdr through OpenCV; every value must be finite and in [0, 1e9].
ImageF ReadRadianceMap(const std::filesystem::path& path);

}  // namespace gtforge
