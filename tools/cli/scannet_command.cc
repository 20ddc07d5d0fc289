// gtforge scannet export: options and summary of tools/pipelines/scannet_export.h.
#include <cstdio>
#include <map>
#include <memory>

#include "libdata/parallel.h"
#include "tools/cli/cli.h"
#include "tools/cli/progress_bar.h"
#include "tools/cli/scannet_scan_list.h"
#include "tools/pipelines/scannet_export.h"
#include "tools/pipelines/scannet_labels.h"
#include "tools/pipelines/slurm_jobs.h"

namespace gtforge {
namespace fs = std::filesystem;

void AddScannetCommand(CLI::App& app, int& exit_code) {
  auto* scannet = app.add_subcommand("scannet", "ScanNet V2 raw scans -> training layouts.");
  scannet->require_subcommand(1);
  auto* cmd = scannet->add_subcommand(
      "export", "Scan folders (or all scans of a split) -> VoteNet / mmdet3d npy files: points, labels, boxes.");
  cmd->footer(
      "Each SCAN_DIR is a raw ScanNet scan folder named after its scene (sceneXXXX_YY) holding\n"
      "{scene}_vh_clean_2.ply, {scene}_vh_clean_2.0.010000.segs.json, {scene}.aggregation.json, {scene}.txt.\n"
      "Layouts (exactly the files of VoteNet's / mmdet3d's batch_load_scannet_data.py):\n"
      "  votenet: {scene}_vert.npy (N,6 <f4 xyzrgb, axis-aligned), _sem_label.npy (N <u4 nyu40 id),\n"
      "           _ins_label.npy (N <u4 objectId+1, 0 unannotated), _bbox.npy (M,7 <f8 cx cy cz dx dy dz nyu40id,\n"
      "           aligned)\n"
      "  mmdet3d: {scene}_vert.npy (N,6 <f4, NOT aligned), _sem_label.npy, _ins_label.npy,\n"
      "           _unaligned_bbox.npy (M,7 <f8), _aligned_bbox.npy (M,7 <f8), _axis_align_matrix.npy (4,4 <f8)\n"
      "  both:    OUT/votenet/... and OUT/mmdet3d/...\n"
      "Boxes are kept for the 18 detection classes only; the others are counted in the summary with the reason.\n"
      "--max-points N keeps a seeded random subset of N vertices (without replacement, drawn from (seed, scene)),\n"
      "the references' unseeded np.random.choice made reproducible; boxes always use all vertices.\n"
      "A scan without axisAlignment in its meta file (ScanNet's test scans) uses the identity, with a note.\n"
      "Example:\n"
      "  gtforge scannet export samples/scannet/scene0000_00 -o out/scannet --layout both\n"
      "  gtforge scannet export --scans-root /data/scannet/scans --split scannetv2_val.txt -o out/val\n"
      "  gtforge scannet export --scans-root /data/scannet/scans --split scannetv2_train.txt -o out/train --shard 3/8\n"
      "  gtforge merge out/train     # after shards 0..7\n"
      "Exit codes: 0 ok, 1 bad input (nothing is written), 2 usage error.");
  struct Args {
    ScannetScanArgs scans;
    std::string output, layout = "votenet", labels, shard;
    long long max_points = 0;
    uint64_t seed = 0;
    int threads = DefaultThreadCount();
    bool overwrite = false, quiet = false;
  };
  auto args = std::make_shared<Args>();
  AddScannetScanOptions(cmd, args->scans);
  cmd->add_option("-o,--output", args->output, "output folder")->required();
  cmd->add_option("--layout", args->layout, "votenet (default), mmdet3d or both")
      ->check(CLI::IsMember({"votenet", "mmdet3d", "both"}));
  cmd->add_option("--labels", args->labels,
                  "scannetv2-labels.combined.tsv (default: the repository's samples/scannet copy)");
  cmd->add_option("--max-points", args->max_points, "keep at most N vertices per scan (0 = all)")
      ->check(CLI::NonNegativeNumber);
  cmd->add_option("--seed", args->seed, "seed of the --max-points subset");
  cmd->add_option("-j,--threads", args->threads, "worker threads (default: all cores)")->check(CLI::PositiveNumber);
  cmd->add_flag("--overwrite", args->overwrite, "replace output files gtforge wrote");
  AddScannetShardOption(cmd, args->shard);
  cmd->add_flag("-q,--quiet", args->quiet, "no progress");
  cmd->callback([args, &exit_code] {
    const Args& a = *args;
    ScannetExportOptions o;
    if (!a.shard.empty()) {
      o.shard = ParseShard(a.shard);
      o.rerun_command = "gtforge scannet export " + ScannetScanArgsText(a.scans) + " --layout " + a.layout;
      if (!a.labels.empty()) o.rerun_command += " --labels " + ShellQuoted(a.labels);
      if (a.max_points > 0)
        o.rerun_command += " --max-points " + std::to_string(a.max_points) + " --seed " + std::to_string(a.seed);
    }
    o.scans = ResolveScannetScans("scannet export", a.scans);
    o.output = a.output;
    o.layout = a.layout == "both" ? ScannetExportLayout::kBoth
               : a.layout == "mmdet3d" ? ScannetExportLayout::kMmdet3d : ScannetExportLayout::kVotenet;
    o.labels_tsv = a.labels.empty() ? DefaultScannetLabelsTsv() : fs::path(a.labels);
    o.max_points = static_cast<size_t>(a.max_points);
    o.seed = a.seed;
    o.threads = a.threads;
    o.overwrite = a.overwrite;
    ProgressBar progress("scannet export", a.quiet);
    const std::vector<ScannetExportScan> results = RunScannetExport(o, progress);

    size_t vertices = 0, written = 0, boxes = 0;
    std::map<std::string, std::map<std::string, int>> skipped;  // reason -> "label (nyu40 id)" -> count
    size_t skipped_total = 0;
    for (const ScannetExportScan& r : results) {
      vertices += r.vertices;
      written += r.written_vertices;
      boxes += r.boxes;
      for (const ScannetSkippedObject& s : r.skipped) {
        ++skipped[s.reason][s.label + " (nyu40 " + std::to_string(s.nyu40_id) + ")"];
        ++skipped_total;
      }
    }
    const std::string into = o.shard ? "shard " + ShardText(*o.shard) + " into " + ShardFolder(o.output, *o.shard).string()
                                        : a.output;
    std::printf("wrote %s (%s): %zu scan(s), %zu vertices (%zu written), %zu box(es) of the 18 classes; "
                "%zu object(s) skipped\n",
                into.c_str(), a.layout.c_str(), results.size(), vertices, written, boxes, skipped_total);
    for (const auto& [reason, labels] : skipped) {
      int count = 0;
      for (const auto& kv : labels) count += kv.second;
      std::string list;
      for (const auto& [label, c] : labels) list += (list.empty() ? " " : ", ") + label + " x" + std::to_string(c);
      std::printf("  skipped, %s: %d:%s\n", reason.c_str(), count, list.c_str());
    }
    exit_code = 0;
  });
  AddScannetImagesCommand(*scannet, exit_code);
}

}  // namespace gtforge
