#include "tools/pipelines/eval_mask.h"

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <set>

#include "formats/atomic_file.h"
#include "formats/output_folder.h"
#include "formats/pr_curve_png.h"
#include "libdata/parallel.h"

namespace gtforge {

namespace {

// The prediction of each GT of one image and object: PNGs by name, scored masks by
// AssignDetectionsToGts over all of them.
std::vector<int> PredictionOfGts(const MaskEvalImage& im, const std::vector<int>& gts, const std::vector<int>& dets,
                                 bool png) {
  std::vector<int> out(gts.size(), -1);
  if (png) {
    for (size_t g = 0; g < gts.size(); ++g) out[g] = im.gts[gts[g]].png_det;
    return out;
  }
  std::vector<std::vector<double>> ious(dets.size(), std::vector<double>(gts.size()));
  std::vector<double> scores;
  for (size_t d = 0; d < dets.size(); ++d) {
    const MaskEvalDetection& det = im.dets[dets[d]];
    scores.push_back(det.score);
    for (size_t g = 0; g < gts.size(); ++g) {
      const MaskEvalGt& gt = im.gts[gts[g]];
      ious[d][g] = RleIou(det.mask, det.area, gt.mask, gt.area);
    }
  }
  const std::vector<int> assigned = AssignDetectionsToGts(ious, scores, gts.size());
  for (size_t g = 0; g < gts.size(); ++g) out[g] = assigned[g] < 0 ? -1 : dets[assigned[g]];
  return out;
}

}  // namespace

namespace {

// One image's COCOeval cells (one per object with GT or detections) and target instances.
struct ImageScores {
  std::vector<CocoEvalCell> cells;
  std::vector<MaskInstanceScore> instances;  // by gt_id
};

ImageScores ScoreImage(const MaskEvalImage& im, int image_index, bool png) {
  ImageScores out;
  std::map<int, std::pair<std::vector<int>, std::vector<int>>> by_obj;  // obj -> (gts, dets)
  for (size_t g = 0; g < im.gts.size(); ++g) by_obj[im.gts[g].obj_id].first.push_back(static_cast<int>(g));
  for (size_t d = 0; d < im.dets.size(); ++d) by_obj[im.dets[d].obj_id].second.push_back(static_cast<int>(d));
  for (const auto& [obj, members] : by_obj) {
    const auto& [gts, dets] = members;
    CocoEvalCell cell;
    cell.image = image_index;
    cell.category = obj;
    for (int g : gts)
      if (im.gts[g].area >= 1) cell.gts.push_back({&im.gts[g].mask, im.gts[g].area});  // bop_toolkit skips empty GT
    for (int d : dets) {
      cell.dts.push_back({&im.dets[d].mask, im.dets[d].area});
      cell.dt_scores.push_back(im.dets[d].score);
    }
    out.cells.push_back(std::move(cell));

    const std::vector<int> pred = PredictionOfGts(im, gts, dets, png);
    for (size_t k = 0; k < gts.size(); ++k) {
      const MaskEvalGt& g = im.gts[gts[k]];
      if (!g.target) continue;
      MaskInstanceScore r;
      r.scene_id = im.scene_id;
      r.im_id = im.im_id;
      r.gt_id = g.gt_id;
      r.obj_id = g.obj_id;
      r.visib_fract = g.visib_fract;
      r.gt_pixels = g.area;
      if (pred[k] >= 0) {
        const MaskEvalDetection& d = im.dets[pred[k]];
        r.pred_pixels = d.area;
        r.intersection = RleIntersection(g.mask, d.mask);
        r.iou = RleIou(g.mask, g.area, d.mask, d.area);
        r.det = d.source;
        r.score = d.score;
      }
      out.instances.push_back(r);
    }
  }
  std::sort(out.instances.begin(), out.instances.end(),
            [](const MaskInstanceScore& a, const MaskInstanceScore& b) { return a.gt_id < b.gt_id; });
  return out;
}

}  // namespace

MaskEvalScores ScoreMaskEval(const MaskEvalInputs& in, int threads, const CocoEvalParams& params) {
  std::vector<ImageScores> images(in.images.size());
  ParallelFor(static_cast<int>(in.images.size()), threads,
              [&](int i) { images[i] = ScoreImage(in.images[i], i, in.pred_format == "png"); });
  MaskEvalScores s;
  std::vector<CocoEvalCell> cells;
  std::map<int, std::vector<double>> object_ious;
  std::vector<double> all_ious;
  for (ImageScores& im : images) {  // merged in image order: the same for any thread count
    for (CocoEvalCell& c : im.cells) {
      s.coco_gts += static_cast<long long>(c.gts.size());
      s.coco_dets += static_cast<long long>(c.dts.size());
      cells.push_back(std::move(c));
    }
    for (const MaskInstanceScore& r : im.instances) {
      object_ious[r.obj_id].push_back(r.iou);
      all_ious.push_back(r.iou);
      s.instances.push_back(r);
    }
  }
  for (const auto& [obj, ious] : object_ious) s.object_iou[obj] = SummarizeIous(ious);
  s.all_iou = SummarizeIous(all_ious);
  s.coco = EvaluateCocoMasks(cells, in.obj_ids, params, threads);
  return s;
}

EvalMaskReport RunEvalMask(const EvalMaskOptions& o, ProgressReporter& progress) {
  StagedParts staged(o.output, {"scores.json", "instances.csv", "pr_curve_iou0.50.png", "pr_curve_iou0.75.png"},
                     o.overwrite);  // checked before any work
  EvalMaskReport r;
  r.inputs = ReadMaskEvalInputs(o.dataset, o.split, o.pred, o.targets, o.threads, progress);
  const auto start = std::chrono::steady_clock::now();
  r.scores = ScoreMaskEval(r.inputs, o.threads);
  r.score_seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();

  WriteFileAtomic(staged.path("scores.json"), MaskScoresJson(r, o));
  WriteFileAtomic(staged.path("instances.csv"), MaskInstancesCsv(r.scores));
  const CocoMaskScores& c = r.scores.coco;
  for (size_t t = 0; t < c.params.iou_thresholds.size(); ++t) {
    const double iou = c.params.iou_thresholds[t];
    if (iou != 0.5 && iou != 0.75) continue;
    std::vector<PrCurve> curves;
    std::vector<double> mean(c.params.rec_thresholds.size(), 0.0);
    int valid = 0;
    for (const CocoCategoryScores& k : c.categories) {
      if (k.num_gt == 0) continue;
      char value[32];
      std::snprintf(value, sizeof value, "AP %.1f", 100 * CategoryApAt(k, t));
      curves.push_back({"obj " + std::to_string(k.category), value, c.params.rec_thresholds, k.precision[t]});
      for (size_t i = 0; i < mean.size(); ++i) mean[i] += k.precision[t][i];
      ++valid;
    }
    if (valid > 1) {
      double ap = 0;
      for (double& q : mean) ap += (q /= valid) / static_cast<double>(mean.size());
      char value[32];
      std::snprintf(value, sizeof value, "AP %.1f", 100 * ap);
      curves.push_back({"mean", value, c.params.rec_thresholds, mean});
    }
    char name[32], title[96];
    std::snprintf(name, sizeof name, "pr_curve_iou%.2f.png", iou);
    std::snprintf(title, sizeof title, "mask precision vs recall at IoU %.2f (COCOeval, 101 recall points)", iou);
    WriteFileAtomic(staged.path(name), EncodePrCurvePng(title, curves));
    ++r.plots;
  }
  staged.Commit();
  return r;
}

}  // namespace gtforge
