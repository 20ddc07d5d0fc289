// One object of one BOP scene -> clean-pvnet's custom layout (DESIGN.md §3.4; clean-pvnet
// tools/handle_custom_dataset.py reads it):
//   OUT/model.ply          ASCII PLY in metres (clean-pvnet's OpenGLRenderer reads the file in
//                          text mode, so binary PLY fails there), vertex element first
//   OUT/camera.txt         3x3 K, np.savetxt text ("%.18e" x 3 per row)
//   OUT/diameter.txt       metres, one "%.18e" line
//   OUT/rgb/{i}.jpg        a JPEG rgb is copied byte for byte, a PNG re-encoded (quality 95)
//   OUT/mask/{i}.png       8-bit 0/255, the object's mask_visib (non-zero = object)
//   OUT/pose/pose{i}.npy   3x4 float64 [R|t], cam_from_model, t in metres (NPY 1.0, '<f8')
//   OUT/fps.txt, OUT/corners.txt   FPS keypoints and bbox corners (formats/keypoints_io.h), when given
// i runs 0, 1, 2 ... over the scene's images in im_id order that are exported. An image is
// skipped (and counted) when the object is not annotated in it, or when it is not visible
// (px_count_visib = 0 in scene_gt_info.json, or, without gt_info, an empty mask_visib). An image
// where it is annotated several times is skipped by default (PVNet's custom layout holds one
// instance per image: a mask of one copy labels the other copies background); with
// most_visible_of_several the instance with the most visible pixels is exported instead (ties:
// the lowest gt_id) and the image counted in picked_several. All exported images share one K.
// Nothing partial: everything is checked first, files go to a staged folder that replaces OUT
// at the end (StagedFolder: --overwrite replaces only an export gtforge wrote).
#pragma once

#include <Eigen/Core>
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include "libdata/mesh.h"
#include "libdata/rigid3.h"

namespace gtforge {

struct PvnetExportOptions {
  std::filesystem::path dataset;  // BOP dataset root
  std::string split = "train_pbr";
  int scene_id = 0;
  int obj_id = 0;
  std::filesystem::path output;
  bool overwrite = false;  // replace an export gtforge wrote
  bool most_visible_of_several = false;  // several instances: export the most visible, not skip
  int jpeg_quality = 95;
  int threads = 1;
  int keypoints = 8;  // FPS keypoints in fps.txt (RunPvnetExport)
};

struct PvnetFrame {
  int im_id = 0, gt_id = 0;
  Rigid3 cam_from_model;  // metres
  std::filesystem::path rgb, mask_visib;
};

struct PvnetExportPlan {
  std::filesystem::path scene_dir, model_path;
  Eigen::Matrix3d K = Eigen::Matrix3d::Identity();
  std::vector<PvnetFrame> frames;         // exported, in order: frame i -> files {i}
  std::optional<double> diameter;         // metres, from models_info.json when it lists obj_id
  int images = 0;                         // images in the scene
  int skipped_absent = 0, skipped_several = 0, skipped_invisible = 0;
  int picked_several = 0;                 // images with several instances, most visible exported
};

// Reads and checks everything the export needs; throws std::runtime_error naming the file or
// the id (missing split/scene, obj_id not in the scene, missing model/rgb/mask, K differing).
PvnetExportPlan PlanPvnetExport(const PvnetExportOptions& options);

// Writes the layout for `plan`: `model` in metres (written as model.ply), `diameter` in metres;
// fps/corners (metres) written when non-empty.
void WritePvnetExport(const PvnetExportOptions& options, const PvnetExportPlan& plan, const TriangleMesh& model,
                      double diameter, const std::vector<Eigen::Vector3f>& fps,
                      const std::vector<Eigen::Vector3f>& corners);

struct PvnetExportSummary {
  PvnetExportPlan plan;
  double diameter = 0;  // metres
};

// The whole export: PlanPvnetExport, the model (BOP mm -> metres), its diameter (models_info.json
// or computed), options.keypoints FPS keypoints on its vertices (what clean-pvnet samples from
// model.ply), WritePvnetExport.
PvnetExportSummary RunPvnetExport(const PvnetExportOptions& options);

// The NPY 1.0 bytes of the 3x4 float64 C-order array [R|t] (formats/npy.h EncodeNpy).
std::string PoseNpyBytes(const Rigid3& cam_from_model);

}  // namespace gtforge
