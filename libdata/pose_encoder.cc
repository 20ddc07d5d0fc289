#include "libdata/pose_encoder.h"

#include <algorithm>
#include <stdexcept>
#include <string>

namespace gtforge {

void PoseEncoderOptions::Check() const {
  if (crop_size < 1 || crop_size > 4096) throw std::invalid_argument("pose encoder: crop size must be in [1, 4096]");
  if (!(padding >= 0.1 && padding <= 100)) throw std::invalid_argument("pose encoder: padding must be in [0.1, 100]");
  if (!(min_side >= 1 && min_side <= 1e6)) throw std::invalid_argument("pose encoder: min side must be in [1, 1e6]");
  if (points < 1 || points > 1000000) throw std::invalid_argument("pose encoder: points must be in [1, 1000000]");
  if (min_pixels < 0) throw std::invalid_argument("pose encoder: min pixels must be >= 0");
}

PixelMap CropFromImage(const PixelBox& b, const PoseEncoderOptions& o) {
  const double cx = b[0] + 0.5 * b[2], cy = b[1] + 0.5 * b[3];
  const double side = std::max(o.min_side, o.padding * (std::max(b[2], b[3]) + 1));
  const double s = o.crop_size / side, centre = 0.5 * (o.crop_size - 1);
  return {s, s, centre - s * cx, centre - s * cy};
}

namespace {

template <typename T>
void Append(std::vector<T>& out, const Image<T>& im) {
  out.insert(out.end(), im.data.begin(), im.data.end());
}

}  // namespace

void EncodePose(const BopFrame& f, const std::map<int, ObjectModel>& models, const PoseEncoderOptions& o, Batch& batch) {
  o.Check();
  const size_t S = static_cast<size_t>(o.crop_size), P = static_cast<size_t>(o.points);
  std::vector<const FrameObject*> kept;
  for (const FrameObject& obj : f.objects) {
    const PixelBox& box = BoxKnown(obj.bbox_visib) ? obj.bbox_visib : obj.bbox_obj;
    if (!BoxKnown(box)) continue;
    if (!obj.mask_visib.empty()) {
      long n = 0;
      for (uint8_t v : obj.mask_visib.data) n += v != 0;
      if (n < o.min_pixels || n == 0) continue;
    }
    if (!models.count(obj.obj_id))
      throw std::invalid_argument("pose encoder: no model for obj_id " + std::to_string(obj.obj_id));
    kept.push_back(&obj);
  }
  const bool masks = !kept.empty() && !kept[0]->mask.empty(), visib = !kept.empty() && !kept[0]->mask_visib.empty();
  size_t keypoint_count = kept.empty() ? 0 : models.at(kept[0]->obj_id).keypoints.size();
  for (const FrameObject* obj : kept)
    if (models.at(obj->obj_id).keypoints.size() != keypoint_count) keypoint_count = 0;
  const size_t N = kept.size();
  std::vector<uint8_t> rgb, mask, mask_visib;
  std::vector<float> depth, K, maps, box, box_image, pose, visib_fract, points, keypoints;
  std::vector<int32_t> obj_ids, gt_ids;
  const float mirror = f.mirrored ? -1.f : 1.f;
  for (const FrameObject* obj : kept) {
    const PixelBox& b = BoxKnown(obj->bbox_visib) ? obj->bbox_visib : obj->bbox_obj;
    const PixelMap m = CropFromImage(b, o);
    if (!f.rgb.empty()) Append(rgb, WarpBilinear(f.rgb, m, o.crop_size, o.crop_size));
    if (masks) Append(mask, WarpNearest(obj->mask, m, o.crop_size, o.crop_size));
    if (visib) Append(mask_visib, WarpNearest(obj->mask_visib, m, o.crop_size, o.crop_size));
    if (!f.depth_mm.empty()) Append(depth, WarpNearest(f.depth_mm, m, o.crop_size, o.crop_size));
    const Eigen::Matrix3d k = m.Matrix() * f.K;
    for (int r = 0; r < 9; ++r) K.push_back(static_cast<float>(k(r / 3, r % 3)));
    maps.insert(maps.end(), {float(m.sx), 0.f, float(m.tx), 0.f, float(m.sy), float(m.ty)});
    const PixelBox cb = m.Apply(b);
    for (int r = 0; r < 4; ++r) box.push_back(static_cast<float>(cb[r])), box_image.push_back(static_cast<float>(b[r]));
    for (int r = 0; r < 12; ++r)
      pose.push_back(static_cast<float>(r % 4 < 3 ? obj->cam_from_model.rotation(r / 4, r % 4)
                                                  : obj->cam_from_model.translation(r / 4)));
    obj_ids.push_back(obj->obj_id);
    gt_ids.push_back(obj->gt_id);
    visib_fract.push_back(static_cast<float>(obj->visib_fract));
    const ObjectModel& model = models.at(obj->obj_id);
    if (model.points.empty()) throw std::invalid_argument("pose encoder: the model of obj_id " + std::to_string(obj->obj_id) + " has no points");
    const size_t V = model.points.size();
    for (size_t i = 0; i < P; ++i) {
      const Eigen::Vector3f& p = model.points[i * V / P];
      points.insert(points.end(), {mirror * p.x(), p.y(), p.z()});
    }
    for (size_t i = 0; i < keypoint_count; ++i)
      keypoints.insert(keypoints.end(), {mirror * model.keypoints[i].x(), model.keypoints[i].y(), model.keypoints[i].z()});
  }
  if (!f.rgb.empty()) batch.Add("rgb", {N, S, S, 3}, std::move(rgb));
  if (masks) batch.Add("mask", {N, S, S}, std::move(mask));
  if (visib || N == 0) batch.Add("mask_visib", {N, S, S}, std::move(mask_visib));
  if (!f.depth_mm.empty()) batch.Add("depth", {N, S, S}, std::move(depth));
  batch.Add("K", {N, 3, 3}, std::move(K));
  batch.Add("crop_from_image", {N, 2, 3}, std::move(maps));
  batch.Add("box", {N, 4}, std::move(box));
  batch.Add("box_image", {N, 4}, std::move(box_image));
  batch.Add("pose", {N, 3, 4}, std::move(pose));
  batch.Add("obj_id", {N}, std::move(obj_ids));
  batch.Add("gt_id", {N}, std::move(gt_ids));
  batch.Add("visib_fract", {N}, std::move(visib_fract));
  batch.Add("model_points", {N, P, 3}, std::move(points));
  if (keypoint_count) batch.Add("keypoints_3d", {N, keypoint_count, 3}, std::move(keypoints));
  std::vector<float> fk(9);
  for (int r = 0; r < 9; ++r) fk[r] = static_cast<float>(f.K(r / 3, r % 3));
  batch.Add("frame_K", {3, 3}, std::move(fk));
  batch.Add("image_size", {2}, std::vector<int32_t>{f.height, f.width});
  batch.info.emplace_back("mirrored", f.mirrored ? "1" : "0");
}

}  // namespace gtforge
