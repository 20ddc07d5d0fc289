// `gtforge scannet export`: raw ScanNet V2 scans -> the VoteNet and/or mmdet3d npy layouts
// (DESIGN.md §3.3; formats/scannet_io.h reads, libdata/scannet_boxes.h computes).
//   votenet: {scene}_vert.npy (N,6 <f4 xyzrgb, axis-aligned), _sem_label.npy (N <u4 nyu40 id),
//            _ins_label.npy (N <u4 objectId+1), _bbox.npy (M,7 <f8, aligned)
//   mmdet3d: {scene}_vert.npy (N,6 <f4, not aligned), _sem_label.npy, _ins_label.npy,
//            _unaligned_bbox.npy, _aligned_bbox.npy (M,7 <f8), _axis_align_matrix.npy (4,4 <f8)
//   both:    OUT/votenet/... and OUT/mmdet3d/...
// Every scan is read and converted before anything is published (StagedParts: --overwrite
// replaces only files gtforge wrote). With a shard I/N, only the scans at indices i mod N == I,
// into OUT/shards/shard-IIII-of-NNNN/ with its record; `gtforge merge OUT` joins the shards into
// the files of the unsharded run (tools/pipelines/shards.h).
#pragma once

#include <cstdint>
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include "formats/scannet_io.h"
#include "libdata/scannet_boxes.h"
#include "tools/pipelines/progress.h"
#include "tools/pipelines/shards.h"

namespace gtforge {

enum class ScannetExportLayout { kVotenet, kMmdet3d, kBoth };

struct ScannetExportOptions {
  std::vector<ScannetScanFolder> scans;
  std::filesystem::path output;
  ScannetExportLayout layout = ScannetExportLayout::kVotenet;
  std::filesystem::path labels_tsv;  // scannetv2-labels.combined.tsv
  size_t max_points = 0;             // > 0: a seeded subset of at most this many vertices per scan
  uint64_t seed = 0;                 // of that subset, drawn from (seed, scene)
  int threads = 1;
  bool overwrite = false;
  std::optional<Shard> shard;
  std::string rerun_command;  // with a shard: the command that re-runs one, without -o and --shard
};

struct ScannetExportScan {
  size_t vertices = 0, written_vertices = 0, boxes = 0;
  bool has_axis_align = true;
  std::vector<ScannetSkippedObject> skipped;  // objects not boxed, with the reason
};

// One entry per scan (of the shard), in the order given. Throws naming the file on bad input.
std::vector<ScannetExportScan> RunScannetExport(const ScannetExportOptions& options,
                                                ProgressReporter& progress = SilentProgress());

}  // namespace gtforge
