// validate, ScanNet exports: what validate_scannet.cc (the pass: scenes, --layout both) and
// validate_scannet_scene.cc (one scene's files) share. Internal to those files.
#pragma once

#include <Eigen/Core>
#include <filesystem>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include "tools/pipelines/validate_report.h"

namespace gtforge {

// File suffixes of a scene, longest first, so "x_unaligned_bbox.npy" is not read as scene "x_unaligned".
extern const std::vector<std::string> kScannetSuffixes;
extern const std::vector<std::string> kVotenetFiles, kMmdet3dFiles;
inline constexpr double kBoxTolerance = 1e-5;  // m: float32 centre/size rounding of coordinates of ~10 m

struct Layout {
  std::filesystem::path sub;       // "" or "votenet" / "mmdet3d"
  bool mmdet3d = false;
};

struct SceneFiles {
  std::optional<std::vector<float>> vert;
  std::optional<std::vector<uint32_t>> sem, ins;
  std::map<std::string, std::vector<double>> boxes;  // suffix -> M*7
  std::optional<Eigen::Matrix4d> align;
};

// Every check of one scene's files ({scene}_*.npy in root/layout.sub); returns what was readable
// and sound, for the --layout both cross-check.
SceneFiles CheckScannetScene(const std::filesystem::path& root, const Layout& layout, const std::string& scene,
                             FindingSink& sink);

}  // namespace gtforge
