#include "tools/pipelines/frame_files.h"

#include "formats/atomic_file.h"
#include "formats/image_io.h"
#include "libdata/parallel.h"

namespace gtforge {

namespace fs = std::filesystem;

namespace {

constexpr int kPngLevel = 1;  // zlib level of every PNG of a frame
constexpr int kJpegQuality = 95;  // bop_toolkit's

}  // namespace

std::vector<FrameFile> FrameImageFiles(const DatasetPaths& paths, const fs::path& scene_dir, int im,
                                       std::shared_ptr<const RenderedFrame> frame, RgbFormat rgb_format,
                                       const RenderSpec& render, double depth_scale) {
  std::vector<FrameFile> files;
  const std::shared_ptr<const RenderedFrame> f = std::move(frame);
  const fs::path rgb = paths.RgbPath(scene_dir, im, RgbExtension(rgb_format));
  if (rgb_format == RgbFormat::kJpg)
    files.push_back({"rgb", rgb, [f, rgb] { return EncodeJpeg(f->buffers.rgb, kJpegQuality, rgb.string()); }});
  else
    files.push_back({"rgb", rgb, [f, rgb] { return EncodePng(f->buffers.rgb, kPngLevel, rgb.string()); }});
  if (!f->buffers.rgb_noisy.empty()) {  // render.mode "path" with denoise: the raw path-traced image
    const fs::path noisy = scene_dir / "rgb_noisy" / (paths.ImageStem(im) + ".png");
    files.push_back({"rgb_noisy", noisy, [f, noisy] { return EncodePng(f->buffers.rgb_noisy, kPngLevel, noisy.string()); }});
  }
  const fs::path depth = paths.DepthPath(scene_dir, im);
  files.push_back({"depth", depth, [f, depth, depth_scale] {
                     return EncodePng16(QuantizeDepth(f->buffers.depth, depth_scale), kPngLevel, depth.string());
                   }});
  if (render.depth_exr) {
    const fs::path exr = scene_dir / "depth_exr" / (paths.ImageStem(im) + ".exr");
    files.push_back({"depth_exr", exr, [f, exr] { return EncodeExrDepth(f->buffers.depth, exr.string()); }});
  }
  if (render.normals) {
    const fs::path normal = scene_dir / "normal" / (paths.ImageStem(im) + ".png");
    files.push_back({"normal", normal, [f, normal] {
                       return EncodePng(EncodeNormals8(f->buffers.normals), kPngLevel, normal.string());
                     }});
  }
  for (size_t g = 0; g < f->masks.size(); ++g) {
    const int gt_id = static_cast<int>(g);
    const fs::path mask = paths.MaskPath(scene_dir, im, gt_id), visib = paths.MaskVisibPath(scene_dir, im, gt_id);
    files.push_back({"mask", mask, [f, g, mask] { return EncodeMaskPng(f->masks[g], kPngLevel, mask.string()); }});
    files.push_back({"mask_visib", visib, [f, g, visib] {
                       return EncodeMaskPng(f->masks_visib[g], kPngLevel, visib.string());
                     }});
  }
  return files;
}

void WriteFrameFiles(const std::vector<FrameFile>& files, int threads) {
  ParallelFor(static_cast<int>(files.size()), threads,
              [&](int i) { WriteFileAtomic(files[i].path, files[i].encode()); });
}

}  // namespace gtforge
