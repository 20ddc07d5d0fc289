// validate, fruxel volumes: what validate_fruxel.cc (the pass, scene_fruxel.json, ids),
// validate_fruxel_volume.cc (one volume against the masks and depth) and validate_fruxel_zgan.cc
// (the Z-GAN layout) share. Internal to those files.
#pragma once

#include <filesystem>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include "formats/npy.h"
#include "libdata/bop.h"
#include "libdata/fruxel_grid.h"
#include "tools/pipelines/validate_kinds.h"

namespace gtforge {

struct FruxelScene {
  std::filesystem::path dir;
  std::string rel;
  FruxelGrid grid;            // camera K per frame set in the job
  std::string labels = "occupancy", dtype = "|u1";
  std::map<int, FrameCamera> cameras;
  std::map<int, std::vector<GtPose>> gt;
  int image_width = 0, image_height = 0;
};

struct VolumeJob {
  size_t scene = 0;
  int im_id = 0;
  std::filesystem::path file;
};

// The labels of a 3-D '|u1' / '<u2' array of `shape` and `dtype` (empty: either), or a
// dtype_shape finding and nullopt.
std::optional<std::vector<uint16_t>> FruxelLabelsOf(const NpyArray& a, const std::string& file,
                                                    const std::vector<size_t>& shape, const std::string& dtype,
                                                    FindingSink& sink);

// Checks one volume (dtype and shape, values, silhouette, front depth); returns how many columns
// disagree (0 = clean). With `map`, draws the columns for report.html.
long long CheckFruxelVolume(const FruxelScene& s, const VolumeJob& job, FindingSink& sink, Image8* map);
// The report's figure of a volume: its column map beside the stored RGB.
ReportFigure FruxelVolumeFigure(const FruxelScene& s, const VolumeJob& job, Image8 map);

// Z-GAN: FruxelModels/<name>.npy (|u1 0/1, (H, W, D), one shape) beside ColorImages/<name>.<png|jpg>.
void CheckZganLayout(const std::filesystem::path& root, const ValidateOptions& o, ValidationReport& report,
                     ProgressReporter& progress);

}  // namespace gtforge
