// Keypoint files: gtforge's per-model keypoints JSON and clean-pvnet's fps.txt / corners.txt.
//
// keypoints.json (millimetres, like every BOP file; the unit is in each key name), one member
// per obj_id, written in obj_id order:
//   {"1": {"obj_id": 1, "k": 8, "source": "vertices" | "surface", "point_count": 5000,
//          "surface_samples": 0, "seed": 0, "fps_indices": [...K],
//          "fps_mm": [[x, y, z], ...K], "centre_mm": [x, y, z], "corners_mm": [[x, y, z], ...8],
//          "corner_order": "pvnet"}}
// "corner_order": "pvnet" is clean-pvnet's get_model_corners order (annotate/keypoints.h
// BoxCorners): corner i = 4*bx + 2*by + bz, max on the axes whose bit is set.
//
// fps.txt / corners.txt: what clean-pvnet's handle_custom_dataset.py reads with np.loadtxt and
// writes with np.savetxt(path, points): one point per line, "%.18e %.18e %.18e\n", in the model's
// own units, which are metres for its custom layout (model.ply in metres). fps.txt holds the K
// FPS points only (clean-pvnet appends the centre itself, from the model's bbox).
#pragma once

#include <Eigen/Core>
#include <filesystem>
#include <map>
#include <string>
#include <vector>

#include "libdata/keypoints.h"

namespace gtforge {

// Writes keypoints.json for `models` (obj_id -> keypoints in metres) atomically.
void WriteKeypointsJson(const std::filesystem::path& path, const std::map<int, ModelKeypoints>& models);
// Reads it back into metres; throws std::runtime_error naming the file and key on bad input.
std::map<int, ModelKeypoints> ReadKeypointsJson(const std::filesystem::path& path);

// np.savetxt's default text of an N x 3 array: "%.18e %.18e %.18e\n" per point, values * scale.
std::string PointsText(const std::vector<Eigen::Vector3f>& points, double scale = 1.0);
// Writes PointsText(points, scale) atomically (fps.txt, corners.txt).
void WritePointsText(const std::filesystem::path& path, const std::vector<Eigen::Vector3f>& points,
                     double scale = 1.0);

}  // namespace gtforge
