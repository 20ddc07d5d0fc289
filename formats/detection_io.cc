#include "formats/detection_io.h"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <map>
#include <sstream>
#include <stdexcept>

#include "formats/json_reader.h"
#include "formats/npy.h"
#include "libdata/scannet_det_classes.h"

namespace gtforge {

namespace fs = std::filesystem;

namespace {

bool EndsWith(const std::string& s, const std::string& tail) {
  return s.size() >= tail.size() && s.compare(s.size() - tail.size(), tail.size(), tail) == 0;
}

// Checks a box's numbers; `fail` receives the message.
template <typename Fail>
AxisBox3 MakeBox(const double* v, Fail&& fail) {
  AxisBox3 b;
  for (int k = 0; k < 3; ++k) {
    if (!std::isfinite(v[k])) fail("centre coordinate " + std::to_string(k) + " is not finite");
    if (!std::isfinite(v[3 + k]) || v[3 + k] < 0)
      fail("size " + std::to_string(k) + " must be finite and >= 0, got " + std::to_string(v[3 + k]));
    b.centre[k] = v[k];
    b.size[k] = v[3 + k];
  }
  return b;
}

// The class index of a JSON label, or -1 for a nyu40 id outside the 18 classes (GT only).
int JsonLabel(const JsonRef& ref, DetIntLabels int_labels, bool allow_other_nyu40) {
  const nlohmann::json& v = ref.value();
  if (v.is_string()) {
    const int c = ScanNetDetClassFromName(v.get<std::string>());
    if (c < 0) ref.Fail("unknown class name \"" + v.get<std::string>() + "\" (expected one of the 18 ScanNet detection classes, e.g. \"chair\")");
    return c;
  }
  if (!v.is_number()) ref.Fail("expected a class name or an integer label");
  const double d = v.get<double>();
  if (d != std::floor(d) || std::abs(d) > 1e9) ref.Fail("expected an integer label, got " + v.dump());
  const int id = static_cast<int>(d);
  if (int_labels == DetIntLabels::kClassIndex) {
    if (id < 0 || id >= kScanNetDetClassCount)
      ref.Fail("class index " + std::to_string(id) + " is not in 0..17 (use --labels nyu40 for nyu40 ids)");
    return id;
  }
  const int c = ScanNetDetClassFromNyu40(id);
  if (c < 0 && !allow_other_nyu40)
    ref.Fail("nyu40 id " + std::to_string(id) + " is not one of the 18 detection classes");
  return c;
}

AxisBox3 JsonBox(const JsonRef& ref) {
  const nlohmann::json& v = ref.value();
  double b[6];
  if (v.is_array() && v.size() == 6 && std::all_of(v.begin(), v.end(), [](const auto& x) { return x.is_number(); })) {
    for (int k = 0; k < 6; ++k) b[k] = v[k].get<double>();
  } else {
    if (v.is_array() && v.size() == 7)
      ref.Fail("expected 6 numbers [cx, cy, cz, dx, dy, dz] (axis-aligned, gravity centre), got 7: drop the yaw");
    const std::vector<double> n = ref.Numbers(6);  // throws with the reason
    std::copy(n.begin(), n.end(), b);
  }
  return MakeBox(b, [&](const std::string& m) { ref.Fail(m); });
}

// Keys of box objects that the readers do not know, for one warning per file.
struct UnknownKeys {
  std::map<std::string, std::pair<size_t, std::string>> keys;  // key -> (boxes, first path)
  void Note(const JsonRef& box, const std::vector<std::string>& known) {
    for (const auto& [key, child] : box.Items()) {
      if (std::find(known.begin(), known.end(), key) != known.end()) continue;
      auto& k = keys[key];
      if (k.first++ == 0) k.second = child.Where().substr(child.source().size() + 2);  // the key path
    }
  }
  // "<file>: ignored unknown key(s) in prediction boxes: "scores" (12 boxes, first at <path>); expected bbox, label, score"
  void Report(const std::string& file, const char* what, const std::vector<std::string>& known,
              std::vector<std::string>* warnings) const {
    if (keys.empty() || !warnings) return;
    std::string list, expected;
    for (const auto& [key, seen] : keys)
      list += (list.empty() ? "" : ", ") + nlohmann::json(key).dump() + " (" + std::to_string(seen.first) +
              (seen.first == 1 ? " box" : " boxes") + ", first at " + seen.second + ")";
    for (const auto& k : known) expected += (expected.empty() ? "" : ", ") + k;
    warnings->push_back(file + ": ignored unknown key(s) in " + what + " boxes: " + list + "; expected only " + expected);
  }
};

const std::vector<std::string> kPredKeys = {"bbox", "label", "score"};
const std::vector<std::string> kGtKeys = {"bbox", "label"};

// Fills `out` from a JSON list of boxes at `list`.
void ReadGtList(const JsonRef& list, DetIntLabels int_labels, std::vector<LabeledBox3>& out, int& ignored,
                UnknownKeys& unknown) {
  const size_t n = list.ArraySize();
  out.reserve(out.size() + n);
  for (size_t i = 0; i < n; ++i) {
    const JsonRef e = list[i];
    e.ExpectObject();
    unknown.Note(e, kGtKeys);
    const AxisBox3 box = JsonBox(e["bbox"]);
    const int c = JsonLabel(e["label"], int_labels, true);
    if (c < 0) {
      ++ignored;
      continue;
    }
    out.push_back({box, c});
  }
}

void ReadPredList(const JsonRef& list, DetIntLabels int_labels, std::vector<ScoredBox3>& out, UnknownKeys& unknown) {
  const size_t n = list.ArraySize();
  out.reserve(out.size() + n);
  for (size_t i = 0; i < n; ++i) {
    const JsonRef e = list[i];
    e.ExpectObject();
    unknown.Note(e, kPredKeys);
    ScoredBox3 p;
    p.box = JsonBox(e["bbox"]);
    p.label = JsonLabel(e["label"], int_labels, false);
    p.score = e["score"].Number();
    out.push_back(p);
  }
}

void ReadBboxNpy(const fs::path& file, std::vector<LabeledBox3>& out, int& ignored) {
  const NpyArray a = ReadNpy(file);
  const std::string where = file.string();
  if (a.dtype != NpyDtype::kF8 && a.dtype != NpyDtype::kF4)
    throw std::runtime_error(where + ": expected dtype '<f8' or '<f4', got '" + NpyDescr(a.dtype) + "'");
  const bool empty1d = a.shape.size() == 1 && a.shape[0] == 0;
  if (!empty1d && (a.shape.size() != 2 || a.shape[1] < 7))
    throw std::runtime_error(where + ": expected shape (M, 7) rows [cx, cy, cz, dx, dy, dz, nyu40id]");
  const size_t rows = empty1d ? 0 : a.shape[0], cols = empty1d ? 7 : a.shape[1];
  std::vector<double> v(a.size());
  if (a.dtype == NpyDtype::kF8) {
    std::memcpy(v.data(), a.data.data(), v.size() * sizeof(double));
  } else {
    for (size_t i = 0; i < v.size(); ++i) {
      float f;
      std::memcpy(&f, a.data.data() + i * sizeof(float), sizeof(float));
      v[i] = f;
    }
  }
  for (size_t r = 0; r < rows; ++r) {
    const double* row = v.data() + r * cols;
    auto fail = [&](const std::string& m) {
      throw std::runtime_error(where + ": row " + std::to_string(r) + ": " + m);
    };
    const AxisBox3 box = MakeBox(row, fail);
    if (row[6] != std::floor(row[6]) || std::abs(row[6]) > 1e9)
      fail("nyu40 id (column 6) is not an integer: " + std::to_string(row[6]));
    const int c = ScanNetDetClassFromNyu40(static_cast<int>(row[6]));
    if (c < 0) {
      ++ignored;
      continue;
    }
    out.push_back({box, c});
  }
}

// Wraps a double for JSON: null for NaN.
nlohmann::json JsonNumber(double v) { return std::isfinite(v) ? nlohmann::json(v) : nlohmann::json(nullptr); }

std::string CsvNumber(double v) { return std::isfinite(v) ? FormatDouble(v) : "nan"; }

std::string ClassName(int label) {
  const char* n = ScanNetDetClassName(label);
  return n ? n : "class_" + std::to_string(label);
}

}  // namespace

DetGroundTruth ReadDetGroundTruth(const fs::path& path, DetIntLabels int_labels, std::vector<std::string>* warnings) {
  DetGroundTruth gt;
  if (fs::is_directory(path)) {
    // scene -> (file, is "_aligned_bbox"): "_bbox.npy" wins over "_aligned_bbox.npy".
    std::map<std::string, std::pair<fs::path, bool>> files;
    for (const auto& entry : fs::directory_iterator(path)) {
      const std::string name = entry.path().filename().string();
      if (!entry.is_regular_file() || !EndsWith(name, "_bbox.npy") || EndsWith(name, "_unaligned_bbox.npy")) continue;
      const bool aligned = EndsWith(name, "_aligned_bbox.npy");
      const std::string scene = name.substr(0, name.size() - (aligned ? 17 : 9));
      auto it = files.find(scene);
      if (it == files.end() || (it->second.second && !aligned)) files[scene] = {entry.path(), aligned};
    }
    if (files.empty())
      throw std::runtime_error(path.string() + ": no {scene}_bbox.npy or {scene}_aligned_bbox.npy files in this folder");
    for (const auto& [scene, file] : files) ReadBboxNpy(file.first, gt.scenes[scene], gt.ignored_boxes);
    return gt;
  }
  if (!fs::exists(path)) throw std::runtime_error(path.string() + ": no such file or folder");
  const nlohmann::json j = ParseJsonFile(path);
  const JsonRef root(j, path.string());
  root.ExpectObject();
  UnknownKeys unknown;
  for (const auto& [scene, list] : root.Items()) ReadGtList(list, int_labels, gt.scenes[scene], gt.ignored_boxes, unknown);
  unknown.Report(path.string(), "ground-truth", kGtKeys, warnings);
  return gt;
}

std::map<std::string, std::vector<ScoredBox3>> ReadDetPredictions(const fs::path& path, DetIntLabels int_labels,
                                                                  std::vector<std::string>* warnings) {
  std::map<std::string, std::vector<ScoredBox3>> pred;
  if (fs::is_directory(path)) {
    std::vector<fs::path> files;
    for (const auto& entry : fs::directory_iterator(path))
      if (entry.is_regular_file() && entry.path().extension() == ".json") files.push_back(entry.path());
    if (files.empty()) throw std::runtime_error(path.string() + ": no {scene}.json prediction files in this folder");
    for (const fs::path& f : files) {
      const nlohmann::json j = ParseJsonFile(f);
      UnknownKeys unknown;
      ReadPredList(JsonRef(j, f.string()), int_labels, pred[f.stem().string()], unknown);
      unknown.Report(f.string(), "prediction", kPredKeys, warnings);
    }
    return pred;
  }
  if (!fs::exists(path)) throw std::runtime_error(path.string() + ": no such file or folder");
  const nlohmann::json j = ParseJsonFile(path);
  const JsonRef root(j, path.string());
  root.ExpectObject();
  UnknownKeys unknown;
  for (const auto& [scene, list] : root.Items()) ReadPredList(list, int_labels, pred[scene], unknown);
  unknown.Report(path.string(), "prediction", kPredKeys, warnings);
  return pred;
}

std::vector<DetEvalScene> JoinDetScenes(const DetGroundTruth& gt,
                                        const std::map<std::string, std::vector<ScoredBox3>>& pred) {
  for (const auto& [scene, boxes] : pred)
    if (!gt.scenes.count(scene))
      throw std::runtime_error("predictions for scene \"" + scene + "\" (" + std::to_string(boxes.size()) +
                               " boxes), which is not in the ground truth");
  std::vector<DetEvalScene> scenes;
  scenes.reserve(gt.scenes.size());
  for (const auto& [name, boxes] : gt.scenes) {
    DetEvalScene s;
    s.name = name;
    s.gt = boxes;
    auto it = pred.find(name);
    if (it != pred.end()) s.pred = it->second;
    scenes.push_back(std::move(s));
  }
  return scenes;
}

std::string DetMetricsJson(const std::vector<ThresholdDetResult>& results, const nlohmann::json& info) {
  nlohmann::json j = info;
  j["thresholds"] = nlohmann::json::array();
  for (const ThresholdDetResult& r : results) {
    nlohmann::json t;
    t["iou"] = r.iou;
    t["mAP"] = JsonNumber(r.map);
    t["AR"] = JsonNumber(r.ar);
    t["classes_in_mean"] = r.classes_in_mean;
    t["classes"] = nlohmann::json::array();
    for (const ClassDetResult& c : r.classes) {
      t["classes"].push_back({{"index", c.label},
                              {"name", ClassName(c.label)},
                              {"nyu40_id", ScanNetDetClassNyu40(c.label)},
                              {"num_gt", c.num_gt},
                              {"num_pred", c.num_pred},
                              {"tp", c.tp},
                              {"fp", c.fp},
                              {"ap", JsonNumber(c.ap)},
                              {"recall", JsonNumber(c.recall)},
                              {"in_mean", c.has_gt}});
    }
    j["thresholds"].push_back(std::move(t));
  }
  return j.dump(2) + "\n";
}

std::string DetMetricsCsv(const std::vector<ThresholdDetResult>& results) {
  std::ostringstream s;
  s << "iou_threshold,class_index,class,nyu40_id,num_gt,num_pred,tp,fp,ap,recall,in_mean\n";
  for (const ThresholdDetResult& r : results) {
    for (const ClassDetResult& c : r.classes) {
      s << FormatDouble(r.iou) << ',' << c.label << ',' << ClassName(c.label) << ','
        << ScanNetDetClassNyu40(c.label) << ',' << c.num_gt << ',' << c.num_pred << ',' << c.tp << ','
        << c.fp << ',' << CsvNumber(c.ap) << ',' << CsvNumber(c.recall) << ',' << (c.has_gt ? 1 : 0) << '\n';
    }
    s << FormatDouble(r.iou) << ",-1,mean,-1,,,,," << CsvNumber(r.map) << ',' << CsvNumber(r.ar) << ','
      << r.classes_in_mean << '\n';
  }
  return s.str();
}

}  // namespace gtforge
