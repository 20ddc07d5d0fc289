#include "tools/pipelines/validate_report.h"

#include <algorithm>
#include <cstdio>

namespace gtforge {

Finding MakeFinding(const std::string& check, const std::string& file, const std::string& message, Severity severity) {
  Finding f;
  f.check = check;
  f.file = file;
  f.message = message;
  f.severity = severity;
  return f;
}

std::string FindingIds(const Finding& f) {
  std::string s;
  auto add = [&](const char* name, int v) {
    if (v < 0) return;
    if (!s.empty()) s += ' ';
    s += std::string(name) + ' ' + std::to_string(v);
  };
  add("scene", f.scene_id);
  add("im", f.im_id);
  add("gt", f.gt_id);
  if (f.obj_id >= 0) s += (s.empty() ? "obj " : " (obj ") + std::to_string(f.obj_id) + (s.empty() ? "" : ")");
  return s;
}

const std::vector<CheckInfo>& ValidationChecks(const std::string& kind) {
  static const std::vector<CheckInfo> bop = {
      {"layout", "required files and folders present"},
      {"schema", "JSON readable, every key of the right type and shape; unknown keys are warnings"},
      {"ids", "im_ids and gt lists agree across scene_gt, scene_gt_info, scene_camera, images and masks"},
      {"rotation", "cam_R_m2c / cam_R_w2c orthonormal with det +1"},
      {"intrinsics", "cam_K and camera.json sane (fx, fy > 0, no skew, principal point in the image)"},
      {"depth_scale", "depth_scale present and positive in every scene_camera entry"},
      {"images", "rgb and depth readable, complete, of the camera's size and bit depth"},
      {"masks", "mask / mask_visib 8-bit 0/255, mask_visib inside mask, mask_visib of one image disjoint"},
      {"models_info", "models_info.json against diameter / min / size recomputed from models/"},
      {"gt_info", "scene_gt_info.json against bop_toolkit's rules on the masks and depth on disk"},
      {"test_targets", "test_targets_bop19.json against scene_gt_info (visib_fract >= 0.1)"},
      {"pose_depth", "stored depth on mask_visib against the object re-rendered at its pose"},
      {"pose_mask", "stored mask / mask_visib against the re-rendered silhouette (IoU)"},
  };
  static const std::vector<CheckInfo> sixd = {
      {"layout", "camera.yml, models/, models_info.yml, {split}/{scene}/info.yml and gt.yml present"},
      {"schema", "YAML readable, every key of the right type and shape; unknown keys are warnings"},
      {"ids", "im_ids and gt lists agree across gt.yml, info.yml, images and masks"},
      {"rotation", "cam_R_m2c / cam_R_w2c orthonormal with det +1"},
      {"intrinsics", "cam_K and camera.yml sane (fx, fy > 0, no skew, principal point in the image)"},
      {"depth_scale", "depth_scale present and positive in every info.yml entry"},
      {"images", "rgb and depth readable, complete, of the camera's size and bit depth"},
      {"masks", "mask / mask_visib 8-bit 0/255, mask_visib inside mask, mask_visib of one image disjoint"},
      {"models_info", "models_info.yml against diameter / min / size recomputed from models/"},
      {"gt_info", "gt.yml obj_bb against the box of the object re-rendered at its pose (bop_toolkit's bbox_obj)"},
      {"pose_depth", "stored depth on mask_visib against the object re-rendered at its pose"},
      {"pose_mask", "stored mask / mask_visib against the re-rendered silhouette (IoU)"},
  };
  static const std::vector<CheckInfo> scannet = {
      {"layout", "every file of each scene present ({scene}_vert, _sem_label, _ins_label, boxes, matrix)"},
      {"dtype_shape", "dtype and shape of every .npy (DESIGN.md 3.3): (N,6) <f4, (N,) <u4, (M,7) <f8, (4,4) <f8"},
      {"counts", "vertex counts equal across a scene's files, box counts equal across its box files"},
      {"values", "finite coordinates, colours in 0..255, box sizes >= 0"},
      {"labels", "semantic labels nyu40 ids (0..40), box labels among the 18 detection classes' nyu40 ids"},
      {"axis_align", "axis_align_matrix a rotation about z plus a translation (last row 0 0 0 1)"},
      {"boxes", "box rows recomputed from _vert + _ins_label + _sem_label (VoteNet's rules) and compared"},
  };
  static const std::vector<CheckInfo> posed = {
      {"layout", "scene folders with index.json or intrinsic.txt, one pose per image"},
      {"index", "index.json readable and consistent with the files (images, poses, depth, intrinsic.txt)"},
      {"intrinsics", "colour intrinsic present, finite, fx, fy > 0, no skew, principal point in the image"},
      {"poses", "camera_to_world finite 4x4, rotation orthonormal with det +1, last row 0 0 0 1"},
      {"axis_align", "axis_align_matrix a rotation about z plus a translation"},
      {"images", "every image decodes completely; one size per scene (index.json's colour size)"},
      {"depth", "depth PNGs present where claimed: 16-bit, one channel, index.json's depth size"},
  };
  static const std::vector<CheckInfo> fruxel = {
      {"layout", "scene_fruxel.json + fruxel/ per scene, or FruxelModels/ + ColorImages/ (Z-GAN)"},
      {"schema", "scene_fruxel.json keys, types and ranges; grid parameters consistent with each other"},
      {"ids", "one volume per annotated frame, one colour image per Z-GAN volume"},
      {"dtype_shape", "every volume readable, (H, W, D) of the stated grid and dtype"},
      {"values", "occupancy 0/1, instance labels <= number of GTs, class labels among the frame's obj_ids"},
      {"silhouette", "OR over slices against the union of mask_visib (columns clearly inside / outside)"},
      {"front_depth", "frontmost occupied slice against the stored depth (within one slice)"},
      {"images", "Z-GAN colour images readable, an integer multiple of the volume's W x H"},
  };
  if (kind == "sixd") return sixd;
  if (kind == "scannet-votenet" || kind == "scannet-mmdet3d") return scannet;
  if (kind == "posed-images") return posed;
  if (kind == "fruxel") return fruxel;
  return bop;
}

void FindingSink::Observe(const std::string& check, double badness, const std::string& text) {
  CheckTally& t = tallies_[check];
  if (t.worst_text.empty() || badness > t.worst) {
    t.worst = badness;
    t.worst_text = text;
  }
}

void FindingSink::Add(Finding f) {
  CheckTally& t = tallies_[f.check];
  if (f.severity == Severity::kError) ++t.failures;
  else ++t.warnings;
  findings_.push_back(std::move(f));
}

void FindingSink::Merge(FindingSink other) {
  for (auto& [check, o] : other.tallies_) {
    CheckTally& t = tallies_[check];
    t.items += o.items;
    t.failures += o.failures;
    t.warnings += o.warnings;
    if (!o.worst_text.empty() && (t.worst_text.empty() || o.worst > t.worst)) {
      t.worst = o.worst;
      t.worst_text = o.worst_text;
    }
  }
  for (Finding& f : other.findings_) findings_.push_back(std::move(f));
}

long long FindingSink::errors() const {
  return std::count_if(findings_.begin(), findings_.end(),
                       [](const Finding& f) { return f.severity == Severity::kError && !f.fixed; });
}

long long FindingSink::warnings() const {
  return std::count_if(findings_.begin(), findings_.end(), [](const Finding& f) { return f.severity == Severity::kWarning; });
}

nlohmann::json ReportJson(const ValidationReport& r) {
  nlohmann::json j;
  j["path"] = r.path;
  j["kind"] = r.kind;
  j["detection"] = r.detection;
  j["splits"] = r.splits;
  j["frames"] = {{"total", r.frames_total}, {"checked", r.frames_checked}, {"unit", r.unit}};
  j["settings"] = r.settings;
  j["exact"] = {{"on", r.exact}, {"because", r.exact_because}};
  j["errors"] = r.sink.errors();
  j["warnings"] = r.sink.warnings();
  j["fixed_files"] = r.fixed_files;
  nlohmann::json summary = nlohmann::json::array();
  for (const CheckInfo& c : ValidationChecks(r.kind)) {
    auto it = r.sink.tallies().find(c.name);
    const CheckTally t = it == r.sink.tallies().end() ? CheckTally() : it->second;
    summary.push_back({{"check", c.name}, {"what", c.what}, {"items", t.items}, {"failures", t.failures},
                       {"warnings", t.warnings}, {"worst", t.worst_text}});
  }
  j["summary"] = summary;
  nlohmann::json findings = nlohmann::json::array();
  for (const Finding& f : r.sink.findings()) {
    nlohmann::json e{{"check", f.check}, {"severity", f.severity == Severity::kError ? "error" : "warning"},
                     {"file", f.file}, {"message", f.message}, {"numbers", f.numbers}};
    if (f.scene_id >= 0) e["scene_id"] = f.scene_id;
    if (f.im_id >= 0) e["im_id"] = f.im_id;
    if (f.gt_id >= 0) e["gt_id"] = f.gt_id;
    if (f.obj_id >= 0) e["obj_id"] = f.obj_id;
    if (f.fixed) e["fixed"] = true;
    findings.push_back(e);
  }
  j["findings"] = findings;
  return j;
}

std::string SummaryTable(const ValidationReport& r) {
  std::string out;
  char line[512];
  std::snprintf(line, sizeof line, "%-13s %8s %8s %8s  %s\n", "check", "items", "failures", "warnings", "worst case");
  out += line;
  for (const CheckInfo& c : ValidationChecks(r.kind)) {
    auto it = r.sink.tallies().find(c.name);
    if (it == r.sink.tallies().end()) {
      std::snprintf(line, sizeof line, "%-13s %8s %8s %8s  %s\n", c.name, "-", "-", "-", "not checked");
    } else {
      const CheckTally& t = it->second;
      std::snprintf(line, sizeof line, "%-13s %8lld %8lld %8lld  %s\n", c.name, t.items, t.failures, t.warnings,
                    t.worst_text.c_str());
    }
    out += line;
  }
  return out;
}

}  // namespace gtforge
