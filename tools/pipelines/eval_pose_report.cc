// scores.json, errors.csv and the plots of `gtforge eval pose`.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <nlohmann/json.hpp>

#include "formats/atomic_file.h"
#include "formats/pr_curve_png.h"
#include "libdata/vsd.h"
#include "tools/pipelines/eval_pose.h"
#include "tools/pipelines/eval_pose_report.h"

namespace gtforge {

namespace {

std::string Num(double v) {
  if (std::isinf(v)) return v > 0 ? "inf" : "-inf";
  char b[32];
  std::snprintf(b, sizeof b, "%.10g", v);
  return b;
}

nlohmann::json MetricJson(const PoseMetricScores& m) {
  nlohmann::json j;
  j["average_recall"] = m.average_recall;
  j["thresholds"] = m.thresholds;
  std::vector<double> recall;
  for (const PoseRecall& r : m.recalls) recall.push_back(r.all.recall());
  if (!m.taus.empty()) {
    j["taus"] = m.taus;
    nlohmann::json rows = nlohmann::json::array();
    for (size_t t = 0; t < m.taus.size(); ++t)
      rows.push_back(std::vector<double>(recall.begin() + t * m.thresholds.size(),
                                         recall.begin() + (t + 1) * m.thresholds.size()));
    j["recall"] = rows;
  } else {
    j["recall"] = recall;
  }
  nlohmann::json objs = nlohmann::json::object();
  for (const auto& [obj, v] : m.object_average_recall) objs[std::to_string(obj)] = v;
  j["object_average_recall"] = objs;
  return j;
}

}  // namespace

std::string PoseScoresJson(const EvalPoseReport& r, const EvalPoseOptions& o) {
  const PoseEvalInputCounts& c = r.inputs.counts;
  nlohmann::json j;
  j["dataset"] = o.dataset;
  j["split"] = o.split;
  j["pred"] = o.pred;
  j["targets"] = r.inputs.targets_source;
  j["protocol"] = "bop_toolkit eval_bop19_pose.py: n_top = inst_count, visib_gt_min = -1, vsd delta " +
                  Num(o.vsd_delta_mm) + " mm, tau and MSSD thresholds 0.05..0.5 x diameter, MSPD 5..50 x width/640 px; "
                  "ADD(-S) < 0.1 d (ADD-S for objects with symmetries), proj < 5 px, 5 cm 5 deg";
  j["counts"] = {{"csv_rows", c.csv_rows}, {"evaluated", c.evaluated}, {"beyond_inst_count", c.beyond_inst_count},
                 {"image_not_in_dataset", c.image_not_in_dataset}, {"image_not_a_target", c.image_not_a_target},
                 {"object_not_a_target", c.object_not_a_target}, {"target_instances", r.inputs.target_instances},
                 {"target_images", r.inputs.images.size()}};
  j["average_time_per_image"] = c.times_available ? c.mean_time_per_image : -1.0;
  if (std::isfinite(r.scores.bop19_ar)) j["bop19_average_recall"] = r.scores.bop19_ar;
  nlohmann::json metrics = nlohmann::json::object();
  for (const PoseMetricScores& m : r.scores.metrics) {
    metrics[m.name] = MetricJson(m);
    const std::string key = m.name == "vsd" || m.name == "mssd" || m.name == "mspd" ? "bop19_average_recall_" + m.name
                                                                                   : m.name + "_accuracy";
    j[key] = m.average_recall;
  }
  j["metrics"] = metrics;
  return j.dump(2) + "\n";
}

std::string PoseErrorsCsv(const PoseEvalInputs& in, const std::vector<std::vector<std::vector<PosePairErrors>>>& errors) {
  std::string out = "scene_id,im_id,obj_id,csv_line,score,gt_id,mssd_mm,mspd_px,add_mm,adi_mm,proj_px,re_deg,te_mm";
  size_t n_vsd = 0;
  for (const auto& im : errors)
    for (const auto& est : im)
      for (const PosePairErrors& p : est) n_vsd = std::max(n_vsd, p.vsd.size());
  const std::vector<double> taus = Bop19VsdTaus();
  for (size_t t = 0; t < n_vsd; ++t) {
    char name[32];
    std::snprintf(name, sizeof name, ",vsd_tau%.2f", t < taus.size() ? taus[t] : static_cast<double>(t));
    out += name;
  }
  out += "\n";
  for (size_t i = 0; i < in.images.size(); ++i) {
    const PoseEvalImage& im = in.images[i];
    for (size_t e = 0; e < im.estimates.size(); ++e) {
      const PoseEvalEstimate& est = im.estimates[e];
      for (const PosePairErrors& p : errors[i][e]) {
        out += std::to_string(im.scene_id) + "," + std::to_string(im.im_id) + "," + std::to_string(est.obj_id) + "," +
               std::to_string(est.line) + "," + Num(est.score) + "," + std::to_string(p.gt_id);
        for (double v : {p.mssd * 1e3, p.mspd, p.add * 1e3, p.adi * 1e3, p.proj, p.re, p.te * 1e3}) out += "," + Num(v);
        for (double v : p.vsd) out += "," + Num(v);
        out += "\n";
      }
    }
  }
  return out;
}

std::vector<std::pair<std::string, std::string>> PosePlots(
    const EvalPoseReport& r, const PoseEvalModels& models,
    const std::vector<std::vector<std::vector<PosePairErrors>>>& errors) {
  std::vector<std::pair<std::string, std::string>> out;
  for (const PoseMetricScores& m : r.scores.metrics) {
    if (m.thresholds.size() < 2) continue;  // single-threshold accuracies: nothing to plot
    std::vector<PrCurve> curves;
    const size_t rows = m.taus.empty() ? 1 : m.taus.size();
    for (size_t t = 0; t < rows; ++t) {
      PrCurve c;
      char name[48], value[32];
      if (m.taus.empty())
        std::snprintf(name, sizeof name, "all objects");
      else
        std::snprintf(name, sizeof name, "tau %.2f d", m.taus[t]);
      double mean = 0;
      for (size_t k = 0; k < m.thresholds.size(); ++k) {
        c.recall.push_back(m.thresholds[k]);
        c.precision.push_back(m.recalls[t * m.thresholds.size() + k].all.recall());
        mean += c.precision.back() / m.thresholds.size();
      }
      std::snprintf(value, sizeof value, "AR %.1f", 100 * mean);
      c.name = name;
      c.value = value;
      curves.push_back(std::move(c));
    }
    if (m.taus.empty()) {
      for (int obj : r.obj_ids) {
        PrCurve c;
        c.name = "obj " + std::to_string(obj);
        for (size_t k = 0; k < m.thresholds.size(); ++k) {
          c.recall.push_back(m.thresholds[k]);
          auto it = m.recalls[k].by_object.find(obj);
          c.precision.push_back(it == m.recalls[k].by_object.end() ? 0.0 : it->second.recall());
        }
        char value[32];
        auto ar = m.object_average_recall.find(obj);
        std::snprintf(value, sizeof value, "AR %.1f", ar == m.object_average_recall.end() ? 0.0 : 100 * ar->second);
        c.value = value;
        curves.push_back(std::move(c));
      }
    }
    PlotAxes axes;
    axes.x_label = m.name == "mspd" ? "threshold [px at width 640]" : m.name == "vsd" ? "threshold theta" : "threshold [x diameter]";
    axes.y_label = "recall";
    axes.x_min = 0;
    axes.x_max = m.thresholds.back();
    char title[96];
    std::snprintf(title, sizeof title, "%s recall vs threshold  (AR %.2f)", m.name.c_str(), 100 * m.average_recall);
    out.push_back({"recall_" + m.name + ".png", EncodeCurvePlotPng(title, curves, axes)});
  }
  // ADD(-S) / diameter histogram per object: for each evaluated estimate its lowest error over the
  // GTs of its object, 25 bins over [0, 0.5); larger errors (and inf) counted in the title.
  const int bins = 25;
  const double top = 0.5;
  for (int obj : r.obj_ids) {
    std::vector<double> count(bins, 0);
    long long n = 0, over = 0;
    const double d = r.inputs.models_info.at(obj).diameter;
    const bool sym = models.symmetric.at(obj);
    for (size_t i = 0; i < r.inputs.images.size(); ++i)
      for (size_t e = 0; e < r.inputs.images[i].estimates.size(); ++e) {
        if (r.inputs.images[i].estimates[e].obj_id != obj || errors[i][e].empty()) continue;
        double best = INFINITY;
        for (const PosePairErrors& p : errors[i][e]) best = std::min(best, (sym ? p.adi : p.add) / d);
        ++n;
        if (best < top) ++count[static_cast<int>(best / top * bins)]; else ++over;
      }
    PrCurve h;
    h.name = sym ? "ADD-S / d" : "ADD / d";
    h.value = std::to_string(n) + " est.";
    double ymax = 0;
    for (int b = 0; b < bins; ++b) {
      const double share = n ? count[b] / n : 0;
      ymax = std::max(ymax, share);
      for (double x : {b * top / bins, (b + 1) * top / bins}) {
        h.recall.push_back(x);
        h.precision.push_back(share);
      }
    }
    PrCurve mark{"0.1 d", "threshold", {0.1, 0.1}, {0, 1}};
    PlotAxes axes;
    axes.x_label = std::string(sym ? "ADD-S" : "ADD") + " / diameter";
    axes.y_label = "share";
    axes.x_max = top;
    axes.y_max = ymax > 0 ? std::min(1.0, std::ceil(ymax * 10 + 1e-9) / 10) : 1;
    char title[128];
    std::snprintf(title, sizeof title, "obj %d: %s errors  (%lld of %lld >= 0.5 d)", obj, sym ? "ADD-S" : "ADD", over, n);
    char file[48];
    std::snprintf(file, sizeof file, "add_hist_obj_%06d.png", obj);
    out.push_back({file, EncodeCurvePlotPng(title, {h, mark}, axes)});
  }
  return out;
}

}  // namespace gtforge
