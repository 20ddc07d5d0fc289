// validate, BOP part 3a: a frame's images and masks, read and checked before the re-render
// (validate_bop_frames.cc) compares them with the annotations.
#include <cstdarg>
#include <cstdio>

#include "formats/dataset_paths.h"
#include "formats/image_io.h"
#include "libdata/bop_checks.h"
#include "tools/pipelines/validate_bop_frame.h"
#include "tools/pipelines/validate_kinds.h"

namespace gtforge {

namespace fs = std::filesystem;

std::string Printf(const char* fmt, ...) __attribute__((format(printf, 1, 2)));
std::string Printf(const char* fmt, ...) {
  char buf[512];
  va_list args;
  va_start(args, fmt);
  std::vsnprintf(buf, sizeof buf, fmt, args);
  va_end(args);
  return buf;
}

namespace {

// The file's bytes when it is a complete PNG / JPEG, else an images/masks finding and nullopt.
std::optional<std::string> CompleteImageBytes(const FrameContext& c, const std::string& check, const fs::path& path,
                                              int gt) {
  FindingSink one;
  std::optional<std::string> bytes = CompleteImageFile(path, RelPath(c.d, path), check, one);
  for (const Finding& f : one.findings()) c.sink.Add(c.Make(check, path, f.message, gt));
  return bytes;
}

template <typename Img>
bool CheckSize(const FrameContext& c, const std::string& check, const fs::path& path, const Img& img, int W, int H, int gt) {
  if (img.width == W && img.height == H) return true;
  c.sink.Add(c.Make(check, path, Printf("%dx%d image, camera.json says %dx%d", img.width, img.height, W, H), gt));
  return false;
}

}  // namespace

std::optional<Image8> ReadRgb(const FrameContext& c, int W, int H) {
  auto ext = c.s.rgb_ext.find(c.im_id);
  if (ext == c.s.rgb_ext.end()) return std::nullopt;  // reported by the ids check
  const fs::path path = DatasetPaths(c.d.root, c.d.layout).RgbPath(c.s.dir, c.im_id, ext->second);
  c.sink.Items("images");
  if (!CompleteImageBytes(c, "images", path, -1)) return std::nullopt;
  try {
    Image8 rgb = ReadPng8(path);
    if (!CheckSize(c, "images", path, rgb, W, H, -1)) return std::nullopt;
    if (rgb.channels != 3)
      c.sink.Add(c.Make("images", path, Printf("%d channel(s), expected 3 (RGB)", rgb.channels), -1, Severity::kWarning));
    return rgb;
  } catch (const std::exception& e) {
    c.sink.Add(c.Make("images", path, e.what()));
    return std::nullopt;
  }
}

// Stored depth in metres (value * depth_scale mm), or nullopt.
std::optional<ImageF> ReadDepth(const FrameContext& c, int W, int H, double depth_scale) {
  const fs::path path = DatasetPaths(c.d.root, c.d.layout).DepthPath(c.s.dir, c.im_id);
  if (!c.s.has_depth || !fs::exists(path)) return std::nullopt;
  c.sink.Items("images");
  if (!CompleteImageBytes(c, "images", path, -1)) return std::nullopt;
  try {
    const Image16 raw = ReadPng16(path);
    if (!CheckSize(c, "images", path, raw, W, H, -1)) return std::nullopt;
    ImageF depth(W, H, 1, 0.f);
    for (size_t i = 0; i < raw.data.size(); ++i) depth.data[i] = static_cast<float>(raw.data[i] * depth_scale / 1000.0);
    return depth;
  } catch (const std::exception& e) {
    c.sink.Add(c.Make("images", path, std::string(e.what()) + " (expected a 16-bit single-channel PNG)"));
    return std::nullopt;
  }
}

// A mask file as 0/1, after its checks (complete PNG, 8-bit, one channel, size, values 0/255).
std::optional<Image8> ReadMask(const FrameContext& c, const fs::path& path, int W, int H, int gt) {
  if (!fs::exists(path)) return std::nullopt;  // reported by the ids check
  c.sink.Items("masks");
  if (!CompleteImageBytes(c, "masks", path, gt)) return std::nullopt;
  Image8 raw;
  try {
    raw = ReadPng8(path);
  } catch (const std::exception& e) {
    c.sink.Add(c.Make("masks", path, std::string(e.what()) + " (expected an 8-bit single-channel PNG)", gt));
    return std::nullopt;
  }
  if (!CheckSize(c, "masks", path, raw, W, H, gt)) return std::nullopt;
  if (raw.channels != 1) {
    c.sink.Add(c.Make("masks", path, Printf("%d channels, expected 1", raw.channels), gt));
    return std::nullopt;
  }
  const MaskValueCounts v = CountMaskValues(raw);
  if (v.other > 0) {
    Finding f = c.Make("masks", path,
                       Printf("%lld pixel(s) neither 0 nor 255 (first at x=%d y=%d: %d); read as set when >= 128", v.other,
                              v.first_other_x, v.first_other_y, v.first_other_value),
                       gt);
    f.numbers = {{"other_values", v.other}};
    c.sink.Add(std::move(f));
  }
  return MaskToBinary(raw);
}

void CheckMaskRelations(const FrameContext& c, const std::vector<std::optional<Image8>>& mask,
                        const std::vector<std::optional<Image8>>& visib) {
  const DatasetPaths paths(c.d.root, c.d.layout);
  for (size_t g = 0; g < mask.size(); ++g) {
    if (!mask[g] || !visib[g]) continue;
    c.sink.Items("masks");
    const long long outside = CountOutside(*visib[g], *mask[g]);
    if (outside == 0) continue;
    Finding f = c.Make("masks", paths.MaskVisibPath(c.s.dir, c.im_id, static_cast<int>(g)),
                       Printf("%lld mask_visib pixel(s) outside mask (mask_visib must be a subset of mask)", outside),
                       static_cast<int>(g));
    f.numbers = {{"pixels_outside_mask", outside}};
    c.sink.Add(std::move(f));
  }
  for (size_t a = 0; a < visib.size(); ++a) {
    for (size_t b = a + 1; b < visib.size(); ++b) {
      if (!visib[a] || !visib[b]) continue;
      c.sink.Items("masks");
      const long long both = CountBoth(*visib[a], *visib[b]);
      if (both == 0) continue;
      Finding f = c.Make("masks", paths.MaskVisibPath(c.s.dir, c.im_id, static_cast<int>(b)),
                         Printf("%lld pixel(s) visible in both gt %zu and gt %zu (mask_visib of one image must be disjoint)",
                                both, a, b),
                         static_cast<int>(b));
      f.numbers = {{"overlap_pixels", both}, {"other_gt_id", a}};
      c.sink.Add(std::move(f));
    }
  }
}

}  // namespace gtforge
