// gtforge aruco simulate: a synthetic ArUco-board capture with known ground truth
// (annotate/board_capture_sim.h), to try `aruco track` / `aruco label` or to check them.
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

void AddArucoSimulateCommand(CLI::App& aruco, int& exit_code) {
  auto* cmd = aruco.add_subcommand("simulate", "A synthetic board capture with known poses (for trying and checking track + label).");
  cmd->footer(
      "Renders the board (its printed image as a texture, 2500 px/m) with the objects resting on it, from a camera\n"
      "orbiting the board centre (distance and elevation swept through their ranges, seeded jitter), then adds\n"
      "Gaussian blur and sensor noise. --occluded lists frames where four dark cards near the lens hide all but\n"
      "a central window a quarter of the image wide and high (the board is mostly hidden: tracking must reject them).\n"
      "Objects need board_R_m2b / board_t_m2b (see `gtforge aruco label --help`).\n"
      "Writes OUT/rgb/000000.png..., OUT/depth/000000.png (uint16, mm), OUT/camera.json (BOP, depth_scale 1) and\n"
      "OUT/truth.json: the true cam_from_board of every frame in the track-result format, so\n"
      "`aruco label --track OUT/truth.json` gives the ground-truth dataset to compare a labelled one with.\n"
      "Example:\n"
      "  gtforge aruco simulate --board samples/aruco/board.json --objects samples/aruco/objects.json -o out/capture\n"
      "Exit codes: 0 ok, 1 bad input (nothing is written), 2 usage error.");
  struct Args : ArucoSimulateOptions {
    bool quiet = false;
  };
  auto a = std::make_shared<Args>();
  a->sim.threads = DefaultThreadCount();
  cmd->add_option("--board", a->board, "board spec JSON")->required();
  cmd->add_option("--objects", a->objects, "objects on the board (JSON with board_R_m2b / board_t_m2b)")->required();
  cmd->add_option("-o,--output", a->output, "capture folder to write")->required();
  cmd->add_option("--frames", a->sim.frames, "frames in the orbit (default 36)")->check(CLI::PositiveNumber);
  cmd->add_option("--occluded", a->occluded, "frames with the board mostly hidden, e.g. --occluded 5 17")->delimiter(',');
  cmd->add_option("--min-distance", a->sim.min_distance, "closest camera distance to the board centre in m (0.4)")
      ->check(CLI::PositiveNumber);
  cmd->add_option("--max-distance", a->sim.max_distance, "farthest camera distance in m (0.8)")->check(CLI::PositiveNumber);
  cmd->add_option("--width", a->sim.camera.width, "image width (640)")->check(CLI::PositiveNumber);
  cmd->add_option("--height", a->sim.camera.height, "image height (480)")->check(CLI::PositiveNumber);
  cmd->add_option("--focal", a->fx, "focal length in px (615)")->check(CLI::PositiveNumber);
  cmd->add_option("--blur", a->sim.blur_sigma_px, "Gaussian blur sigma in px (0.6)")->check(CLI::NonNegativeNumber);
  cmd->add_option("--noise", a->sim.noise_sigma, "sensor noise sigma in grey levels (2)")->check(CLI::NonNegativeNumber);
  cmd->add_option("--seed", a->sim.seed, "seed of jitter and noise (0)");
  cmd->add_option("-j,--threads", a->sim.threads, "worker threads (default: all cores)")->check(CLI::PositiveNumber);
  cmd->add_flag("--overwrite", a->overwrite, "replace a capture gtforge wrote in OUT");
  cmd->add_flag("-q,--quiet", a->quiet, "no progress");
  cmd->callback([a, &exit_code] {
    ProgressBar progress("aruco simulate", a->quiet);
    const BoardCaptureOptions result = RunArucoSimulate(*a, progress);
    std::printf("wrote %d frames (%dx%d) of a simulated board capture to %s\n", result.frames, result.camera.width,
                result.camera.height, a->output.c_str());
    exit_code = 0;
  });
}

}  // namespace gtforge
