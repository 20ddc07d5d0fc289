// validate, ScanNet exports: one scene's files (DESIGN.md §3.3): present, dtypes and shapes,
// counts, values, labels, the axis alignment, and every box row recomputed from the stored points
// and labels (libdata/scannet_checks.h) and paired with the stored rows.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstring>

#include "formats/npy.h"
#include "libdata/scannet_checks.h"
#include "libdata/scannet_det_classes.h"
#include "tools/pipelines/validate_scannet.h"

namespace gtforge {

namespace fs = std::filesystem;

const std::vector<std::string> kScannetSuffixes = {"_axis_align_matrix.npy", "_unaligned_bbox.npy", "_aligned_bbox.npy",
                                            "_sem_label.npy", "_ins_label.npy", "_vert.npy", "_bbox.npy"};
const std::vector<std::string> kVotenetFiles = {"_vert.npy", "_sem_label.npy", "_ins_label.npy", "_bbox.npy"};
const std::vector<std::string> kMmdet3dFiles = {"_vert.npy",          "_sem_label.npy",     "_ins_label.npy",
                                                "_unaligned_bbox.npy", "_aligned_bbox.npy", "_axis_align_matrix.npy"};

namespace {

std::string Fmt(const char* fmt, double a, double b = 0, double c = 0) {
  char buf[300];
  std::snprintf(buf, sizeof buf, fmt, a, b, c);
  return buf;
}

std::string ShapeText(const std::vector<size_t>& shape) {
  std::string s = "(";
  for (size_t i = 0; i < shape.size(); ++i) s += (i ? ", " : "") + std::to_string(shape[i]);
  return s + (shape.size() == 1 ? ",)" : ")");
}

template <typename T>
std::vector<T> Values(const NpyArray& a) {
  std::vector<T> v(a.size());
  std::memcpy(v.data(), a.data.data(), v.size() * sizeof(T));
  return v;
}

class SceneCheck {
 public:
  SceneCheck(const fs::path& root, const Layout& layout, const std::string& scene, FindingSink& sink)
      : root_(root), layout_(layout), scene_(scene), sink_(sink) {}

  SceneFiles Run() {
    const std::vector<std::string>& wanted = layout_.mmdet3d ? kMmdet3dFiles : kVotenetFiles;
    sink_.Items("layout", static_cast<long long>(wanted.size()));
    for (const std::string& suffix : wanted) {
      if (!fs::exists(Path(suffix))) {
        Add("layout", suffix, "missing (" + std::string(layout_.mmdet3d ? "mmdet3d" : "VoteNet") + " layout)");
        continue;
      }
      Read(suffix);
    }
    CheckCounts();
    CheckLabels();
    if (layout_.mmdet3d) CheckAxisAlign();
    CheckBoxes();
    return std::move(files_);
  }

 private:
  fs::path Path(const std::string& suffix) const { return root_ / layout_.sub / (scene_ + suffix); }
  std::string File(const std::string& suffix) const { return (layout_.sub / (scene_ + suffix)).generic_string(); }
  Finding& Add(const std::string& check, const std::string& suffix, const std::string& message,
               Severity severity = Severity::kError) {
    sink_.Add(MakeFinding(check, File(suffix), message, severity));
    return sink_.mutable_findings().back();
  }

  // dtype and shape: `cols` 0 for a 1-D array.
  bool Expect(const std::string& suffix, const NpyArray& a, NpyDtype dtype, size_t cols, size_t rows = 0) {
    sink_.Items("dtype_shape");
    std::string want = std::string("'") + NpyDescr(dtype) + "' of shape " +
                       (cols == 0 ? "(N,)" : rows ? "(" + std::to_string(rows) + ", " + std::to_string(cols) + ")"
                                                  : "(N, " + std::to_string(cols) + ")");
    const bool shape_ok = cols == 0 ? a.shape.size() == 1
                                    : a.shape.size() == 2 && a.shape[1] == cols && (rows == 0 || a.shape[0] == rows);
    if (a.dtype == dtype && shape_ok) return true;
    Add("dtype_shape", suffix, std::string("'") + NpyDescr(a.dtype) + "' of shape " + ShapeText(a.shape) + ", expected " + want);
    return false;
  }

