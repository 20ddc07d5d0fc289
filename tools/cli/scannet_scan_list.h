// The scan arguments shared by the `gtforge scannet ...` commands: SCAN_DIR... or
// --scans-root DIR --split FILE, resolved to (scene, folder) pairs.
#pragma once

#include <CLI/CLI.hpp>
#include <filesystem>
#include <string>
#include <vector>

#include "formats/scannet_io.h"

namespace gtforge {

struct ScannetScanArgs {
  std::vector<std::string> scans;  // SCAN_DIR...
  std::string scans_root, split;   // --scans-root, --split
};

// Adds SCAN_DIR..., --scans-root and --split (each needing the other) to `cmd`.
void AddScannetScanOptions(CLI::App* cmd, ScannetScanArgs& args);

// The scans to process. Throws CLI::ValidationError naming `command` unless exactly one of
// SCAN_DIR... and --scans-root/--split is given; std::runtime_error for a split file without
// names or a scene given twice.
std::vector<ScannetScanFolder> ResolveScannetScans(const std::string& command, const ScannetScanArgs& args);

// The scan arguments as one would type them again (shell-quoted), for a shard's re-run command.
std::string ScannetScanArgsText(const ScannetScanArgs& args);

// Adds --shard I/N: this task takes the scans at indices i mod N == I of the list given, writing
// OUT/shards/shard-IIII-of-NNNN/ for `gtforge merge OUT`.
void AddScannetShardOption(CLI::App* cmd, std::string& shard);

}  // namespace gtforge
