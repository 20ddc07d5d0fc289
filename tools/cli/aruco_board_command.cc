// gtforge aruco board: a printable GridBoard PNG at an exact scale, and its board spec JSON.
#include <cmath>
#include <cstdio>
#include <memory>

#include "annotate/aruco.h"
#include "formats/aruco_io.h"
#include "formats/image_io.h"
#include "formats/output_folder.h"
#include "tools/cli/aruco_commands.h"
#include "tools/cli/cli.h"

namespace gtforge {

namespace fs = std::filesystem;

void AddArucoCommand(CLI::App& app, int& exit_code) {
  auto* aruco = app.add_subcommand("aruco", "ArUco-board capture labelling: print a board, calibrate and track a camera, label poses.");
  aruco->require_subcommand(1);
  AddArucoBoardCommand(*aruco, exit_code);
  AddArucoTrackCommand(*aruco, exit_code);
  AddArucoLabelCommand(*aruco, exit_code);
  AddArucoSimulateCommand(*aruco, exit_code);
  AddArucoCalibrateCommand(*aruco, exit_code);
}

void AddArucoBoardCommand(CLI::App& aruco, int& exit_code) {
  auto* cmd = aruco.add_subcommand("board", "A printable ArUco grid board (PNG at a given DPI) and its board spec JSON.");
  cmd->footer(
      "The board is OpenCV 4.6 contrib's GridBoard: markers X x Y, ids first_id.. row by row from the top left.\n"
      "Its frame (used by every `aruco` command): origin at the top-left corner of the top-left marker, x to the\n"
      "right, y down the page, z into the board; an object resting on the board has z < 0.\n"
      "Print the PNG at 100% scale (no 'fit to page'); the command prints the size it must measure on paper.\n"
      "Lengths are rounded to whole pixels at the DPI; the spec JSON keeps the nominal lengths, so choose a DPI\n"
      "at which the marker length is (nearly) a whole number of pixels. The board spec records the print details.\n"
      "Example:\n"
      "  gtforge aruco board -o out/board.png --markers 5x7 --marker-length-mm 40 --separation-mm 10 --dpi 300\n"
      "Exit codes: 0 ok, 1 bad input (nothing is written), 2 usage error.");
  struct Args {
    std::string output, spec, dictionary = "DICT_4X4_50", markers = "5x7";
    double marker_mm = 40, separation_mm = 10, dpi = 300, margin_mm = 10;
    int first_id = 0;
    bool overwrite = false;
  };
  auto a = std::make_shared<Args>();
  cmd->add_option("-o,--output", a->output, "board image (.png)")->required();
  cmd->add_option("--spec", a->spec, "board spec JSON to write (default: the image path with .json)");
  cmd->add_option("--dictionary", a->dictionary, "OpenCV predefined dictionary (DICT_4X4_50 ... DICT_APRILTAG_36h11)");
  cmd->add_option("--markers", a->markers, "markers per row x per column, e.g. 5x7");
  cmd->add_option("--marker-length-mm", a->marker_mm, "marker side in mm, black border included")->check(CLI::PositiveNumber);
  cmd->add_option("--separation-mm", a->separation_mm, "gap between markers in mm")->check(CLI::NonNegativeNumber);
  cmd->add_option("--first-id", a->first_id, "id of the top-left marker")->check(CLI::NonNegativeNumber);
  cmd->add_option("--dpi", a->dpi, "print resolution (dots per inch)")->check(CLI::PositiveNumber);
  cmd->add_option("--margin-mm", a->margin_mm, "white margin around the grid in mm")->check(CLI::NonNegativeNumber);
  cmd->add_flag("--overwrite", a->overwrite, "replace board files gtforge wrote");
  cmd->callback([a, &exit_code] {
    ArucoBoardSpec board;
    board.dictionary = a->dictionary;
    if (std::sscanf(a->markers.c_str(), "%dx%d", &board.markers_x, &board.markers_y) != 2)
      throw UsageError("--markers: expected X x Y like 5x7, got " + a->markers);
    board.marker_length = a->marker_mm / 1000;
    board.marker_separation = a->separation_mm / 1000;
    board.first_id = a->first_id;
    CheckBoard(board);
    const fs::path image_path = a->output;
    if (image_path.extension() != ".png") throw UsageError(a->output + ": the board image must be a .png");
    const fs::path spec_path = a->spec.empty() ? fs::path(image_path).replace_extension(".json") : fs::path(a->spec);
    if (image_path.lexically_normal() == spec_path.lexically_normal())
      throw UsageError("--spec: must differ from the board image " + a->output);
    StagedFile image_out(image_path, a->overwrite), spec_out(spec_path, a->overwrite);
    const double px_per_metre = a->dpi / 0.0254;
    const int margin_px = static_cast<int>(std::lround(a->margin_mm / 1000 * px_per_metre));
    const Image8 image = DrawBoard(board, px_per_metre, margin_px);
    WritePng(image_out.path(), image, 9);
    WriteBoardSpec(spec_out.path(), board, BoardPrintInfo{image_path.filename().string(), a->dpi, margin_px, image.width,
                                                    image.height});
    image_out.Commit();
    spec_out.Commit();
    const double marker_px = board.marker_length * px_per_metre;
    std::printf("wrote %s (%d x %d px = %.1f x %.1f mm at %g DPI) and %s\n", image_path.string().c_str(), image.width,
                image.height, image.width / a->dpi * 25.4, image.height / a->dpi * 25.4, a->dpi,
                spec_path.string().c_str());
    std::printf("board %s %dx%d, ids %d..%d; marker %.2f mm = %.2f px", board.dictionary.c_str(), board.markers_x,
                board.markers_y, board.first_id, board.first_id + board.MarkerCount() - 1, a->marker_mm, marker_px);
    if (std::abs(marker_px - std::round(marker_px)) > 0.05)
      std::printf(" (not a whole number of pixels: printed markers are off by up to %.3f mm)",
                  0.5 / px_per_metre * 1000);
    std::printf("\nprint at 100%% scale and check one marker side measures %.1f mm\n", a->marker_mm);
    exit_code = 0;
  });
}

}  // namespace gtforge
