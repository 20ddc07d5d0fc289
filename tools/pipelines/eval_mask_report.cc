// scores.json and instances.csv of `gtforge eval mask`.
#include <nlohmann/json.hpp>
#include <sstream>

#include "formats/json_reader.h"
#include "tools/pipelines/eval_mask.h"

namespace gtforge {

namespace {

nlohmann::ordered_json IouJson(const IouSummary& s) {
  return {{"instances", s.count}, {"ap70", s.ap70},       {"share_iou_50", s.share_50}, {"mean_iou", s.mean},
          {"median_iou", s.median}, {"q10_iou", s.q10},   {"q25_iou", s.q25},           {"q75_iou", s.q75},
          {"q90_iou", s.q90},       {"min_iou", s.min},   {"max_iou", s.max}};
}

// -1 (pycocotools' "undefined") as null in JSON.
nlohmann::ordered_json Coco(double v) { return v > -1 ? nlohmann::ordered_json(v) : nlohmann::ordered_json(); }

}  // namespace

std::string MaskScoresJson(const EvalMaskReport& r, const EvalMaskOptions& o) {
  const MaskEvalCounts& c = r.inputs.counts;
  const MaskEvalScores& s = r.scores;
  nlohmann::ordered_json j;
  j["dataset"] = o.dataset.string();
  j["split"] = o.split;
  j["pred"] = o.pred.string();
  j["pred_format"] = r.inputs.pred_format;
  j["targets"] = r.inputs.targets_source;
  j["protocol"] =
      "per instance: the bop19 target GTs' mask_visib vs their prediction (PNG by name; scored masks assigned "
      "greedily by score to the unassigned GT of highest IoU > 0), AP70 = share with IoU > 0.7 (clean-pvnet); COCO: "
      "pycocotools COCOeval segm, iscrowd 0, area all, maxDets 1/10/100, IoU .50:.05:.95, 101 recall points, over "
      "every non-empty GT of the target images (bop_toolkit eval_bop22_coco.py), categories = models_info objects";
  j["counts"] = {{"pred_entries", c.pred_entries},
                 {"evaluated", c.evaluated},
                 {"image_not_a_target", c.image_not_a_target},
                 {"missing_png", c.missing_png},
                 {"empty_png", c.empty_png},
                 {"target_images", r.inputs.images.size()},
                 {"target_instances", s.all_iou.count},
                 {"coco_gt_instances", s.coco_gts},
                 {"coco_detections", s.coco_dets}};
  j["average_time_per_image"] = c.mean_time_per_image;
  j["instances"] = IouJson(s.all_iou);
  nlohmann::ordered_json coco;
  coco["AP"] = Coco(s.coco.ap);
  coco["AP50"] = Coco(s.coco.ap50);
  coco["AP75"] = Coco(s.coco.ap75);
  const char* ar_names[] = {"AR1", "AR10", "AR100"};
  for (size_t m = 0; m < s.coco.ar.size() && m < 3; ++m) coco[ar_names[m]] = Coco(s.coco.ar[m]);
  const char* area_names[] = {"", "s", "m", "l"};  // pycocotools' small, medium, large (null: no GT in range)
  for (size_t a = 1; a < s.coco.ap_by_area.size() && a < 4; ++a) coco[std::string("AP") + area_names[a]] = Coco(s.coco.ap_by_area[a]);
  for (size_t a = 1; a < s.coco.ar_by_area.size() && a < 4; ++a) coco[std::string("AR") + area_names[a]] = Coco(s.coco.ar_by_area[a]);
  j["coco"] = coco;
  nlohmann::ordered_json objects = nlohmann::ordered_json::object();
  for (const CocoCategoryScores& k : s.coco.categories) {
    auto it = s.object_iou.find(k.category);
    if (k.num_gt == 0 && k.num_dt == 0 && it == s.object_iou.end()) continue;
    nlohmann::ordered_json ob = it != s.object_iou.end() ? IouJson(it->second) : IouJson(IouSummary());
    ob["coco_gt_instances"] = k.num_gt;
    ob["coco_detections"] = k.num_dt;
    ob["AP"] = Coco(k.ap);
    for (size_t t = 0; t < s.coco.params.iou_thresholds.size(); ++t) {
      const double iou = s.coco.params.iou_thresholds[t];
      if (iou == 0.5 || iou == 0.75) ob[iou == 0.5 ? "AP50" : "AP75"] = Coco(CategoryApAt(k, t));
    }
    ob["AR100"] = Coco(CategoryAr(k));
    objects[std::to_string(k.category)] = ob;
  }
  j["objects"] = objects;
  return j.dump(2) + "\n";
}

std::string MaskInstancesCsv(const MaskEvalScores& s) {
  std::ostringstream csv;
  csv << "scene_id,im_id,gt_id,obj_id,visib_fract,gt_pixels,pred_pixels,intersection,iou,iou_above_0.7,pred,score\n";
  for (const MaskInstanceScore& r : s.instances)
    csv << r.scene_id << ',' << r.im_id << ',' << r.gt_id << ',' << r.obj_id << ',' << FormatDouble(r.visib_fract) << ','
        << r.gt_pixels << ',' << r.pred_pixels << ',' << r.intersection << ',' << FormatDouble(r.iou) << ','
        << (r.iou > 0.7 ? 1 : 0) << ',' << r.det << ',' << (r.det >= 0 ? FormatDouble(r.score) : "") << '\n';
  return csv.str();
}

}  // namespace gtforge
