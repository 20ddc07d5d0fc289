#include "tools/pipelines/scannet_export.h"

#include <optional>
#include <string>

#include "formats/atomic_file.h"
#include "formats/npy.h"
#include "formats/output_folder.h"
#include "libdata/parallel.h"
#include "libdata/random.h"

namespace gtforge {

namespace fs = std::filesystem;

namespace {

template <typename T>
std::string Npy(NpyDtype dtype, const std::vector<size_t>& shape, const std::vector<T>& v) {
  static const T dummy{};
  return EncodeNpy(dtype, shape, v.empty() ? &dummy : v.data(), v.size() * sizeof(T));
}

// Everything that shapes the files: the scan list, the layout, the label map and the subset.
std::string ExportFingerprint(const ScannetExportOptions& a) {
  std::string s = "scannet export|layout=" + std::to_string(static_cast<int>(a.layout)) +
                  "|labels=" + std::to_string(NameKey(ReadFileBytes(a.labels_tsv))) +
                  "|max_points=" + std::to_string(a.max_points) + "|seed=" + std::to_string(a.seed) + "|scans=";
  for (const ScannetScanFolder& scan : a.scans) s += scan.scene + ",";
  return JobFingerprint(s);
}

}  // namespace

std::vector<ScannetExportScan> RunScannetExport(const ScannetExportOptions& a, ProgressReporter& reporter) {
  const std::vector<ScannetScanFolder> jobs = a.shard ? ShardItems(a.scans, *a.shard) : a.scans;
  const ScannetLabelMap label_map = ReadScannetLabelMap(a.labels_tsv);
  const bool votenet = a.layout != ScannetExportLayout::kMmdet3d, mmdet3d = a.layout != ScannetExportLayout::kVotenet;
  std::optional<ShardOutput> shard_out;
  if (a.shard) shard_out.emplace(a.output, *a.shard, a.overwrite);
  const fs::path out = shard_out ? shard_out->path() : a.output;
  const bool both = a.layout == ScannetExportLayout::kBoth;
  const fs::path vn_rel = both ? "votenet" : "", mm_rel = both ? "mmdet3d" : "";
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
  std::vector<ScannetExportScan> results(jobs.size());
  {
    ProgressTask progress(reporter, "scannet export", static_cast<long long>(jobs.size()));
    ParallelFor(static_cast<int>(jobs.size()), a.threads, [&](int ji) {
      const ScannetScanFolder& job = jobs[ji];
      const ScannetRawScan raw = ReadScannetScan(job.folder);
      std::vector<ScannetObjectGroup> groups;
      groups.reserve(raw.groups.size());
      for (const ScannetSegGroup& g : raw.groups) groups.push_back({g.object_id, g.label, g.segments});
      const ScannetExtraction ex =
          ExtractScannetBoxes(job.scene, raw.xyzrgb, raw.seg_indices, groups, label_map, raw.axis_align);
      // Optional seeded subset of vertices.
      const size_t n = ex.num_vertices;
      std::vector<uint32_t> keep;
      const bool subset = a.max_points > 0 && n > a.max_points;
      if (subset) {
        Random rng = Random::For({a.seed, NameKey(job.scene)});
        keep = RandomSubset(n, a.max_points, rng);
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
      ScannetExportScan& r = results[ji];
      r.vertices = n;
      r.written_vertices = nk;
      r.boxes = m;
      r.has_axis_align = raw.has_axis_align;
      r.skipped = ex.skipped;
      progress.Advance();
    });
    progress.Finish();
    staged.Commit();
    if (shard_out)
      shard_out->Commit(ListShardRecord("scannet export", *a.shard, static_cast<int>(a.scans.size()),
                                        ExportFingerprint(a), a.rerun_command));
  }
  for (size_t i = 0; i < jobs.size(); ++i)
    if (!results[i].has_axis_align)
      reporter.Note("note: " + jobs[i].scene + ": no axisAlignment in " +
                    ScannetMetaPath(jobs[i].folder, jobs[i].scene).string() +
                    "; using the identity (as mmdet3d does for test scans)");
  return results;
}

}  // namespace gtforge
