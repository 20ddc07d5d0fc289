#include "tools/pipelines/decode_inputs.h"

#include <cstring>
#include <stdexcept>

#include "annotate/keypoints.h"
#include "formats/bop_io.h"
#include "formats/dataset_paths.h"
#include "formats/image_io.h"
#include "formats/keypoints_io.h"
#include "formats/mesh_io.h"
#include "formats/npy.h"
#include "tools/pipelines/eval_pose_inputs.h"
#include "tools/pipelines/eval_targets.h"

namespace gtforge {

namespace fs = std::filesystem;

DecodeDataset ReadDecodeDataset(const fs::path& dataset, const std::string& split, const fs::path& keypoints_path,
                                ProgressReporter& progress) {
  const DatasetPaths paths(dataset, DatasetLayout::kBop);
  DecodeDataset d;
  d.camera = ReadBopCamera(paths.CameraPath());
  const std::map<int, ModelInfo> info = ReadModelsInfo(paths.ModelsInfoPath());
  const fs::path kp_file = !keypoints_path.empty() ? keypoints_path : paths.ModelsDir() / "keypoints.json";
  const bool have_file = !keypoints_path.empty() || fs::exists(kp_file);
  std::map<int, ModelKeypoints> keypoints;
  if (have_file) keypoints = ReadKeypointsJson(kp_file);
  d.keypoints_source = have_file ? kp_file.string() : "computed (k = 8, as gtforge keypoints)";
  if (!have_file) progress.Note("no " + kp_file.string() + ": keypoints computed as `gtforge keypoints` does (k = 8)");
  for (const auto& [obj_id, mi] : info) {
    DecodeModel m;
    m.mesh = LoadMesh(paths.ModelPath(obj_id), 1e-3);
    m.diameter = mi.diameter;
    std::vector<Eigen::Vector3d> vertices;
    for (const Eigen::Vector3f& v : m.mesh.vertices) vertices.push_back(v.cast<double>());
    m.vertices = std::make_shared<const PosePoints>(std::move(vertices));
    if (!have_file) keypoints[obj_id] = ComputeKeypoints(m.mesh, KeypointOptions());
    if (keypoints.count(obj_id)) {
      for (const Eigen::Vector3f& p : keypoints.at(obj_id).fps) m.keypoints.push_back(p.cast<double>());
      m.keypoints.push_back(keypoints.at(obj_id).centre.cast<double>());
    }
    d.models.emplace(obj_id, std::move(m));
  }
  for (int scene_id : SceneIdsOfSplit(dataset / split)) {
    const fs::path dir = paths.SceneDir(split, scene_id);
    const BopScene scene = ReadBopSceneFolder(dir);
    for (const auto& [im_id, gt] : scene.gt) {
      DecodeFrame f;
      f.scene_id = scene_id;
      f.im_id = im_id;
      f.scene_dir = dir;
      if (!scene.camera.count(im_id))
        throw std::runtime_error(paths.SceneCameraPath(dir).string() + ": no entry for im_id " + std::to_string(im_id));
      f.camera = scene.camera.at(im_id);
      f.gt = gt;
      if (scene.gt_info.count(im_id)) f.gt_info = scene.gt_info.at(im_id);
      for (const GtPose& g : gt)
        if (!d.models.count(g.obj_id))
          throw std::runtime_error(paths.SceneGtPath(dir).string() + ": im_id " + std::to_string(im_id) + ": obj_id " +
                                   std::to_string(g.obj_id) + " is not in models_info.json");
      d.frames.push_back(std::move(f));
    }
  }
  return d;
}

fs::path InstanceMapsPath(const fs::path& maps_dir, int scene_id, int im_id, int gt_id) {
  return maps_dir / PadId(scene_id, 6) / (PadId(im_id, 6) + "_" + PadId(gt_id, 6) + ".npy");
}

KeypointMaps ReadInstanceMaps(const fs::path& path, int width, int height, int keypoints, bool distances) {
  const NpyArray a = ReadNpy(path);
  const size_t channels = 1 + (distances ? 1 : 2) * static_cast<size_t>(keypoints);
  const std::string expected = "(" + std::to_string(height) + ", " + std::to_string(width) + ", " +
                               std::to_string(channels) + ")";
  if (a.dtype != NpyDtype::kF4) throw std::runtime_error(path.string() + ": dtype must be '<f4' (float32)");
  if (a.shape.size() != 3 || a.shape[0] != static_cast<size_t>(height) || a.shape[1] != static_cast<size_t>(width) ||
      a.shape[2] != channels) {
    std::string got = "(";
    for (size_t i = 0; i < a.shape.size(); ++i) got += (i ? ", " : "") + std::to_string(a.shape[i]);
    throw std::runtime_error(path.string() + ": shape " + got + (a.shape.size() == 1 ? ",)" : ")") + ", expected " +
                             expected + " = (H, W, 1 + " + (distances ? "N" : "2N") + ") for the " +
                             (distances ? "distance" : "vector") + " decoder with N = " + std::to_string(keypoints) +
                             " keypoints");
  }
  std::vector<float> v(a.size());
  std::memcpy(v.data(), a.data.data(), a.data.size());
  return KeypointMapsFromDense(v.data(), height, width, static_cast<int>(channels), keypoints, distances);
}

Image8 ReadVisibleMask(const DecodeFrame& frame, int gt_id) {
  const DatasetPaths paths(fs::path(), DatasetLayout::kBop);
  const fs::path path = paths.MaskVisibPath(frame.scene_dir, frame.im_id, gt_id);
  Image8 m = ReadPng8(path);
  if (m.channels != 1) throw std::runtime_error(path.string() + ": expected a single-channel mask");
  for (uint8_t& v : m.data) v = v ? 1 : 0;
  return m;
}

ImageF ReadDepthMetres(const DecodeFrame& frame) {
  const DatasetPaths paths(fs::path(), DatasetLayout::kBop);
  const fs::path path = paths.DepthPath(frame.scene_dir, frame.im_id);
  if (!fs::exists(path)) return {};
  const Image16 raw = ReadPng16(path);
  ImageF d(raw.width, raw.height, 1, 0.f);
  const double scale = frame.camera.depth_scale * 1e-3;
  for (size_t i = 0; i < raw.data.size(); ++i) d.data[i] = static_cast<float>(raw.data[i] * scale);
  return d;
}

}  // namespace gtforge
