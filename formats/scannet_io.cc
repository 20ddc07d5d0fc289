#include "formats/scannet_io.h"

#include <algorithm>
#include <cmath>
#include <fstream>
#include <sstream>
#include <stdexcept>

#include "formats/json_reader.h"
#include "formats/ply_reader.h"

namespace gtforge {
namespace fs = std::filesystem;

namespace {

std::string Trim(const std::string& s) {
  const size_t b = s.find_first_not_of(" \t\r\n");
  if (b == std::string::npos) return "";
  const size_t e = s.find_last_not_of(" \t\r\n");
  return s.substr(b, e - b + 1);
}

std::vector<std::string> SplitTabs(const std::string& line) {
  std::vector<std::string> out;
  size_t start = 0;
  while (true) {
    const size_t t = line.find('\t', start);
    out.push_back(line.substr(start, t == std::string::npos ? std::string::npos : t - start));
    if (t == std::string::npos) break;
    start = t + 1;
  }
  if (!out.empty() && !out.back().empty() && out.back().back() == '\r') out.back().pop_back();
  return out;
}

std::vector<int64_t> IntArray(const JsonRef& ref) {
  const size_t n = ref.ArraySize();
  std::vector<int64_t> out(n);
  const nlohmann::json& a = ref.value();
  for (size_t i = 0; i < n; ++i) {
    if (!a[i].is_number_integer()) ref[i].Fail("expected an integer, got " + a[i].dump());
    out[i] = a[i].get<int64_t>();
  }
  return out;
}

std::string Num(double v) {
  std::ostringstream os;
  os << v;
  return os.str();
}

// ScanNet writes axisAlignment with 6 decimals: R^T R is the identity to about 1e-6.
constexpr double kAxisAlignTolerance = 1e-3;

}  // namespace

ScannetLabelMap ReadScannetLabelMap(const fs::path& tsv) {
  std::ifstream in(tsv);
  if (!in) throw std::runtime_error(tsv.string() + ": cannot read the ScanNet labels tsv");
  std::string line;
  if (!std::getline(in, line)) throw std::runtime_error(tsv.string() + ": empty file, expected a header line");
  const std::vector<std::string> header = SplitTabs(line);
  int raw_col = -1, nyu_col = -1;
  for (size_t i = 0; i < header.size(); ++i) {
    if (header[i] == "raw_category") raw_col = static_cast<int>(i);
    if (header[i] == "nyu40id") nyu_col = static_cast<int>(i);
  }
  if (raw_col < 0 || nyu_col < 0)
    throw std::runtime_error(tsv.string() + ": line 1: expected the columns raw_category and nyu40id");
  ScannetLabelMap map;
  for (int line_no = 2; std::getline(in, line); ++line_no) {
    if (Trim(line).empty()) continue;
    const std::vector<std::string> cols = SplitTabs(line);
    const size_t need = static_cast<size_t>(std::max(raw_col, nyu_col));
    if (cols.size() <= need)
      throw std::runtime_error(tsv.string() + ": line " + std::to_string(line_no) + ": expected at least " +
                               std::to_string(need + 1) + " tab-separated columns, got " + std::to_string(cols.size()));
    const std::string& v = cols[nyu_col];
    size_t used = 0;
    int id = 0;
    try {
      id = std::stoi(v, &used);
    } catch (const std::exception&) {
      used = 0;
    }
    if (used == 0 || used != v.size())
      throw std::runtime_error(tsv.string() + ": line " + std::to_string(line_no) + ": nyu40id: expected an integer, got \"" + v + "\"");
    map[cols[raw_col]] = id;
  }
  return map;
}

std::vector<std::string> ReadScannetSplit(const fs::path& path) {
  std::ifstream in(path);
  if (!in) throw std::runtime_error(path.string() + ": cannot read the split file");
  std::vector<std::string> out;
  std::string line;
  while (std::getline(in, line)) {
    const std::string s = Trim(line);
    if (!s.empty()) out.push_back(s);
  }
  return out;
}

fs::path ScannetPlyPath(const fs::path& folder, const std::string& scene) { return folder / (scene + "_vh_clean_2.ply"); }
fs::path ScannetSegsPath(const fs::path& folder, const std::string& scene) {
  return folder / (scene + "_vh_clean_2.0.010000.segs.json");
}
fs::path ScannetAggregationPath(const fs::path& folder, const std::string& scene) {
  return folder / (scene + ".aggregation.json");
}
fs::path ScannetMetaPath(const fs::path& folder, const std::string& scene) { return folder / (scene + ".txt"); }

bool ReadScannetAxisAlignment(const fs::path& meta, std::array<double, 16>& out) {
  std::ifstream in(meta);
  if (!in) throw std::runtime_error(meta.string() + ": cannot read the scan's meta file");
  std::string line;
  for (int line_no = 1; std::getline(in, line); ++line_no) {
    const size_t eq = line.find('=');
    if (eq == std::string::npos || Trim(line.substr(0, eq)) != "axisAlignment") continue;
    std::istringstream values(line.substr(eq + 1));
    std::vector<double> v;
    std::string tok;
    while (values >> tok) {
      size_t used = 0;
      double d = 0;
      try {
        d = std::stod(tok, &used);
      } catch (const std::exception&) {
        used = 0;
      }
      if (used != tok.size() || used == 0 || !std::isfinite(d))
        throw std::runtime_error(meta.string() + ": line " + std::to_string(line_no) +
                                 ": axisAlignment: expected 16 finite numbers, got \"" + tok + "\"");
      v.push_back(d);
    }
    if (v.size() != 16)
      throw std::runtime_error(meta.string() + ": line " + std::to_string(line_no) +
                               ": axisAlignment: expected 16 numbers (4x4 row-major), got " + std::to_string(v.size()));
    // ScanNet's axisAlignment is a rigid transform (a rotation about z and a translation): a
    // singular or scaled matrix (e.g. all zeros) would collapse or distort every box.
    const std::string where = meta.string() + ": line " + std::to_string(line_no) + ": axisAlignment: ";
    if (v[12] != 0 || v[13] != 0 || v[14] != 0 || v[15] != 1)
      throw std::runtime_error(where + "last row is [" + Num(v[12]) + " " + Num(v[13]) + " " + Num(v[14]) + " " +
                               Num(v[15]) + "], expected [0 0 0 1] (a rigid 4x4 transform)");
    double worst = 0;  // max |R^T R - I|
    for (int a = 0; a < 3; ++a)
      for (int b = 0; b < 3; ++b) {
        double dot = 0;
        for (int k = 0; k < 3; ++k) dot += v[4 * k + a] * v[4 * k + b];
        worst = std::max(worst, std::fabs(dot - (a == b ? 1.0 : 0.0)));
      }
    const double det = v[0] * (v[5] * v[10] - v[6] * v[9]) - v[1] * (v[4] * v[10] - v[6] * v[8]) +
                       v[2] * (v[4] * v[9] - v[5] * v[8]);
    if (!(worst <= kAxisAlignTolerance) || !(det > 0))
      throw std::runtime_error(where + "the top-left 3x3 is not a rotation (determinant " + Num(det) +
                               ", orthonormality error " + Num(worst) + ", tolerance " + Num(kAxisAlignTolerance) +
                               "): expected a rigid transform");
    for (int i = 0; i < 16; ++i) out[i] = v[i];
    return true;
  }
  return false;
}

ScannetRawScan ReadScannetScan(const fs::path& folder_in) {
  ScannetRawScan scan;
  scan.folder = folder_in;
  fs::path folder = folder_in;
  if (folder.filename().empty()) folder = folder.parent_path();  // trailing slash
  scan.scene = folder.filename().string();
  if (!fs::is_directory(folder)) throw std::runtime_error(folder.string() + ": not a scan folder");
  const std::string& scene = scan.scene;

  // Mesh vertices.
  const fs::path ply_path = ScannetPlyPath(folder, scene);
  PlyData ply;
  try {
    ply = ReadPlyData(ply_path);
  } catch (const std::exception& e) {
    // The reader's message starts with the PLY's path already: say it once.
    const std::string what = e.what();
    throw std::runtime_error(scene + ": unreadable PLY " +
                             (what.rfind(ply_path.string(), 0) == 0 ? what : ply_path.string() + ": " + what));
  }
  const PlyData::Element* vertex = ply.Find("vertex");
  if (!vertex) throw std::runtime_error(scene + ": " + ply_path.string() + ": unreadable PLY: no vertex element");
  const char* names[6] = {"x", "y", "z", "red", "green", "blue"};
  const std::vector<double>* cols[6];
  for (int c = 0; c < 6; ++c) {
    auto it = vertex->scalars.find(names[c]);
    if (it == vertex->scalars.end())
      throw std::runtime_error(scene + ": " + ply_path.string() + ": unreadable PLY: vertex has no property '" + names[c] +
                               "' (expected x y z red green blue)");
    cols[c] = &it->second;
  }
  for (int c = 3; c < 6; ++c)  // x y z are checked by ReadPlyData
    for (size_t i = 0; i < vertex->count; ++i)
      if (!std::isfinite((*cols[c])[i]) || std::fabs((*cols[c])[i]) > 3.4e38) {
        std::ostringstream os;
        os << scene << ": " << ply_path.string() << ": vertex " << i << ": " << names[c] << " = " << (*cols[c])[i]
           << " is not finite (expected a colour value)";
        throw std::runtime_error(os.str());
      }
  scan.num_vertices = vertex->count;
  scan.xyzrgb.resize(scan.num_vertices * 6);
  for (size_t i = 0; i < scan.num_vertices; ++i)
    for (int c = 0; c < 6; ++c) scan.xyzrgb[i * 6 + c] = static_cast<float>((*cols[c])[i]);

  // Over-segmentation.
  const fs::path segs_path = ScannetSegsPath(folder, scene);
  {
    const nlohmann::json j = ParseJsonFile(segs_path);
    const JsonRef root(j, segs_path.string());
    scan.seg_indices = IntArray(root["segIndices"]);
    if (scan.seg_indices.size() != scan.num_vertices)
      throw std::runtime_error(scene + ": " + segs_path.string() + ": segIndices has " +
                               std::to_string(scan.seg_indices.size()) + " entries but the PLY " +
                               ply_path.filename().string() + " has " + std::to_string(scan.num_vertices) + " vertices");
  }

  // Aggregation.
  const fs::path agg_path = ScannetAggregationPath(folder, scene);
  {
    const nlohmann::json j = ParseJsonFile(agg_path);
    const JsonRef root(j, agg_path.string());
    const JsonRef groups = root["segGroups"];
    const size_t n = groups.ArraySize();
    for (size_t i = 0; i < n; ++i) {
      const JsonRef g = groups[i];
      ScannetSegGroup sg;
      sg.object_id = g["objectId"].Int();
      sg.label = g["label"].String();
      sg.segments = IntArray(g["segments"]);
      scan.groups.push_back(std::move(sg));
    }
  }

  // Meta file.
  scan.axis_align = {1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1};
  scan.has_axis_align = ReadScannetAxisAlignment(ScannetMetaPath(folder, scene), scan.axis_align);
  return scan;
}

}  // namespace gtforge
