#include "tools/cli/cli.h"

#include <exception>
#include <iostream>

#include "tools/bench/benches.h"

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
  AddEvalCommand(app, exit_code);
  AddKeypointsCommand(app, exit_code);
  AddExportCommand(app, exit_code);
  AddBoxesCommand(app, exit_code);
  AddArucoCommand(app, exit_code);
  AddBenchCommand(app, exit_code);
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
