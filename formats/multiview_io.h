// Readers for ScanNet-style multi-view scenes, the input of ImVoxelNet-style training
// (DESIGN.md §3.3, §4.7). Two image layouts, told apart per scene folder:
//   - `gtforge scannet images` output: {scene}/index.json (intrinsic_color, axis_align_matrix,
//     colour size and per image its file and camera_to_world), beside the JPEGs;
//   - mmdet3d's posed_images (extract_posed_images.py): {scene}/intrinsic.txt and per frame
//     {i:05d}.txt (camera_to_world, 4x4 text) + {i:05d}.jpg; frames whose pose is not finite are
//     skipped, as mmdet3d's info builder does. No axis alignment is stored there: it comes from
//     the boxes folder's {scene}_axis_align_matrix.npy (a `scannet export --layout mmdet3d`).
// Boxes (optional): a `scannet export` folder (also what `render --layout scannet` + export give):
// {scene}_aligned_bbox.npy (mmdet3d) or {scene}_bbox.npy (VoteNet), (M, 7) = aligned cx cy cz dx
// dy dz + nyu40 id, looked up in the folder itself or its mmdet3d/ or votenet/ subfolder. Labels
// become the 18-class index (ImVoxelNet's gt_labels_3d); a box of another nyu40 id is an error.
#pragma once

#include <Eigen/Core>
#include <array>
#include <filesystem>
#include <string>
#include <vector>

#include "libdata/image.h"

namespace gtforge {

struct MultiViewScene {
  std::string name;
  std::filesystem::path folder;
  std::string layout;                        // "gtforge scannet images" or "mmdet3d posed_images"
  std::vector<std::filesystem::path> images;  // absolute paths, in frame order
  std::vector<Eigen::Matrix4d> camera_to_world;
  Eigen::Matrix4d intrinsic = Eigen::Matrix4d::Identity();   // colour, K in the top-left 3x3
  Eigen::Matrix4d axis_align = Eigen::Matrix4d::Identity();  // p_aligned = A p_scan
  int width = 0, height = 0;  // colour size from index.json; 0 when unknown (posed_images)
  bool has_boxes = false;
  std::vector<std::array<float, 6>> boxes;  // gt_boxes_upright_depth: cx cy cz dx dy dz, aligned
  std::vector<int> labels;                  // class index 0..17
};

struct MultiViewDatasetOptions {
  std::filesystem::path images;  // the folder holding one folder per scene
  std::filesystem::path boxes;   // optional `scannet export` folder
  std::vector<std::string> scenes;  // empty: every scene folder, sorted by name
};

// Throws std::runtime_error naming the file and what is wrong (and what to run when the posed
// images or the axis alignment are missing). A scene without images is an error.
std::vector<MultiViewScene> ReadMultiViewDataset(const MultiViewDatasetOptions& options);
MultiViewScene ReadMultiViewScene(const std::filesystem::path& folder, const std::filesystem::path& boxes);

// A 4x4 matrix as text (16 numbers, whitespace separated, row-major): intrinsic.txt, poses.
Eigen::Matrix4d ReadMatrix4Text(const std::filesystem::path& path);

// ImVoxelNet's image pipeline without normalisation: mmcv imrescale to fit `fit_width` x
// `fit_height` keeping the aspect ratio (scale = min(fit_w / w, fit_h / h) for landscape images,
// size int(w * scale + 0.5) x int(h * scale + 0.5), bilinear), then zero padding at the right and
// bottom to pad_width x pad_height (mmdet Pad). RGB, 8 bit. `resized_*` get the size before padding
// (img_shape), `ori_*` the file's size (ori_shape).
// mmcv.rescale_size: the size of a w x h image fitted into fit_width x fit_height as above.
std::array<int, 2> ImrescaleSize(int width, int height, int fit_width, int fit_height);

struct ResizedImage {
  Image8 image;
  int ori_width = 0, ori_height = 0, resized_width = 0, resized_height = 0;
};
ResizedImage ReadResizedImage(const std::filesystem::path& path, int fit_width, int fit_height, int pad_width,
                              int pad_height);

}  // namespace gtforge
