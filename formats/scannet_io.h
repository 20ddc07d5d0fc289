// Readers for a raw ScanNet V2 scan folder (DESIGN.md §3.3): the `_vh_clean_2.ply` annotation
// mesh's vertices, `_vh_clean_2.0.010000.segs.json`, `.aggregation.json`, the `{scene}.txt` meta
// file, the labels tsv and split files. Every error is a std::runtime_error naming the file (and
// the scene, object or line where there is one).
#pragma once

#include <array>
#include <cstdint>
#include <filesystem>
#include <string>
#include <unordered_map>
#include <vector>

namespace gtforge {

// A raw scan folder and its scene name (sceneXXXX_YY: the folder's name or a split file's line).
struct ScannetScanFolder {
  std::string scene;
  std::filesystem::path folder;
};

// raw_category -> nyu40id of scannetv2-labels.combined.tsv (a later row with the same
// raw_category wins, as csv.DictReader into a dict does in VoteNet's read_label_mapping).
using ScannetLabelMap = std::unordered_map<std::string, int>;
ScannetLabelMap ReadScannetLabelMap(const std::filesystem::path& tsv);

// Scene names of a split file (scannetv2_{train,val,test}.txt): one per line, blank lines ignored.
std::vector<std::string> ReadScannetSplit(const std::filesystem::path& path);

struct ScannetSegGroup {
  int object_id = 0;               // 0-based, as in the file
  std::string label;               // raw category
  std::vector<int64_t> segments;   // segment ids
};

struct ScannetRawScan {
  std::string scene;
  std::filesystem::path folder;
  size_t num_vertices = 0;
  std::vector<float> xyzrgb;           // num_vertices * 6, float32 as VoteNet's read_mesh_vertices_rgb
  std::vector<int64_t> seg_indices;    // segment id per vertex
  std::vector<ScannetSegGroup> groups; // aggregation segGroups in file order
  std::array<double, 16> axis_align{}; // row-major 4x4 (identity when absent)
  bool has_axis_align = false;
};

// The paths of one scan's files: `folder/{scene}_vh_clean_2.ply`, ... .
std::filesystem::path ScannetPlyPath(const std::filesystem::path& folder, const std::string& scene);
std::filesystem::path ScannetSegsPath(const std::filesystem::path& folder, const std::string& scene);
std::filesystem::path ScannetAggregationPath(const std::filesystem::path& folder, const std::string& scene);
std::filesystem::path ScannetMetaPath(const std::filesystem::path& folder, const std::string& scene);

// Reads a scan folder (scene = the folder's name). Checks: the PLY has a vertex element with
// x y z red green blue; segIndices has one entry per vertex. A meta file without axisAlignment
// gives the identity with has_axis_align = false (ScanNet's test scans; mmdet3d does the same).
ScannetRawScan ReadScannetScan(const std::filesystem::path& folder);

// The axisAlignment of a meta file's "key = value" lines; false when the key is absent.
bool ReadScannetAxisAlignment(const std::filesystem::path& meta, std::array<double, 16>& out);

}  // namespace gtforge
