// gtforge aruco simulate: a synthetic ArUco-board capture with known ground truth
// (annotate/board_capture_sim.h), to try `aruco track` / `aruco label` or to check them.
#include <cmath>
#include <cstdio>
#include <memory>

#include "annotate/aruco.h"
#include "annotate/board_capture_sim.h"
#include "formats/aruco_io.h"
#include "formats/bop_io.h"
#include "formats/dataset_paths.h"
#include "formats/image_io.h"
#include "formats/output_folder.h"
#include "libdata/parallel.h"
#include "tools/aruco_commands.h"
#include "tools/board_objects.h"
#include "tools/cli.h"
#include "tools/progress.h"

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
  struct Args {
    std::string board, objects, output;
    BoardCaptureOptions sim;
    std::vector<int> occluded;
    double fx = 615;
    bool overwrite = false, quiet = false;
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
    BoardCaptureOptions o = a->sim;
    o.board = ReadBoardSpec(a->board);
    CheckBoard(o.board);
    o.occluded_frames = a->occluded;
    for (int f : o.occluded_frames)
      if (f < 0 || f >= o.frames)
        throw std::runtime_error("--occluded: frame " + std::to_string(f) + " is not in 0.." + std::to_string(o.frames - 1));
    if (o.min_distance > o.max_distance) throw std::runtime_error("--min-distance is larger than --max-distance");
    o.camera.fx = o.camera.fy = a->fx;
    o.camera.cx = (o.camera.width - 1) / 2.0;
    o.camera.cy = (o.camera.height - 1) / 2.0;
    for (const BoardObjectSpec& s : ReadBoardObjects(a->objects))
      if (!s.board_from_model)
        throw std::runtime_error(a->objects + ": obj_id " + std::to_string(s.obj_id) +
                                 ": simulate needs its pose on the board (board_R_m2b, board_t_m2b)");
    const BoardObjects objects = LoadBoardObjects(a->objects, nullptr);
    std::vector<BoardCaptureObject> sim_objects;
    for (size_t i = 0; i < objects.meshes.size(); ++i) sim_objects.push_back({objects.meshes[i], objects.board_from_model[i]});
    const BoardCaptureSimulator simulator(o, std::move(sim_objects));

    StagedFolder out(a->output, {a->overwrite});
    TrackResult truth;
    truth.board = o.board;
    truth.camera.pinhole = o.camera;
    truth.source = {"folder", fs::absolute(a->output).lexically_normal() / "rgb"};
    truth.options = "ground truth of gtforge aruco simulate";
    Progress progress("simulate", o.frames, a->quiet);
    for (int i = 0; i < o.frames; ++i) {
      const BoardCaptureFrame f = simulator.Render(i);
      const std::string name = PadId(i, 6) + ".png";
      WritePng(out.path() / "rgb" / name, f.rgb, 1);
      WritePng16(out.path() / "depth" / name, QuantizeDepth(f.depth, 1.0), 1);
      FrameTrack t;
      t.image = name;
      t.verdict = TrackVerdict::kAccepted;
      t.cam_from_board = f.cam_from_board;
      t.reason = f.occluded ? "occluded (the board is mostly hidden)" : "";
      truth.frames.push_back(t);
      progress.Advance();
    }
    progress.Finish();
    WriteBopCamera(out.path() / "camera.json", BopCamera{o.camera, 1.0});
    WriteTrackResult(out.path() / "truth.json", truth);
    out.Commit();
    std::printf("wrote %d frames (%dx%d) of a simulated board capture to %s\n", o.frames, o.camera.width,
                o.camera.height, a->output.c_str());
    exit_code = 0;
  });
}

}  // namespace gtforge
