// gtforge aruco label: a tracked board sequence + objects on the board -> a BOP scene with
// propagated poses, rendered masks and gt_info (annotate/board_labels.h).
#include <algorithm>
#include <cstdio>
#include <map>
#include <memory>

#include "libdata/parallel.h"
#include "tools/cli/aruco_commands.h"
#include "tools/cli/cli.h"
#include "tools/cli/progress_bar.h"
#include "tools/pipelines/aruco_capture.h"

namespace gtforge {

namespace fs = std::filesystem;

void AddArucoLabelCommand(CLI::App& aruco, int& exit_code) {
  auto* cmd = aruco.add_subcommand("label", "A tracked board sequence + objects on the board -> a BOP scene with poses and masks.");
  cmd->footer(
      "--objects JSON: {\"objects\": [{\"obj_id\": 1, \"model\": \"box.obj\", \"scale\": 1.0,\n"
      "                  \"board_R_m2b\": [9], \"board_t_m2b\": [3 mm]}, ...]}  (board_from_model), or per object\n"
      "  \"frame\": i, \"cam_R_m2c\": [9], \"cam_t_m2c\": [3 mm] (its pose in accepted frame i of the track result).\n"
      "  Model paths are relative to the objects file; scale converts model units to metres.\n"
      "Per accepted frame: cam_from_model = cam_from_board * board_from_model. Written as BOP (DESIGN.md §3.1):\n"
      "  OUT/camera.json, OUT/models/obj_*.ply (mm, re-centred at the bbox centre; poses refer to them),\n"
      "  OUT/models/models_info.json, OUT/SPLIT/SCENE/{rgb,depth,mask,mask_visib}/, scene_camera.json\n"
      "  (cam_K, cam_R_w2c/cam_t_w2c with the board as world), scene_gt.json, scene_gt_info.json, and\n"
      "  tracking.json (every frame's verdict; rejected frames are left out of the scene and listed there).\n"
      "im_id = the frame's index in the sequence. rgb is the captured file (undistorted and re-encoded as PNG when\n"
      "the camera has distortion). Masks are rendered by Embree from the poses; mask_visib: with --depth, pixels\n"
      "where the model is not behind the captured depth by more than --delta-mm (or the capture has no depth,\n"
      "bop_toolkit's bop19 rule); without depth, the pixels where the object is the first labelled surface.\n"
      "Example:\n"
      "  gtforge aruco label --track out/track.json --objects samples/aruco/objects.json -o out/labelled \\\n"
      "      --depth out/capture/depth\n"
      "Exit codes: 0 ok, 1 bad input (nothing is written), 2 usage error.");
  struct Args : ArucoLabelOptions {
    bool quiet = false;
  };
  auto a = std::make_shared<Args>();
  cmd->add_option("--track", a->track, "track result JSON (from `gtforge aruco track`)")->required();
  cmd->add_option("--objects", a->objects, "objects on the board (JSON, see below)")->required();
  cmd->add_option("-o,--output", a->output, "BOP dataset folder to write")->required();
  cmd->add_option("--depth", a->depth, "folder of captured uint16 depth PNGs named like the colour frames");
  cmd->add_option("--depth-scale", a->depth_scale, "mm per depth PNG unit (default 1)")->check(CLI::PositiveNumber);
  cmd->add_option("--delta-mm", a->delta_mm, "visibility tolerance against captured depth in mm (default 15)")
      ->check(CLI::NonNegativeNumber);
  cmd->add_option("--split", a->split, "BOP split folder (default train_real)");
  cmd->add_option("--scene-id", a->scene_id, "BOP scene id (default 0)")->check(CLI::NonNegativeNumber);
  cmd->add_option("-j,--threads", a->threads, "worker threads (default: all cores)")->check(CLI::PositiveNumber);
  cmd->add_flag("--overwrite", a->overwrite, "replace a dataset gtforge wrote in OUT");
  cmd->add_flag("-q,--quiet", a->quiet, "no progress");
  cmd->callback([a, &exit_code] {
    ProgressBar progress("aruco label", a->quiet);
    const ArucoLabelSummary result = RunArucoLabel(*a, progress);
    const TrackResult& track = result.track;
    std::printf("labelled %zu of %zu frames x %zu objects into %s (scene %d, split %s)\n", result.labelled_frames,
                track.frames.size(), result.objects, a->output.c_str(), a->scene_id, a->split.c_str());
    for (size_t i = 0; i < track.frames.size(); ++i) {
      const FrameTrack& t = track.frames[i];
      if (!t.accepted())
        std::printf("  left out frame %zu (%s): %s: %s\n", i, t.image.c_str(), TrackVerdictName(t.verdict), t.reason.c_str());
    }
    exit_code = 0;
  });
}

}  // namespace gtforge
