// validate, BOP part 3: one frame. Its images and masks are read and checked (validate_bop_images.cc), its annotated
// objects re-rendered at their poses (render/annotation_rerender.h) and compared with the
// stored depth and masks (annotate/render_comparison.h), and its scene_gt_info recomputed by
// bop_toolkit's rules (annotate/gt_info.h) from the masks and depth on disk.
#include <cmath>

#include "annotate/gt_info.h"
#include "annotate/render_comparison.h"
#include "formats/dataset_paths.h"
#include "libdata/bop_checks.h"
#include "tools/pipelines/validate_bop_frame.h"

namespace gtforge {

namespace fs = std::filesystem;

namespace {

// Why a stored mask does not match its re-render: swapped with another gt, shifted by whole
// pixels, or rendered with OpenGL pixel centres; empty when none of these explains it.
std::string DiagnoseMask(const FrameContext& c, const BopModels& models, const std::vector<MeshInstance>& objects,
                         const AnnotationRender& render, const PinholeCamera& camera, int g, const Image8& stored,
                         double iou, const ValidateOptions& o, nlohmann::json& numbers) {
  for (size_t h = 0; h < render.silhouettes.size(); ++h) {
    if (static_cast<int>(h) == g) continue;
    const double other = MaskIoU(stored, render.silhouettes[h].mask);
    if (other >= o.min_mask_iou && other > iou) {
      numbers["matches_gt_id"] = h;
      numbers["iou_with_that_render"] = other;
      return Printf("it matches the re-render of gt %zu (obj %d) with IoU %.3f: masks of gt %d and gt %zu swapped?", h,
                    c.s.gt.at(c.im_id)[h].obj_id, other, g, h);
    }
  }
  const MaskShift shift = BestMaskShift(stored, render.silhouettes[g].mask, 2);
  if ((shift.dx || shift.dy) && shift.iou >= o.min_mask_iou && shift.iou > iou + 0.01) {
    numbers["offset_px"] = {-shift.dx, -shift.dy};
    numbers["iou_after_shifting_back"] = shift.iou;
    return Printf("the stored mask is the re-render offset by (%+d, %+d) px (IoU %.3f after shifting it back)", -shift.dx,
                  -shift.dy, shift.iou);
  }
  PinholeCamera gl = camera;
  gl.cx -= 0.5, gl.cy -= 0.5;
  const double gl_iou = MaskIoU(stored, RenderAnnotatedSilhouette(*models.library, objects, g, gl, 1).mask);
  numbers["iou_with_opengl_pixel_centres"] = gl_iou;
  if (gl_iou > iou + 0.005 && gl_iou >= o.min_mask_iou)
    return Printf("it matches a render that samples pixel (u, v) at (u + 0.5, v + 0.5) in K's frame (IoU %.3f): "
                  "OpenGL pixel centres, as bop_toolkit's renderers; gtforge samples at integer (u, v) (DESIGN.md §2)",
                  gl_iou);
  return "";
}

void ComparePose(const FrameContext& c, const BopModels& models, const std::vector<MeshInstance>& objects,
                 const AnnotationRender& render, const PinholeCamera& camera, int g, const Image8& mask,
                 const Image8& visib, const std::optional<ImageF>& depth, double depth_scale_mm,
                 const ValidateOptions& o, double& badness) {
  const DatasetPaths paths(c.d.root, c.d.layout);
  const ImageF no_depth(camera.width, camera.height, 1, 0.f);
  const double tol = o.depth_tolerance_mm / 1000.0;
  const GtRenderComparison r = CompareWithRender(render, g, mask, visib, depth ? *depth : no_depth, tol);
  const fs::path gt_file = paths.SceneGtPath(c.s.dir);
  if (depth && r.depth_px > 0) {
    c.sink.Items("pose_depth");
    const double offset_mm = r.median_offset * 1000.0;
    c.sink.Observe("pose_depth", 1 - r.depth_share,
                   Printf("%.1f%% agree, median offset %+.2f mm, p95 |residual| %.3f mm at %s", 100 * r.depth_share,
                          offset_mm, r.p95_abs_residual * 1000.0, c.Where(g).c_str()));
    badness = std::max(badness, 1 - r.depth_share);
    const bool biased = std::abs(offset_mm) > o.depth_bias_mm;
    const double residual_mm = r.p95_abs_residual * 1000.0;
    const double residual_limit_mm = std::max(o.exact_depth_residual_mm, depth_scale_mm);
    const bool inexact = o.exact && residual_mm > residual_limit_mm;
    if (r.depth_share < o.min_depth_share || biased || inexact) {
      std::string why;
      if (std::abs(r.median_ratio - 1) > 0.02)
        why = Printf("median stored / rendered depth = %.4g: depth_scale or the depth unit is off by that factor",
                     r.median_ratio);
      else if (biased)
        why = Printf("median stored - rendered depth = %+.2f mm (limit %.2f): the pose is off along the view axis or the "
                     "depth is offset", offset_mm, o.depth_bias_mm);
      else if (inexact)
        why = Printf("exact mode: the 95th percentile of |stored - rendered depth| is %.3f mm (limit %.3f mm): the "
                     "pose differs slightly from the one the depth was rendered at (a small rotation or shift)",
                     residual_mm, residual_limit_mm);
      else
        why = "the pose (or the depth) is wrong";
      Finding f = c.Make("pose_depth", gt_file,
                         Printf("stored depth agrees with the re-render within %.3g mm on %.1f%% of %lld mask_visib pixels; ",
                                o.depth_tolerance_mm, 100 * r.depth_share, r.depth_px) + why, g);
      f.numbers = {{"depth_share", r.depth_share}, {"compared_px", r.depth_px}, {"median_offset_mm", offset_mm},
                   {"median_ratio", r.median_ratio}, {"tolerance_mm", o.depth_tolerance_mm},
                   {"p95_abs_residual_mm", residual_mm}};
      c.sink.Add(std::move(f));
    }
  }
  c.sink.Items("pose_mask");
  const double worst_iou = std::min(r.mask_iou, r.visib_iou);
  c.sink.Observe("pose_mask", 1 - worst_iou,
                 Printf("IoU mask %.3f, mask_visib %.3f at %s", r.mask_iou, r.visib_iou, c.Where(g).c_str()));
  badness = std::max(badness, 1 - worst_iou);
  if (worst_iou >= o.min_mask_iou) return;
  nlohmann::json numbers = {{"mask_iou", r.mask_iou}, {"visib_iou", r.visib_iou}, {"mask_px", r.mask_px},
                            {"rendered_px", r.rendered_px}, {"visib_px", r.visib_px},
                            {"expected_visib_px", r.expected_visib_px}};
  std::string message;
  fs::path file;
  if (r.mask_iou < o.min_mask_iou) {
    file = paths.MaskPath(c.s.dir, c.im_id, g);
    message = Printf("IoU of the stored mask with the object re-rendered at its pose is %.3f (%lld vs %lld px)", r.mask_iou,
                     r.mask_px, r.rendered_px);
    const std::string why = DiagnoseMask(c, models, objects, render, camera, g, mask, r.mask_iou, o, numbers);
    message += why.empty() ? ": the pose or the mask is wrong" : ": " + why;
  } else {
    file = paths.MaskVisibPath(c.s.dir, c.im_id, g);
    message = Printf("IoU of the stored mask_visib with the visible part of the re-render (by the stored depth, tolerance "
                     "%.3g mm) is %.3f (%lld vs %lld px)", o.depth_tolerance_mm, r.visib_iou, r.visib_px, r.expected_visib_px);
  }
  Finding f = c.Make("pose_mask", file, message, g);
  f.numbers = numbers;
  c.sink.Add(std::move(f));
}

void CompareGtInfo(const FrameContext& c, int g, const GtInfo& stored, const GtInfo& computed) {
  c.sink.Items("gt_info");
  nlohmann::json diff = nlohmann::json::object();
  std::string text;
  auto field = [&](const char* name, const nlohmann::json& s, const nlohmann::json& r) {
    if (s == r) return;
    diff[name] = {{"stored", s}, {"recomputed", r}};
    text += std::string(text.empty() ? "" : ", ") + name + " " + s.dump() + " (recomputed " + r.dump() + ")";
  };
  field("bbox_obj", stored.bbox_obj, computed.bbox_obj);
  field("bbox_visib", stored.bbox_visib, computed.bbox_visib);
  field("px_count_all", stored.px_count_all, computed.px_count_all);
  field("px_count_valid", stored.px_count_valid, computed.px_count_valid);
  field("px_count_visib", stored.px_count_visib, computed.px_count_visib);
  const double dv = std::abs(stored.visib_fract - computed.visib_fract);
  if (dv > 1e-6) field("visib_fract", stored.visib_fract, computed.visib_fract);
  c.sink.Observe("gt_info", dv + diff.size(), diff.empty() ? Printf("visib_fract off by %.2g at %s", dv, c.Where(g).c_str())
                                                           : Printf("%zu field(s) differ at %s", diff.size(), c.Where(g).c_str()));
  if (diff.empty()) return;
  if (diff.contains("px_count_all") || diff.contains("bbox_obj"))
    text += " (px_count_all and bbox_obj come from the re-render at the stored pose: where pose_mask fails too, the "
            "pose is wrong rather than scene_gt_info)";
  Finding f = c.Make("gt_info", DatasetPaths(c.d.root, c.d.layout).SceneGtInfoPath(c.s.dir),
                     "\"" + std::to_string(c.im_id) + "\"[" + std::to_string(g) + "]: " + text, g);
  f.numbers = diff;
  c.sink.Add(std::move(f));
}

// SIXD: gt.yml's obj_bb is bop_toolkit's bbox_obj (formats/sixd_io.h, WriteSixdGt).
void CompareObjBb(const FrameContext& c, int g, const std::array<int, 4>& stored, const GtInfo& computed) {
  c.sink.Items("gt_info");
  const nlohmann::json s = stored, r = computed.bbox_obj;
  if (s == r) return;
  Finding f = c.Make("gt_info", DatasetPaths(c.d.root, c.d.layout).SceneGtPath(c.s.dir),
                     Printf("%d[%d].obj_bb ", c.im_id, g) + s.dump() + " (recomputed " + r.dump() + ")", g);
  f.numbers = {{"obj_bb", {{"stored", s}, {"recomputed", r}}}};
  c.sink.Add(std::move(f));
}

}  // namespace

FrameOutcome CheckBopFrame(const BopOnDisk& d, const BopModels& models, const BopFrameRef& frame,
                           const ValidateOptions& o, int threads) {
  FrameOutcome out;
  const BopSceneOnDisk& s = d.scenes.at(frame.scene);
  const FrameContext c{d, s, frame.im_id, out.sink};
  const std::vector<GtPose>& gt = s.gt.at(frame.im_id);
  const auto cam = s.camera.find(frame.im_id);
  const int W = d.camera ? d.camera->camera.width : -1, H = d.camera ? d.camera->camera.height : -1;
  if (W <= 0 || H <= 0 || cam == s.camera.end()) return out;  // reported with camera.json / scene_camera.json
  const std::optional<Image8> rgb = ReadRgb(c, W, H);
  const std::optional<ImageF> depth = ReadDepth(c, W, H, cam->second.depth_scale);
  const DatasetPaths paths(d.root, d.layout);
  std::vector<std::optional<Image8>> mask(gt.size()), visib(gt.size());
  if (s.has_masks) {
    for (size_t g = 0; g < gt.size(); ++g) {
      const int gt_id = static_cast<int>(g);
      mask[g] = ReadMask(c, paths.MaskPath(s.dir, frame.im_id, gt_id), W, H, gt_id);
      visib[g] = ReadMask(c, paths.MaskVisibPath(s.dir, frame.im_id, gt_id), W, H, gt_id);
    }
    CheckMaskRelations(c, mask, visib);
  }
  // The re-render needs every object's model (an occluder missing would change the others).
  std::vector<MeshInstance> objects;
  for (const GtPose& p : gt) {
    auto m = models.mesh_of_obj.find(p.obj_id);
    if (m == models.mesh_of_obj.end()) return out;  // reported by the ids / models_info checks
    objects.push_back({m->second, p.cam_from_model});
  }
  const PinholeCamera camera = PinholeCamera::FromK(cam->second.K, W, H);
  if (!IntrinsicsProblem(cam->second.K, W, H).empty()) return out;
  const AnnotationRender render = RenderAnnotatedObjects(*models.library, objects, camera, threads);
  std::vector<GtInfo> infos;
  for (size_t g = 0; g < gt.size(); ++g) {
    if (!mask[g] || !visib[g]) continue;
    ComparePose(c, models, objects, render, camera, static_cast<int>(g), *mask[g], *visib[g], depth,
                cam->second.depth_scale, o, out.badness);
    if (!depth) continue;
    Silhouette on_disk = render.silhouettes[g];  // px_count_all and bbox_obj need the canvas
    on_disk.mask = *mask[g];
    infos.push_back(ComputeGtInfo(on_disk, *visib[g], *depth));
  }
  if (infos.size() == gt.size()) {
    auto bb = s.obj_bb.find(frame.im_id);
    if (bb != s.obj_bb.end() && bb->second.size() == gt.size())
      for (size_t g = 0; g < gt.size(); ++g) CompareObjBb(c, static_cast<int>(g), bb->second[g], infos[g]);
    if (s.gt_info) {
      auto stored = s.gt_info->find(frame.im_id);
      if (stored != s.gt_info->end() && stored->second.size() == gt.size())
        for (size_t g = 0; g < gt.size(); ++g) CompareGtInfo(c, static_cast<int>(g), stored->second[g], infos[g]);
    }
    out.gt_info = std::move(infos);
  }
  if (out.sink.errors() > 0) out.badness += 1;
  (void)rgb;
  return out;
}

}  // namespace gtforge
