#include "tools/cli.h"

#include <exception>
#include <iostream>

namespace gtforge {

int RunCli(int argc, char** argv) {
  CLI::App app{"gtforge: forges ground truth for 3D vision (BOP datasets, fruxels, ScanNet, ArUco).\n"
               "Run `gtforge <command> --help` for a command's options."};
  app.require_subcommand(1);
  app.set_version_flag("--version", "gtforge 0.1.0");
  int exit_code = 0;
  AddRenderCommand(app, exit_code);
  AddScannetCommand(app, exit_code);
  AddFruxelCommand(app, exit_code);
  AddBenchCommand(app, exit_code);
  AddScannetBench(app, exit_code);  // after AddBenchCommand: it adds `bench scannet`
  AddEvalCommand(app, exit_code);  // after AddBenchCommand: it adds `bench eval-det`
  AddKeypointsCommand(app, exit_code);  // after AddBenchCommand: it adds `bench keypoints`
  AddExportCommand(app, exit_code);
  AddBoxesCommand(app, exit_code);  // after AddBenchCommand: it adds `bench boxes`
  AddArucoCommand(app, exit_code);
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    return app.exit(e) == 0 ? 0 : 2;
  } catch (const std::exception& e) {
    std::cerr << "gtforge: error: " << e.what() << "\n";
    return 1;
  }
  return exit_code;
}

}  // namespace gtforge
