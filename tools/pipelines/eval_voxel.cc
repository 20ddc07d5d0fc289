#include "tools/pipelines/eval_voxel.h"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <optional>
#include <tuple>
#include <nlohmann/json.hpp>
#include <sstream>

#include "formats/atomic_file.h"
#include "formats/json_reader.h"
#include "formats/npz.h"
#include "formats/output_folder.h"
#include "tools/pipelines/usage_error.h"

namespace gtforge {

namespace fs = std::filesystem;

namespace {

bool IsVolumeFile(const fs::path& p) { return p.extension() == ".npy" || p.extension() == ".npz"; }

// (name, gt file, pred file) for two files or two folders.
std::vector<std::tuple<std::string, fs::path, fs::path>> PairVolumes(const fs::path& gt, const fs::path& pred) {
  std::vector<std::tuple<std::string, fs::path, fs::path>> pairs;
  if (!fs::exists(gt)) throw std::runtime_error(gt.string() + ": no such file or folder");
  if (!fs::exists(pred)) throw std::runtime_error(pred.string() + ": no such file or folder");
  if (fs::is_directory(gt) != fs::is_directory(pred))
    throw UsageError("--gt and --pred must both be files or both be folders (" + gt.string() + ", " + pred.string() + ")");
  if (!fs::is_directory(gt)) return {{gt.filename().string(), gt, pred}};
  std::vector<fs::path> rel;
  for (const auto& e : fs::recursive_directory_iterator(gt))
    if (e.is_regular_file() && IsVolumeFile(e.path())) rel.push_back(fs::relative(e.path(), gt));
  std::sort(rel.begin(), rel.end());
  if (rel.empty()) throw std::runtime_error(gt.string() + ": no .npy/.npz volume below this folder");
  for (const fs::path& r : rel) {
    const fs::path p = pred / r;
    if (!fs::is_regular_file(p))
      throw std::runtime_error(p.string() + ": missing (the ground truth has " + (gt / r).string() + ")");
    pairs.emplace_back(r.generic_string(), gt / r, p);
  }
  return pairs;
}

template <typename T>
T Element(const NpyArray& a, size_t i) {
  T v;
  std::memcpy(&v, a.data.data() + i * sizeof(T), sizeof(T));
  return v;
}

// The prediction as labels: floats thresholded to 0/1, integers as they are.
std::vector<uint16_t> PredictionLabels(const NpyArray& a, const std::string& file, double threshold) {
  std::vector<uint16_t> out(a.size());
  for (size_t i = 0; i < out.size(); ++i) {
    switch (a.dtype) {
      case NpyDtype::kF4:
      case NpyDtype::kF8: {
        const double p = a.dtype == NpyDtype::kF4 ? Element<float>(a, i) : Element<double>(a, i);
        if (!std::isfinite(p)) throw std::runtime_error(file + ": element " + std::to_string(i) + " is not finite");
        out[i] = p >= threshold ? 1 : 0;
        break;
      }
      case NpyDtype::kU1: out[i] = static_cast<uint8_t>(a.data[i]); break;
      case NpyDtype::kU2: out[i] = Element<uint16_t>(a, i); break;
      default:
        throw std::runtime_error(file + ": expected '<f4', '<f8', '|u1' or '<u2' values, got '" +
                                 std::string(NpyDescr(a.dtype)) + "'");
    }
  }
  return out;
}

std::string ShapeText(const std::vector<size_t>& s) {
  std::string t = "(";
  for (size_t i = 0; i < s.size(); ++i) t += (i ? ", " : "") + std::to_string(s[i]);
  return t + ")";
}

std::string Csv(double v) { return std::isfinite(v) ? FormatDouble(v) : ""; }

}  // namespace

EvalVoxelReport RunEvalVoxel(const EvalVoxelOptions& o, ProgressReporter& progress) {
  if (!(o.threshold >= 0 && o.threshold <= 1)) throw UsageError("--threshold: expected a value in [0, 1]");
  const auto pairs = PairVolumes(o.gt, o.pred);
  std::optional<StagedParts> staged;
  if (!o.output.empty()) staged.emplace(o.output, std::vector<fs::path>{"scores.json", "volumes.csv"}, o.overwrite);
  EvalVoxelReport r;
  ProgressTask task(progress, "volumes", static_cast<long long>(pairs.size()));
  bool all_labels = true;
  std::vector<std::pair<std::vector<uint16_t>, std::vector<uint16_t>>> loaded;
  std::vector<FruxelGrid> grids;
  for (const auto& [name, gt_file, pred_file] : pairs) {
    const NpyArray g = ReadNpyOrNpz(gt_file), p = ReadNpyOrNpz(pred_file);
    if (g.shape.size() != 3 || (g.dtype != NpyDtype::kU1 && g.dtype != NpyDtype::kU2))
      throw std::runtime_error(gt_file.string() + ": expected a '|u1' or '<u2' volume of shape (H, W, D), got '" +
                               NpyDescr(g.dtype) + "' " + ShapeText(g.shape));
    if (p.shape != g.shape)
      throw std::runtime_error(pred_file.string() + ": shape " + ShapeText(p.shape) + " differs from the ground truth's " +
                               ShapeText(g.shape) + " (" + gt_file.string() + ")");
    all_labels = all_labels && g.dtype == NpyDtype::kU2 && p.dtype == NpyDtype::kU2;
    loaded.emplace_back(PredictionLabels(g, gt_file.string(), 0.5), PredictionLabels(p, pred_file.string(), o.threshold));
    if (o.surface) {
      try {
        grids.push_back(ResolveFruxelGrid(o.grid, gt_file.string(), static_cast<int>(g.shape[1]),
                                          static_cast<int>(g.shape[0]), static_cast<int>(g.shape[2])));
      } catch (const UsageError&) {
        throw UsageError(gt_file.string() + ": the surface distance needs the GT's fruxel grid: --K fx,fy,cx,cy or "
                         "--fov DEG (with --near, --far, --downsample; found automatically for a file in a gtforge "
                         "scene folder), or --no-surface for IoU only");
      }
    }
  }
  r.mode = all_labels ? "labels" : "occupancy";
  double surface_sum = 0;
  for (size_t v = 0; v < pairs.size(); ++v) {
    auto& [gt, pred] = loaded[v];
    std::vector<uint8_t> gt_occ(gt.size()), pred_occ(pred.size());
    for (size_t c = 0; c < gt.size(); ++c) gt_occ[c] = gt[c] != 0, pred_occ[c] = pred[c] != 0;
    if (!all_labels) {
      gt.assign(gt_occ.begin(), gt_occ.end());
      pred.assign(pred_occ.begin(), pred_occ.end());
    }
    EvalVoxelVolume vol;
    vol.name = std::get<0>(pairs[v]);
    vol.iou = PerLabelIou(gt, pred);
    vol.surface.pred_to_gt = vol.surface.gt_to_pred = vol.surface.symmetric = std::nan("");
    if (o.surface) vol.surface = MeanSurfaceDistance(SurfaceCellCentres(grids[v], pred_occ), SurfaceCellCentres(grids[v], gt_occ));
    for (const LabelIou& l : vol.iou) {
      r.label_mean_iou[l.label] += l.iou;
      ++r.label_volumes[l.label];
    }
    if (std::isfinite(vol.surface.symmetric)) surface_sum += vol.surface.symmetric, ++r.surface_volumes;
    r.volumes.push_back(std::move(vol));
    task.Advance();
  }
  for (auto& [label, sum] : r.label_mean_iou) sum /= r.label_volumes[label];
  for (const auto& [label, m] : r.label_mean_iou) r.mean_iou += m / static_cast<double>(r.label_mean_iou.size());
  r.mean_surface = r.surface_volumes ? surface_sum / r.surface_volumes : std::nan("");
  if (staged) {
    nlohmann::ordered_json j;
    j["mode"] = r.mode;
    j["threshold"] = o.threshold;
    j["volumes"] = r.volumes.size();
    j["mean_iou"] = r.label_mean_iou.empty() ? nlohmann::ordered_json() : nlohmann::ordered_json(r.mean_iou);
    nlohmann::ordered_json labels = nlohmann::ordered_json::object();
    for (const auto& [label, m] : r.label_mean_iou)
      labels[std::to_string(label)] = {{"mean_iou", m}, {"volumes", r.label_volumes[label]}};
    j["labels"] = labels;
    j["surface_distance_m"] = r.surface_volumes ? nlohmann::ordered_json(r.mean_surface) : nlohmann::ordered_json();
    j["surface_volumes"] = r.surface_volumes;
    WriteFileAtomic(staged->path("scores.json"), j.dump(2) + "\n");
    std::ostringstream csv;
    csv << "volume,label,gt_cells,pred_cells,intersection,union,iou,surface_pred_to_gt_m,surface_gt_to_pred_m,"
           "surface_symmetric_m\n";
    for (const EvalVoxelVolume& v : r.volumes)
      for (const LabelIou& l : v.iou)
        csv << v.name << ',' << l.label << ',' << l.gt_cells << ',' << l.pred_cells << ',' << l.intersection << ','
            << l.union_cells << ',' << FormatDouble(l.iou) << ',' << Csv(v.surface.pred_to_gt) << ','
            << Csv(v.surface.gt_to_pred) << ',' << Csv(v.surface.symmetric) << '\n';
    WriteFileAtomic(staged->path("volumes.csv"), csv.str());
    staged->Commit();
  }
  return r;
}

}  // namespace gtforge
