// validate, BOP: the pictures of a frame for report.html. The overlay is the stored RGB (grey when
// unreadable) with each re-rendered silhouette outlined in green and, tinted red, the pixels where
// a stored mask and its re-render disagree: there the pose or the mask is wrong. The depth difference maps stored -
// rendered depth on the front-most annotated object: red = stored farther, blue = stored nearer,
// saturated at 2x the depth tolerance, white = agreement, dark grey = no stored depth.
#include <algorithm>
#include <cmath>

#include "formats/dataset_paths.h"
#include "formats/image_io.h"
#include "libdata/bop_checks.h"
#include "tools/pipelines/validate_bop.h"

namespace gtforge {

namespace {

bool OnOutline(const Image8& m, int x, int y) {
  if (!m.at(x, y)) return false;
  return x == 0 || y == 0 || x == m.width - 1 || y == m.height - 1 || !m.at(x - 1, y) || !m.at(x + 1, y) ||
         !m.at(x, y - 1) || !m.at(x, y + 1);
}

// Blends red into the pixels where the stored mask and the re-render disagree.
void TintDisagreement(Image8& img, const Image8& stored, const Image8& rendered) {
  for (int y = 0; y < img.height; ++y)
    for (int x = 0; x < img.width; ++x)
      if ((stored.at(x, y) != 0) != (rendered.at(x, y) != 0)) {
        img.at(x, y, 0) = static_cast<uint8_t>((img.at(x, y, 0) + 3 * 255) / 4);
        img.at(x, y, 1) = static_cast<uint8_t>(img.at(x, y, 1) / 4);
        img.at(x, y, 2) = static_cast<uint8_t>(img.at(x, y, 2) / 4);
      }
}

void Paint(Image8& img, const Image8& mask, uint8_t r, uint8_t g, uint8_t b) {
  for (int y = 0; y < img.height; ++y)
    for (int x = 0; x < img.width; ++x)
      if (OnOutline(mask, x, y)) img.at(x, y, 0) = r, img.at(x, y, 1) = g, img.at(x, y, 2) = b;
}

Image8 AsRgb(const Image8& in, int W, int H) {
  Image8 out(W, H, 3, 96);
  if (in.width != W || in.height != H) return out;
  for (int y = 0; y < H; ++y)
    for (int x = 0; x < W; ++x)
      for (int k = 0; k < 3; ++k) out.at(x, y, k) = in.at(x, y, in.channels >= 3 ? k : 0);
  return out;
}

}  // namespace

FramePictures DrawBopFrame(const BopOnDisk& d, const BopModels& models, const BopFrameRef& frame,
                           const ValidateOptions& o, int threads) {
  FramePictures out;
  const BopSceneOnDisk& s = d.scenes.at(frame.scene);
  const auto cam = s.camera.find(frame.im_id);
  if (!d.camera || cam == s.camera.end() || !IntrinsicsProblem(cam->second.K, d.camera->camera.width,
                                                               d.camera->camera.height).empty())
    return out;
  const int W = d.camera->camera.width, H = d.camera->camera.height;
  const DatasetPaths paths(d.root, d.layout);
  const std::vector<GtPose>& gt = s.gt.at(frame.im_id);
  std::vector<MeshInstance> objects;
  for (const GtPose& p : gt) {
    auto m = models.mesh_of_obj.find(p.obj_id);
    if (m == models.mesh_of_obj.end()) return out;
    objects.push_back({m->second, p.cam_from_model});
  }
  const AnnotationRender render =
      RenderAnnotatedObjects(*models.library, objects, PinholeCamera::FromK(cam->second.K, W, H), threads);
  Image8 rgb;
  auto ext = s.rgb_ext.find(frame.im_id);
  try {
    if (ext != s.rgb_ext.end()) rgb = ReadPng8(paths.RgbPath(s.dir, frame.im_id, ext->second));
  } catch (const std::exception&) {
  }
  out.overlay = AsRgb(rgb, W, H);
  for (size_t g = 0; g < gt.size(); ++g) {
    try {
      const Image8 stored = MaskToBinary(ReadPng8(paths.MaskPath(s.dir, frame.im_id, static_cast<int>(g))));
      if (stored.width == W && stored.height == H && stored.channels == 1)
        TintDisagreement(out.overlay, stored, render.silhouettes[g].mask);
    } catch (const std::exception&) {
    }
  }
  for (size_t g = 0; g < gt.size(); ++g) Paint(out.overlay, render.silhouettes[g].mask, 0, 255, 0);
  out.depth_difference = Image8(W, H, 3, 0);
  Image16 depth;
  try {
    depth = ReadPng16(paths.DepthPath(s.dir, frame.im_id));
  } catch (const std::exception&) {
    return out;
  }
  if (depth.width != W || depth.height != H) return out;
  const double range_mm = 2 * o.depth_tolerance_mm;
  for (int y = 0; y < H; ++y) {
    for (int x = 0; x < W; ++x) {
      if (render.instance.at(x, y) < 0) continue;
      uint8_t* px = &out.depth_difference.at(x, y, 0);
      const double stored_mm = depth.at(x, y) * cam->second.depth_scale;
      if (stored_mm <= 0) {
        px[0] = px[1] = px[2] = 48;
        continue;
      }
      const double diff = std::clamp((stored_mm - render.depth.at(x, y) * 1000.0) / range_mm, -1.0, 1.0);
      const auto fade = static_cast<uint8_t>(std::lround(255 * (1 - std::abs(diff))));
      px[0] = diff > 0 ? 255 : fade;
      px[1] = fade;
      px[2] = diff < 0 ? 255 : fade;
    }
  }
  return out;
}

}  // namespace gtforge