  void Read(const std::string& suffix) {
    NpyArray a;
    try {
      a = ReadNpy(Path(suffix));
    } catch (const std::exception& e) {
      sink_.Items("dtype_shape");
      Add("dtype_shape", suffix, e.what());
      return;
    }
    if (suffix == "_vert.npy") {
      if (!Expect(suffix, a, NpyDtype::kF4, 6)) return;
      files_.vert = Values<float>(a);
      CheckVertValues(suffix, *files_.vert);
    } else if (suffix == "_sem_label.npy" || suffix == "_ins_label.npy") {
      if (!Expect(suffix, a, NpyDtype::kU4, 0)) return;
      (suffix == "_sem_label.npy" ? files_.sem : files_.ins) = Values<uint32_t>(a);
    } else if (suffix == "_axis_align_matrix.npy") {
      if (!Expect(suffix, a, NpyDtype::kF8, 4, 4)) return;
      const std::vector<double> v = Values<double>(a);
      files_.align = Eigen::Map<const Eigen::Matrix<double, 4, 4, Eigen::RowMajor>>(v.data());
    } else {
      if (!Expect(suffix, a, NpyDtype::kF8, 7)) return;
      std::vector<double> rows = Values<double>(a);
      sink_.Items("values");
      for (size_t r = 0; r < a.shape[0]; ++r) {
        const double* row = &rows[r * 7];
        if (!std::all_of(row, row + 7, [](double x) { return std::isfinite(x); })) {
          Add("values", suffix, "row " + std::to_string(r) + ": a non-finite number");
          return;
        }
        if (row[3] < 0 || row[4] < 0 || row[5] < 0) {
          Add("values", suffix, "row " + std::to_string(r) + Fmt(": negative size (%g, %g, %g)", row[3], row[4], row[5]));
          return;
        }
      }
      files_.boxes[suffix] = std::move(rows);
    }
  }

  void CheckVertValues(const std::string& suffix, const std::vector<float>& v) {
    sink_.Items("values");
    for (size_t i = 0; i < v.size(); ++i) {
      const bool colour = i % 6 >= 3;
      if (!std::isfinite(v[i]) || (colour && (v[i] < 0 || v[i] > 255))) {
        Add("values", suffix, "vertex " + std::to_string(i / 6) + " column " + std::to_string(i % 6) + Fmt(": %g ", v[i]) +
                                  (colour ? "(expected a colour 0..255)" : "(expected a finite coordinate)"));
        files_.vert.reset();
        return;
      }
    }
  }

  void CheckCounts() {
    const size_t n_vert = files_.vert ? files_.vert->size() / 6 : 0;
    auto count = [&](const std::string& suffix, const std::optional<std::vector<uint32_t>>& v) {
      if (!files_.vert || !v) return;
      sink_.Items("counts");
      if (v->size() == n_vert) return;
      Finding& f = Add("counts", suffix,
                       std::to_string(v->size()) + " labels, " + scene_ + "_vert.npy has " + std::to_string(n_vert) + " vertices");
      f.numbers = {{"labels", v->size()}, {"vertices", n_vert}};
      // Labels that do not line up with the points are not checked further.
      (suffix == "_sem_label.npy" ? files_.sem : files_.ins).reset();
    };
    count("_sem_label.npy", files_.sem);
    count("_ins_label.npy", files_.ins);
    auto un = files_.boxes.find("_unaligned_bbox.npy"), al = files_.boxes.find("_aligned_bbox.npy");
    if (un != files_.boxes.end() && al != files_.boxes.end()) {
      sink_.Items("counts");
      if (un->second.size() != al->second.size())
        Add("counts", "_aligned_bbox.npy", std::to_string(al->second.size() / 7) + " rows, _unaligned_bbox.npy has " +
                                               std::to_string(un->second.size() / 7));
    }
  }

  void CheckLabels() {
    if (files_.sem) {
      sink_.Items("labels");
      std::map<uint32_t, long long> bad;
      for (uint32_t l : *files_.sem)
        if (l > 40) ++bad[l];
      if (!bad.empty()) {
        Finding& f = Add("labels", "_sem_label.npy",
                         std::to_string(bad.size()) + " value(s) that are not nyu40 ids (0..40), e.g. " +
                             std::to_string(bad.begin()->first) + " on " + std::to_string(bad.begin()->second) + " vertices");
        f.numbers = {{"first_bad_value", bad.begin()->first}};
      }
    }
    for (auto& [suffix, rows] : files_.boxes) {
      for (size_t r = 0; r < rows.size() / 7; ++r) {
        sink_.Items("labels");
        const double l = rows[r * 7 + 6];
        if (l == std::floor(l) && l >= 0 && l <= 40 && ScanNetDetClassFromNyu40(static_cast<int>(l)) >= 0) continue;
        Finding& f = Add("labels", suffix,
                         "row " + std::to_string(r) + Fmt(": label %g is not the nyu40 id of one of the 18 detection classes", l));
        f.numbers = {{"row", r}, {"label", l}};
      }
    }
  }

  void CheckAxisAlign() {
    if (!files_.align) return;
    sink_.Items("axis_align");
    const std::string problem = AxisAlignProblem(*files_.align);
    if (problem.empty()) return;
    Add("axis_align", "_axis_align_matrix.npy", "axis_align_matrix " + problem);
    files_.align.reset();
  }

