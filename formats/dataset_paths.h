// File paths of the BOP19 and SIXD 2017 layouts (DESIGN.md §3.1), so writers and readers never
// spell folder names or zero padding themselves.
//
//                     kBop                                  kSixd
//   camera            camera.json                           camera.yml
//   models info       models/models_info.json               models/models_info.yml
//   model             models/obj_000001.ply                 models/obj_01.ply
//   scene folder      {split}/000001/                       {split}/01/
//   rgb / depth       rgb/000012.png, depth/000012.png      rgb/0012.png, depth/0012.png
//   mask              mask/000012_000003.png                mask/0012_03.png
//   mask_visib        mask_visib/000012_000003.png          mask_visib/0012_03.png
//   scene camera      scene_camera.json                     info.yml
//   scene gt          scene_gt.json                         gt.yml
//   scene gt_info     scene_gt_info.json                    (none: empty path)
//   test targets      test_targets_bop19.json               (none: empty path)
//
// SIXD 2017 itself defines no per-instance masks (its test `mask/` folder held regions of
// interest); gtforge writes one 0/255 mask per annotation there, named like BOP's but with
// SIXD's 4-digit image and 2-digit annotation ids. Ids wider than the padding just grow.
#pragma once

#include <filesystem>
#include <map>
#include <string>
#include <vector>
#include <utility>

#include "libdata/bop.h"

namespace gtforge {

// `id` zero-padded to `digits` ("000012"); throws std::invalid_argument for a negative id.
std::string PadId(int id, int digits);

struct DatasetPaths {
  DatasetLayout layout = DatasetLayout::kBop;
  std::filesystem::path root;  // the dataset folder; empty gives paths relative to it

  DatasetPaths() = default;
  DatasetPaths(std::filesystem::path root_, DatasetLayout layout_)
      : layout(layout_), root(std::move(root_)) {}

  std::filesystem::path CameraPath() const;      // dataset-wide camera file
  std::filesystem::path ModelsDir() const;       // root/models
  std::filesystem::path ModelsInfoPath() const;  // models/models_info.{json,yml}
  std::filesystem::path ModelPath(int obj_id) const;  // models/obj_{id}.ply
  std::filesystem::path TestTargetsPath() const;      // BOP only; empty for SIXD
  // root/split/{scene_id padded}; split is e.g. "train_pbr", "test".
  std::filesystem::path SceneDir(const std::string& split, int scene_id) const;
  // scene_dir/rgb/{im_id padded}.{ext}; ext without the dot ("png", "jpg").
  std::filesystem::path RgbPath(const std::filesystem::path& scene_dir, int im_id,
                                const std::string& ext = "png") const;
  std::filesystem::path DepthPath(const std::filesystem::path& scene_dir, int im_id) const;
  std::filesystem::path MaskPath(const std::filesystem::path& scene_dir, int im_id, int gt_id) const;
  std::filesystem::path MaskVisibPath(const std::filesystem::path& scene_dir, int im_id, int gt_id) const;
  std::filesystem::path SceneCameraPath(const std::filesystem::path& scene_dir) const;
  std::filesystem::path SceneGtPath(const std::filesystem::path& scene_dir) const;
  std::filesystem::path SceneGtInfoPath(const std::filesystem::path& scene_dir) const;  // BOP only

  // The padded image id used in image file names: "000012" (BOP), "0012" (SIXD).
  std::string ImageStem(int im_id) const { return PadId(im_id, ImageDigits()); }
  int ImageDigits() const { return layout == DatasetLayout::kBop ? 6 : 4; }
  int IdDigits() const { return layout == DatasetLayout::kBop ? 6 : 2; }  // scenes, objects, gt ids
};

// Writes a scene's annotation files in `paths.layout`: BOP scene_camera.json, scene_gt.json and
// (when scene.gt_info is non-empty) scene_gt_info.json; SIXD info.yml and gt.yml (obj_bb from
// gt_info's bbox_obj, see WriteSixdGt).
void WriteSceneFiles(const DatasetPaths& paths, const std::filesystem::path& scene_dir,
                     const BopScene& scene);

// Writes the dataset-wide files: camera and models info; for BOP also test_targets_bop19.json
// (SIXD has no test-target file, so `targets` is unused there).
void WriteDatasetFiles(const DatasetPaths& paths, const BopCamera& camera,
                       const std::map<int, ModelInfo>& models, const std::vector<TestTarget>& targets);

}  // namespace gtforge
