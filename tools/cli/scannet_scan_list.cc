#include "tools/cli/scannet_scan_list.h"

#include <set>
#include <stdexcept>

#include "formats/scannet_io.h"
#include "tools/pipelines/slurm_jobs.h"
#include "tools/pipelines/usage_error.h"

namespace gtforge {

namespace fs = std::filesystem;

void AddScannetScanOptions(CLI::App* cmd, ScannetScanArgs& args) {
  cmd->add_option("scans", args.scans, "scan folders (SCAN_DIR...)");
  auto* root = cmd->add_option("--scans-root", args.scans_root, "folder holding the scan folders (with --split)");
  auto* split = cmd->add_option("--split", args.split, "split file: one scene name per line (with --scans-root)");
  root->needs(split);
  split->needs(root);
}

std::vector<ScannetScanFolder> ResolveScannetScans(const std::string& command, const ScannetScanArgs& args) {
  if (args.scans.empty() == args.scans_root.empty())
    throw UsageError(command + ": give either SCAN_DIR... or --scans-root DIR --split FILE");
  std::vector<ScannetScanFolder> out;
  if (!args.scans_root.empty()) {
    for (const std::string& s : ReadScannetSplit(args.split)) out.push_back({s, fs::path(args.scans_root) / s});
    if (out.empty()) throw std::runtime_error(args.split + ": no scene names");
  } else {
    for (const std::string& s : args.scans) {
      fs::path p(s);
      if (p.filename().empty()) p = p.parent_path();
      out.push_back({p.filename().string(), p});
    }
  }
  std::set<std::string> seen;
  for (const ScannetScanFolder& s : out)
    if (!seen.insert(s.scene).second) throw std::runtime_error("scene " + s.scene + " is given twice");
  return out;
}

std::string ScannetScanArgsText(const ScannetScanArgs& args) {
  if (!args.scans_root.empty())
    return "--scans-root " + ShellQuoted(args.scans_root) + " --split " + ShellQuoted(args.split);
  std::string text;
  for (const std::string& s : args.scans) text += (text.empty() ? "" : " ") + ShellQuoted(s);
  return text;
}

void AddScannetShardOption(CLI::App* cmd, std::string& shard) {
  cmd->add_option("--shard", shard,
                  "I/N: only the scans at indices i mod N == I of the list (in its order), into "
                  "OUT/shards/shard-IIII-of-NNNN/; once all N are done, `gtforge merge OUT` makes them the files the "
                  "unsharded run writes, byte for byte (for a Slurm job array: --shard $SLURM_ARRAY_TASK_ID/N)");
}

}  // namespace gtforge