  void CheckBoxes() {
    if (!files_.vert || !files_.sem || !files_.ins) return;
    std::array<double, 16> align{};
    for (int k = 0; k < 16; ++k) align[k] = k % 5 == 0;
    if (layout_.mmdet3d) {
      if (!files_.align) return;
      for (int k = 0; k < 16; ++k) align[k] = (*files_.align)(k / 4, k % 4);
    }
    RecomputedScannetBoxes rec;
    try {
      rec = RecomputeScannetBoxes(*files_.vert, *files_.sem, *files_.ins, align);
    } catch (const std::exception& e) {
      sink_.Items("labels");
      Add("labels", "_ins_label.npy", e.what());
      return;
    }
    for (uint32_t inst : rec.mixed_label_instances) {
      Finding& f = Add("labels", "_sem_label.npy",
                       "instance " + std::to_string(inst) + " has vertices of more than one semantic label (its box takes "
                       "the first vertex's)", Severity::kWarning);
      f.numbers = {{"instance", inst}};
    }
    if (layout_.mmdet3d) {
      Compare("_unaligned_bbox.npy", rec.from_points, rec);
      Compare("_aligned_bbox.npy", rec.aligned, rec);
    } else {
      Compare("_bbox.npy", rec.from_points, rec);
    }
  }

  void Compare(const std::string& suffix, const std::vector<double>& recomputed, const RecomputedScannetBoxes& rec) {
    auto it = files_.boxes.find(suffix);
    if (it == files_.boxes.end()) return;
    const std::vector<double>& stored = it->second;
    const BoxRowPairing pairs = PairBoxRows(stored, recomputed, kBoxTolerance);
    long long larger = 0, pointless = 0;
    double max_slack = 0;
    for (size_t r = 0; r < pairs.recomputed_of_stored.size(); ++r) {
      sink_.Items("boxes");
      const long q = pairs.recomputed_of_stored[r];
      if (q < 0) {
        ++pointless;
        continue;
      }
      const double* want = &recomputed[static_cast<size_t>(q) * 7];
      const BoxRowComparison c = CompareBoxRows(&stored[r * 7], want);
      const double worst = std::max(c.outside, c.slack);
      sink_.Observe("boxes", worst, Fmt("box corners %.3g m from the recomputed ones", worst) + " at " + File(suffix) +
                                        " row " + std::to_string(r));
      const nlohmann::json numbers = {{"row", r}, {"instance", rec.instance[q]}, {"outside_m", c.outside},
                                      {"slack_m", c.slack}, {"stored", std::vector<double>(&stored[r * 7], &stored[r * 7 + 7])},
                                      {"recomputed", std::vector<double>(want, want + 7)}};
      const std::string where = "row " + std::to_string(r) + " (instance " + std::to_string(rec.instance[q]) + ")";
      if (!c.same_label)
        Add("boxes", suffix, where + Fmt(": label %g, the instance's vertices say %g", stored[r * 7 + 6], want[6])).numbers = numbers;
      else if (c.outside > kBoxTolerance)
        Add("boxes", suffix, where + Fmt(": the instance's points reach %.4g m outside the box (recomputed centre x %.4f "
                                         "y %.4f ...)", c.outside, want[0], want[1])).numbers = numbers;
      else if (c.slack > kBoxTolerance)
        ++larger, max_slack = std::max(max_slack, c.slack);
    }
    for (size_t q : pairs.unpaired_recomputed) {
      sink_.Items("boxes");
      Add("boxes", suffix, "instance " + std::to_string(rec.instance[q]) + Fmt(" (nyu40 %g) has points but no box row",
                                                                                recomputed[q * 7 + 6]))
          .numbers = {{"instance", rec.instance[q]}};
    }
    // A subset of the points (VoteNet's and mmdet3d's exporters keep 50000 by default, gtforge's
    // --max-points) leaves boxes larger than their points and small instances without points.
    if (larger + pointless > 0)
      Add("boxes", suffix, std::to_string(larger) + " box(es) larger than their instance's points (by up to " +
                               Fmt("%.4g m", max_slack) + "), " + std::to_string(pointless) +
                               " without any point of their label inside: expected only when the points are a subset "
                               "(the exporters' max_num_point / `scannet export --max-points`)",
          Severity::kWarning)
          .numbers = {{"larger_boxes", larger}, {"max_slack_m", max_slack}, {"boxes_without_points", pointless}};
  }

  const fs::path& root_;
  const Layout layout_;
  const std::string scene_;
  FindingSink& sink_;
  SceneFiles files_;
};

}  // namespace

SceneFiles CheckScannetScene(const fs::path& root, const Layout& layout, const std::string& scene, FindingSink& sink) {
  return SceneCheck(root, layout, scene, sink).Run();
}

}  // namespace gtforge
