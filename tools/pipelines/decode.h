// `gtforge decode`: per-pixel keypoint maps -> keypoints (distance or vector voting) -> pose (PnP,
// then point-to-plane ICP with depth) -> a BOP19 results CSV that `gtforge eval pose` reads, and
// per-instance diagnostics (issue 17, docs/decode.md).
//
// The maps come from a network's output saved as npy (`maps_dir`, one file per instance, see
// decode_inputs.h) or, with `from_gt`, from the ground truth through the seeded noise model of
// libdata/keypoint_targets.h (MapNoise), over mask_visib. The model keypoints are the N = K + 1
// of `gtforge keypoints` (K FPS points, then the centre), from `keypoints_path`, else
// DATASET/models/keypoints.json, else computed now (k = 8, PVNet's defaults).
#pragma once

#include <filesystem>
#include <map>
#include <string>
#include <vector>

#include "libdata/icp.h"
#include "libdata/keypoint_targets.h"
#include "libdata/keypoint_voting.h"
#include "libdata/rigid3.h"
#include "tools/pipelines/progress.h"

namespace gtforge {

struct DecodeOptions {
  std::filesystem::path dataset, maps_dir, output, show_dir, keypoints_path;
  std::string split = "train_pbr";
  std::string decoder = "distance";  // distance | vector
  std::string pnp = "epnp";          // epnp | sqpnp
  bool from_gt = false;
  MapNoise noise;                    // from_gt only; noise.seed is mixed with scene, image, gt ids
  bool icp = true;                   // refine with depth when the frame has depth
  bool weighted_pnp = true;          // weight keypoints by their voting covariance
  VotingOptions voting;
  IcpOptions icp_options;
  double icp_start_fraction = 0.3;   // ICP's first pair threshold: at least this times the diameter
  int min_pixels = 30;               // instances with fewer mask pixels are skipped (counted)
  int threads = 1;
  bool overwrite = false;
};

// One decoded (or skipped) instance; errors are against the dataset's GT.
struct DecodedInstance {
  int scene_id = 0, im_id = 0, gt_id = 0, obj_id = 0;
  std::string skipped;          // empty: decoded; else why not ("empty mask", "NaN in the maps", ...)
  int mask_pixels = 0;
  double visib_fract = -1;      // from scene_gt_info.json, -1 when absent
  double keypoint_error_px = -1;      // mean over keypoints of |voted - GT projection|
  double keypoint_error_max_px = -1;
  double confidence = 0;        // mean keypoint confidence: the CSV score
  double mean_inliers = 0;
  double pnp_rms_px = -1;
  int icp_pairs = 0;
  double icp_rms_before_mm = -1, icp_rms_after_mm = -1;
  double te_pnp_mm = -1, te_mm = -1;  // translation error before ICP and of the result
  double add_pnp = -1, add = -1;      // ADD (m) of the PnP pose and of the result
  double diameter = 0;                // m, models_info.json
  double seconds = 0;                 // voting + PnP + ICP
  Rigid3 pnp_pose, pose;              // cam_from_model
  std::vector<Eigen::Vector2d> keypoints_2d, gt_keypoints_2d;
  std::vector<Eigen::Matrix2d> covariances;
};

struct DecodeSummary {
  std::filesystem::path results, diagnostics, show;
  std::vector<DecodedInstance> instances;   // in (scene, image, gt_id) order
  std::map<std::string, int> skipped;       // reason -> count
  int decoded = 0;
};

// Validates the options (UsageError for bad combinations), reads the dataset, decodes every
// instance on `threads` threads (results independent of the count), writes OUTPUT (results CSV)
// and OUTPUT's stem + "_diagnostics.csv" beside it, and PNG overlays in show_dir when set.
// Throws std::runtime_error naming the file on bad input (maps of the wrong shape or dtype, a
// missing model); NaN maps, empty masks and objects without keypoints are counted skips.
DecodeSummary RunDecode(const DecodeOptions& options, ProgressReporter& progress);

// The diagnostics CSV text (header + one row per instance).
std::string DecodeDiagnosticsCsv(const std::vector<DecodedInstance>& instances);

}  // namespace gtforge
