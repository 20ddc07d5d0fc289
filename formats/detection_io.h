// Inputs of `gtforge eval det` (docs/eval_det.md): ground-truth boxes from a VoteNet / mmdet3d
// layout folder of `{scene}_bbox.npy` (or `{scene}_aligned_bbox.npy`) or from one JSON file, and
// predictions from one JSON file or a folder of `{scene}.json`. Labels become the 18 ScanNet
// detection class indices (libdata/scannet_det_classes.h). Errors name the file, scene and field.
#pragma once

#include <filesystem>
#include <map>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "libdata/detection_eval.h"

namespace gtforge {

// How integer labels in JSON are read; names ("chair") are always accepted.
enum class DetIntLabels {
  kClassIndex,  // 0..17, mmdet3d's label order
  kNyu40,       // nyu40 ids 3..39 (as the 7th column of `_bbox.npy`)
};

struct DetGroundTruth {
  std::map<std::string, std::vector<LabeledBox3>> scenes;  // scene name -> boxes
  int ignored_boxes = 0;  // nyu40 ids that are not one of the 18 classes (not evaluated)
};

// A folder of `*_bbox.npy` (M,7 '<f8' or '<f4' rows [cx,cy,cz,dx,dy,dz,nyu40id]) or a JSON file
// `{scene: [{"bbox": [cx,cy,cz,dx,dy,dz], "label": L}]}`. Box keys other than bbox and label are
// ignored with one line per file added to `warnings` (when given) naming them.
DetGroundTruth ReadDetGroundTruth(const std::filesystem::path& path, DetIntLabels int_labels,
                                  std::vector<std::string>* warnings = nullptr);

// A JSON file `{scene: [{"bbox": [...], "label": L, "score": s}]}` or a folder of `{scene}.json`
// files, each a list `[{"bbox", "label", "score"}]`. List order is kept (it breaks score ties).
// Box keys other than bbox, label and score (a typo such as "scores", an extra "yaw") are ignored
// with one line per file added to `warnings` (when given), naming each key, its count and first place.
std::map<std::string, std::vector<ScoredBox3>> ReadDetPredictions(const std::filesystem::path& path,
                                                                  DetIntLabels int_labels,
                                                                  std::vector<std::string>* warnings = nullptr);

// Scenes in name order, each with its GT and predictions. A GT scene without predictions gets
// none; a prediction scene missing from the GT throws (naming it), since that is a mix-up.
std::vector<DetEvalScene> JoinDetScenes(const DetGroundTruth& gt,
                                        const std::map<std::string, std::vector<ScoredBox3>>& pred);

// metrics.json / metrics.csv text for evaluation results (class indices of the 18 classes).
std::string DetMetricsJson(const std::vector<ThresholdDetResult>& results, const nlohmann::json& info);
std::string DetMetricsCsv(const std::vector<ThresholdDetResult>& results);

}  // namespace gtforge
