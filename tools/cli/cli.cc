#include "tools/cli/cli.h"

#include <exception>
#include <iostream>
#include <new>
#include <string>

#include "tools/bench/benches.h"

namespace gtforge {

namespace {

// An error is one line: a library's multi-line text (OpenCV's "OpenCV(4.6.0) /build/...: error:
// (-215:Assertion failed) ... in function ..." block) is joined with "; ".
std::string OneLine(const std::string& what) {
  std::string out;
  for (char c : what) {
    if (c == '\n' || c == '\r') {
      while (!out.empty() && out.back() == ' ') out.pop_back();
      const bool after_separator = out.size() >= 2 && out.compare(out.size() - 2, 2, "; ") == 0;
      if (!out.empty() && !after_separator) out += "; ";
    } else {
      out += c;
    }
  }
  while (!out.empty() && (out.back() == ' ' || out.back() == ';')) out.pop_back();
  return out;
}

}  // namespace

int RunCli(int argc, char** argv) {
  CLI::App app{"gtforge: forges ground truth for 3D vision (BOP datasets, fruxels, ScanNet, ArUco), validates it, evaluates\n"
               "predictions against it and turns it into training samples.\n"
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
  AddSampleCommand(app, exit_code);
  AddArucoCommand(app, exit_code);
  AddMergeCommand(app, exit_code);
  AddSlurmCommand(app, exit_code);
  AddValidateCommand(app, exit_code);
  AddDecodeCommand(app, exit_code);
  AddBenchCommand(app, exit_code);
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    return app.exit(e) == 0 ? 0 : 2;
  } catch (const UsageError& e) {
    std::cerr << "gtforge: usage error: " << OneLine(e.what()) << " (see --help)\n";
    return 2;
  } catch (const std::bad_alloc&) {
    std::cerr << "gtforge: error: out of memory\n";
    return 1;
  } catch (const std::exception& e) {
    std::cerr << "gtforge: error: " << OneLine(e.what()) << "\n";
    return 1;
  }
  return exit_code;
}

}  // namespace gtforge
