// `gtforge keypoints`: PVNet FPS keypoints (annotate/keypoints.h), the centre and the bbox corners
// of a mesh, or of every models/obj_*.ply of a BOP dataset, written as keypoints.json (mm) and
// clean-pvnet's fps.txt / corners.txt (metres). Every model is computed before anything is
// published; in a dataset the files become parts of it (StagedParts).
#pragma once

#include <filesystem>
#include <map>
#include <string>

#include "annotate/keypoints.h"

namespace gtforge {

struct KeypointsExportOptions {
  std::string input, output, source = "auto", units;
  int k = 8, surface_samples = 10000, obj_id = 1, threads = 1;
  unsigned long long seed = 0;
  bool overwrite = false;
};

struct KeypointsExportSummary {
  std::filesystem::path output;                 // the folder written
  std::map<int, std::filesystem::path> models;  // obj_id -> mesh file
  std::map<int, ModelKeypoints> keypoints;      // obj_id -> its keypoints
};

// Throws naming the file on bad input (a mesh that does not load, fewer points than K).
KeypointsExportSummary RunKeypointsExport(const KeypointsExportOptions& options);

}  // namespace gtforge
