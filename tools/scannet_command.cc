// gtforge scannet export: raw ScanNet V2 scans -> the VoteNet and/or mmdet3d npy layouts
// (DESIGN.md §3.3; formats/scannet_io.h reads, libdata/scannet_boxes.h computes).
#include <unistd.h>

#include <cstdio>
#include <iostream>
#include <map>
#include <memory>
#include <stdexcept>

#include "formats/atomic_file.h"
#include "formats/npy.h"
#include "formats/output_folder.h"
#include "formats/scannet_io.h"
#include "libdata/parallel.h"
#include "libdata/random.h"
#include "libdata/scannet_boxes.h"
#include "tools/cli.h"
#include "tools/progress.h"
#include "tools/scannet_labels.h"
#include "tools/scannet_scan_list.h"

namespace gtforge {
namespace fs = std::filesystem;

namespace {

struct ScanResult {
  size_t vertices = 0, written_vertices = 0, boxes = 0;
  bool has_axis_align = true;
  std::vector<ScannetSkippedObject> skipped;
};

template <typename T>
std::string Npy(NpyDtype dtype, const std::vector<size_t>& shape, const std::vector<T>& v) {
  static const T dummy{};
  return EncodeNpy(dtype, shape, v.empty() ? &dummy : v.data(), v.size() * sizeof(T));
}

}  // namespace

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
      "Exit codes: 0 ok, 1 bad input (nothing is written), 2 usage error.");
  struct Args {
    ScannetScanArgs scans;
    std::string output, layout = "votenet", labels;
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
  cmd->add_flag("-q,--quiet", args->quiet, "no progress");
  cmd->callback([args, &exit_code] {
    const Args& a = *args;
    const std::vector<ScannetScanFolder> jobs = ResolveScannetScans("scannet export", a.scans);
    const fs::path labels_path = a.labels.empty() ? DefaultScannetLabelsTsv() : fs::path(a.labels);
    const ScannetLabelMap label_map = ReadScannetLabelMap(labels_path);

    const bool votenet = a.layout != "mmdet3d", mmdet3d = a.layout != "votenet";
    const fs::path out(a.output);
    const fs::path vn_rel = a.layout == "both" ? "votenet" : "", mm_rel = a.layout == "both" ? "mmdet3d" : "";
    auto names = [&](const std::string& scene) {
      std::vector<fs::path> files;  // relative to out
      if (votenet)
        for (const char* s : {"_vert.npy", "_sem_label.npy", "_ins_label.npy", "_bbox.npy"})
          files.push_back(vn_rel / (scene + s));
      if (mmdet3d)
        for (const char* s : {"_vert.npy", "_sem_label.npy", "_ins_label.npy", "_unaligned_bbox.npy",
                              "_aligned_bbox.npy", "_axis_align_matrix.npy"})
          files.push_back(mm_rel / (scene + s));
      return files;
    };
    // Everything is staged and moved into place only when every scan succeeded: bad input
    // leaves nothing behind, --overwrite replaces only files gtforge wrote.
    std::vector<fs::path> parts;
    for (const ScannetScanFolder& j : jobs)
      for (const fs::path& f : names(j.scene)) parts.push_back(f);
    StagedParts staged(out, parts, a.overwrite);
    std::vector<ScanResult> results(jobs.size());
    std::vector<std::string> notes(jobs.size());
    {
      Progress progress("scannet export", static_cast<long long>(jobs.size()), a.quiet);
      ParallelFor(static_cast<int>(jobs.size()), a.threads, [&](int ji) {
        const ScannetScanFolder& job = jobs[ji];
        const ScannetRawScan raw = ReadScannetScan(job.folder);
        if (!raw.has_axis_align)
          notes[ji] = "note: " + job.scene + ": no axisAlignment in " + ScannetMetaPath(job.folder, job.scene).string() +
                      "; using the identity (as mmdet3d does for test scans)";
        std::vector<ScannetObjectGroup> groups;
        groups.reserve(raw.groups.size());
        for (const ScannetSegGroup& g : raw.groups) groups.push_back({g.object_id, g.label, g.segments});
        const ScannetExtraction ex =
            ExtractScannetBoxes(job.scene, raw.xyzrgb, raw.seg_indices, groups, label_map, raw.axis_align);
        // Optional seeded subset of vertices.
        const size_t n = ex.num_vertices;
        std::vector<uint32_t> keep;
        const bool subset = a.max_points > 0 && n > static_cast<size_t>(a.max_points);
        if (subset) {
          Random rng = Random::For({a.seed, NameKey(job.scene)});
          keep = RandomSubset(n, static_cast<size_t>(a.max_points), rng);
        }
        auto pick6 = [&](const std::vector<float>& v) {
          if (!subset) return v;
          std::vector<float> o(keep.size() * 6);
          for (size_t i = 0; i < keep.size(); ++i)
            for (int c = 0; c < 6; ++c) o[i * 6 + c] = v[keep[i] * 6 + c];
          return o;
        };
        auto pick1 = [&](const std::vector<uint32_t>& v) {
          if (!subset) return v;
          std::vector<uint32_t> o(keep.size());
          for (size_t i = 0; i < keep.size(); ++i) o[i] = v[keep[i]];
          return o;
        };
        const size_t nk = subset ? keep.size() : n;
        const size_t m = ex.num_boxes();
        const std::string sem = Npy(NpyDtype::kU4, {nk}, pick1(ex.semantic));
        const std::string ins = Npy(NpyDtype::kU4, {nk}, pick1(ex.instance));
        const std::vector<fs::path> files = names(job.scene);
        size_t f = 0;
        auto put = [&](const std::string& bytes) { WriteFileAtomic(staged.path(files[f++]), bytes); };
        if (votenet) {
          put(Npy(NpyDtype::kF4, {nk, 6}, pick6(ex.aligned_xyzrgb)));
          put(sem);
          put(ins);
          put(Npy(NpyDtype::kF8, {m, 7}, ex.votenet_bbox));
        }
        if (mmdet3d) {
          put(Npy(NpyDtype::kF4, {nk, 6}, pick6(raw.xyzrgb)));
          put(sem);
          put(ins);
          put(Npy(NpyDtype::kF8, {m, 7}, ex.unaligned_bbox));
          put(Npy(NpyDtype::kF8, {m, 7}, ex.aligned_bbox));
          put(Npy(NpyDtype::kF8, {4, 4}, std::vector<double>(raw.axis_align.begin(), raw.axis_align.end())));
        }
        ScanResult& r = results[ji];
        r.vertices = n;
        r.written_vertices = nk;
        r.boxes = m;
        r.has_axis_align = raw.has_axis_align;
        r.skipped = ex.skipped;
        progress.Advance();
      });
      progress.Finish();
      staged.Commit();
    }

    for (const std::string& note : notes)
      if (!note.empty()) std::cerr << note << "\n";
    size_t vertices = 0, written = 0, boxes = 0;
    std::map<std::string, std::map<std::string, int>> skipped;  // reason -> "label (nyu40 id)" -> count
    size_t skipped_total = 0;
    for (const ScanResult& r : results) {
      vertices += r.vertices;
      written += r.written_vertices;
      boxes += r.boxes;
      for (const ScannetSkippedObject& s : r.skipped) {
        ++skipped[s.reason][s.label + " (nyu40 " + std::to_string(s.nyu40_id) + ")"];
        ++skipped_total;
      }
    }
    std::printf("wrote %s (%s): %zu scan(s), %zu vertices (%zu written), %zu box(es) of the 18 classes; "
                "%zu object(s) skipped\n",
                out.string().c_str(), a.layout.c_str(), jobs.size(), vertices, written, boxes, skipped_total);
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
