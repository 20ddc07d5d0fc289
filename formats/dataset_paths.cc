#include "formats/dataset_paths.h"

#include <stdexcept>

#include "formats/bop_io.h"
#include "formats/sixd_io.h"

namespace gtforge {

namespace fs = std::filesystem;

std::string PadId(int id, int digits) {
  if (id < 0) throw std::invalid_argument("dataset ids must be >= 0, got " + std::to_string(id));
  std::string s = std::to_string(id);
  if (static_cast<int>(s.size()) < digits) s.insert(0, digits - s.size(), '0');
  return s;
}

namespace {
bool Bop(const DatasetPaths& p) { return p.layout == DatasetLayout::kBop; }
}  // namespace

fs::path DatasetPaths::CameraPath() const { return root / (Bop(*this) ? "camera.json" : "camera.yml"); }

fs::path DatasetPaths::ModelsDir() const { return root / "models"; }

fs::path DatasetPaths::ModelsInfoPath() const {
  return ModelsDir() / (Bop(*this) ? "models_info.json" : "models_info.yml");
}

fs::path DatasetPaths::ModelPath(int obj_id) const {
  return ModelsDir() / ("obj_" + PadId(obj_id, IdDigits()) + ".ply");
}

fs::path DatasetPaths::TestTargetsPath() const {
  return Bop(*this) ? root / "test_targets_bop19.json" : fs::path();
}

fs::path DatasetPaths::SceneDir(const std::string& split, int scene_id) const {
  return root / split / PadId(scene_id, IdDigits());
}

fs::path DatasetPaths::RgbPath(const fs::path& scene_dir, int im_id, const std::string& ext) const {
  return scene_dir / "rgb" / (PadId(im_id, ImageDigits()) + "." + ext);
}

fs::path DatasetPaths::DepthPath(const fs::path& scene_dir, int im_id) const {
  return scene_dir / "depth" / (PadId(im_id, ImageDigits()) + ".png");
}

fs::path DatasetPaths::MaskPath(const fs::path& scene_dir, int im_id, int gt_id) const {
  return scene_dir / "mask" / (PadId(im_id, ImageDigits()) + "_" + PadId(gt_id, IdDigits()) + ".png");
}

fs::path DatasetPaths::MaskVisibPath(const fs::path& scene_dir, int im_id, int gt_id) const {
  return scene_dir / "mask_visib" /
         (PadId(im_id, ImageDigits()) + "_" + PadId(gt_id, IdDigits()) + ".png");
}

fs::path DatasetPaths::SceneCameraPath(const fs::path& scene_dir) const {
  return scene_dir / (Bop(*this) ? "scene_camera.json" : "info.yml");
}

fs::path DatasetPaths::SceneGtPath(const fs::path& scene_dir) const {
  return scene_dir / (Bop(*this) ? "scene_gt.json" : "gt.yml");
}

fs::path DatasetPaths::SceneGtInfoPath(const fs::path& scene_dir) const {
  return Bop(*this) ? scene_dir / "scene_gt_info.json" : fs::path();
}

void WriteSceneFiles(const DatasetPaths& paths, const fs::path& scene_dir, const BopScene& scene) {
  if (paths.layout == DatasetLayout::kBop) {
    WriteSceneCamera(paths.SceneCameraPath(scene_dir), scene.camera);
    WriteSceneGt(paths.SceneGtPath(scene_dir), scene.gt);
    if (!scene.gt_info.empty()) WriteSceneGtInfo(paths.SceneGtInfoPath(scene_dir), scene.gt_info);
  } else {
    WriteSixdInfo(paths.SceneCameraPath(scene_dir), scene.camera);
    WriteSixdGt(paths.SceneGtPath(scene_dir), scene.gt, scene.gt_info);
  }
}

void WriteDatasetFiles(const DatasetPaths& paths, const BopCamera& camera,
                       const std::map<int, ModelInfo>& models, const std::vector<TestTarget>& targets) {
  if (paths.layout == DatasetLayout::kBop) {
    WriteBopCamera(paths.CameraPath(), camera);
    WriteModelsInfo(paths.ModelsInfoPath(), models);
    WriteTestTargets(paths.TestTargetsPath(), targets);
  } else {
    WriteSixdCamera(paths.CameraPath(), camera);
    WriteSixdModelsInfo(paths.ModelsInfoPath(), models);
  }
}

}  // namespace gtforge
