#include "tools/pipelines/pvnet_export.h"

#include <cmath>
#include <cstdio>
#include <cstring>
#include <stdexcept>

#include "annotate/keypoints.h"
#include "annotate/model_info.h"
#include "formats/atomic_file.h"
#include "formats/bop_io.h"
#include "formats/dataset_paths.h"
#include "formats/image_io.h"
#include "formats/keypoints_io.h"
#include "formats/mesh_io.h"
#include "formats/npy.h"
#include "formats/output_folder.h"
#include "formats/ply_writer.h"
#include "libdata/parallel.h"

namespace gtforge {

namespace fs = std::filesystem;

namespace {

// OUT as an absolute path without a trailing separator.
std::string MatrixText(const Eigen::Matrix3d& k) {
  std::string text;
  char line[128];
  for (int r = 0; r < 3; ++r) {
    std::snprintf(line, sizeof line, "%.18e %.18e %.18e\n", k(r, 0), k(r, 1), k(r, 2));
    text += line;
  }
  return text;
}

bool SameK(const Eigen::Matrix3d& a, const Eigen::Matrix3d& b) {
  return (a - b).cwiseAbs().maxCoeff() <= 1e-9 * std::max(1.0, a.cwiseAbs().maxCoeff());
}

// Counts the non-zero pixels of channel 0 of an 8-bit mask.
long CountMask(const Image8& m) {
  long n = 0;
  for (size_t i = 0; i < m.data.size(); i += m.channels) n += m.data[i] != 0;
  return n;
}

void WriteFrame(const PvnetExportOptions& o, const PvnetFrame& f, const fs::path& dir, int i) {
  const std::string n = std::to_string(i);
  const std::string ext = f.rgb.extension().string();
  if (ext == ".jpg" || ext == ".jpeg") {
    WriteFileAtomic(dir / "rgb" / (n + ".jpg"), ReadFileBytes(f.rgb));
  } else {
    Image8 rgb = ReadPng8(f.rgb);
    if (rgb.channels == 4) {  // drop alpha: JPEG holds grey or RGB
      Image8 c(rgb.width, rgb.height, 3);
      for (size_t p = 0, q = 0; p < rgb.data.size(); p += 4, q += 3) std::memcpy(&c.data[q], &rgb.data[p], 3);
      rgb = std::move(c);
    }
    WriteJpeg(dir / "rgb" / (n + ".jpg"), rgb, o.jpeg_quality);
  }
  const Image8 visib = ReadPng8(f.mask_visib);
  Image8 mask(visib.width, visib.height, 1);
  for (size_t p = 0, q = 0; q < mask.data.size(); p += visib.channels, ++q) mask.data[q] = visib.data[p] ? 255 : 0;
  WritePng(dir / "mask" / (n + ".png"), mask);
  WriteFileAtomic(dir / "pose" / ("pose" + n + ".npy"), PoseNpyBytes(f.cam_from_model));
}

}  // namespace

std::string PoseNpyBytes(const Rigid3& cam_from_model) {
  double v[12];
  for (int r = 0; r < 3; ++r) {
    for (int c = 0; c < 3; ++c) v[r * 4 + c] = cam_from_model.rotation(r, c);
    v[r * 4 + 3] = cam_from_model.translation(r);
  }
  return EncodeNpy(NpyDtype::kF8, {3, 4}, v, sizeof v);
}

PvnetExportPlan PlanPvnetExport(const PvnetExportOptions& o) {
  if (!fs::is_directory(o.dataset)) throw std::runtime_error(o.dataset.string() + ": no such dataset folder");
  const DatasetPaths paths(o.dataset, DatasetLayout::kBop);
  PvnetExportPlan plan;
  plan.scene_dir = paths.SceneDir(o.split, o.scene_id);
  if (!fs::is_directory(plan.scene_dir))
    throw std::runtime_error(plan.scene_dir.string() + ": no scene " + std::to_string(o.scene_id) + " in split \"" +
                             o.split + "\"");
  CheckFolderWritable(o.output, o.overwrite);  // StagedFolder checks again when writing
  plan.model_path = paths.ModelPath(o.obj_id);
  if (!fs::is_regular_file(plan.model_path))
    throw std::runtime_error(plan.model_path.string() + ": no model for obj_id " + std::to_string(o.obj_id));
  if (fs::exists(paths.ModelsInfoPath())) {
    const auto info = ReadModelsInfo(paths.ModelsInfoPath());
    if (auto it = info.find(o.obj_id); it != info.end()) plan.diameter = it->second.diameter;
  }
  const BopScene scene = ReadBopSceneFolder(plan.scene_dir);
  const fs::path gt_path = paths.SceneGtPath(plan.scene_dir);
  bool annotated = false;
  for (const auto& [im_id, poses] : scene.gt) {
    ++plan.images;
    std::vector<int> ids;
    for (size_t g = 0; g < poses.size(); ++g)
      if (poses[g].obj_id == o.obj_id) ids.push_back(static_cast<int>(g));
    if (ids.empty()) { ++plan.skipped_absent; continue; }
    annotated = true;
    if (ids.size() > 1 && !o.most_visible_of_several) { ++plan.skipped_several; continue; }
    const auto info = scene.gt_info.find(im_id);
    // Visible pixels of annotation g: px_count_visib, or the mask_visib count without gt_info.
    const int image_id = im_id;  // C++17 lambdas cannot capture a structured binding (clang rejects it)
    auto visible_pixels = [&](int g) -> long {
      const fs::path mask = paths.MaskVisibPath(plan.scene_dir, image_id, g);
      if (!fs::is_regular_file(mask)) throw std::runtime_error(mask.string() + ": missing mask_visib");
      return info != scene.gt_info.end() ? info->second.at(g).px_count_visib : CountMask(ReadPng8(mask));
    };
    int gt_id = ids[0];
    long visible = visible_pixels(gt_id);
    for (size_t j = 1; j < ids.size(); ++j) {
      const long v = visible_pixels(ids[j]);
      if (v > visible) visible = v, gt_id = ids[j];
    }
    if (visible <= 0) { ++plan.skipped_invisible; continue; }
    if (ids.size() > 1) ++plan.picked_several;
    PvnetFrame f;
    f.im_id = im_id;
    f.gt_id = gt_id;
    f.cam_from_model = poses[gt_id].cam_from_model;
    f.mask_visib = paths.MaskVisibPath(plan.scene_dir, im_id, gt_id);
    f.rgb = paths.RgbPath(plan.scene_dir, im_id, "png");
    if (!fs::is_regular_file(f.rgb)) f.rgb = paths.RgbPath(plan.scene_dir, im_id, "jpg");
    if (!fs::is_regular_file(f.rgb))
      throw std::runtime_error(paths.RgbPath(plan.scene_dir, im_id, "png").string() + ": missing rgb (.png or .jpg)");
    const auto cam = scene.camera.find(im_id);
    if (cam == scene.camera.end())
      throw std::runtime_error(paths.SceneCameraPath(plan.scene_dir).string() + ": no entry for im_id " +
                               std::to_string(im_id) + " of scene_gt.json");
    if (plan.frames.empty()) plan.K = cam->second.K;
    else if (!SameK(plan.K, cam->second.K))
      throw std::runtime_error(paths.SceneCameraPath(plan.scene_dir).string() + ": im_id " + std::to_string(im_id) +
                               " has another cam_K than im_id " + std::to_string(plan.frames.front().im_id) +
                               " (the PVNet layout has one camera.txt)");
    plan.frames.push_back(f);
  }
  if (!annotated)
    throw std::runtime_error(gt_path.string() + ": obj_id " + std::to_string(o.obj_id) + " is not annotated in any image");
  if (plan.frames.empty())
    throw std::runtime_error(gt_path.string() + ": obj_id " + std::to_string(o.obj_id) +
                             " is exported in no image: " + std::to_string(plan.skipped_several) +
                             " skipped with several instances (--several most-visible exports the most visible one), " +
                             std::to_string(plan.skipped_invisible) + " not visible");
  return plan;
}

void WritePvnetExport(const PvnetExportOptions& o, const PvnetExportPlan& plan, const TriangleMesh& model,
                      double diameter, const std::vector<Eigen::Vector3f>& fps,
                      const std::vector<Eigen::Vector3f>& corners) {
  StagedFolder out(o.output, {o.overwrite});
  const fs::path& staging = out.path();
  fs::create_directories(staging / "rgb");
  fs::create_directories(staging / "mask");
  fs::create_directories(staging / "pose");
  WritePly(staging / "model.ply", model, 1.0, /*binary=*/false);
  WriteFileAtomic(staging / "camera.txt", MatrixText(plan.K));
  char line[64];
  std::snprintf(line, sizeof line, "%.18e\n", diameter);
  WriteFileAtomic(staging / "diameter.txt", line);
  if (!fps.empty()) WritePointsText(staging / "fps.txt", fps);
  if (!corners.empty()) WritePointsText(staging / "corners.txt", corners);
  ParallelFor(static_cast<int>(plan.frames.size()), o.threads,
              [&](int i) { WriteFrame(o, plan.frames[i], staging, i); });
  out.Commit();
}

PvnetExportSummary RunPvnetExport(const PvnetExportOptions& o) {
  PvnetExportSummary out;
  out.plan = PlanPvnetExport(o);
  const TriangleMesh model = LoadMesh(out.plan.model_path, 0.001);  // BOP models are in mm
  out.diameter = out.plan.diameter ? *out.plan.diameter : ComputeModelInfo(model).diameter;
  KeypointOptions ko;
  ko.k = o.keypoints;
  ko.source = KeypointSource::kVertices;
  ko.threads = o.threads;
  if (static_cast<int>(model.vertices.size()) < ko.k)
    throw std::runtime_error(out.plan.model_path.string() + ": fewer vertices than K = " + std::to_string(ko.k));
  const ModelKeypoints kp = ComputeKeypoints(model, ko);
  WritePvnetExport(o, out.plan, model, out.diameter, kp.fps,
                   std::vector<Eigen::Vector3f>(kp.corners.begin(), kp.corners.end()));
  return out;
}

}  // namespace gtforge
