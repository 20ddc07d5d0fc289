#include "tools/pipelines/eval_mask_inputs.h"

#include <map>
#include <set>
#include <stdexcept>
#include <tuple>

#include "formats/bop_io.h"
#include "formats/coco_results_io.h"
#include "formats/dataset_paths.h"
#include "formats/image_io.h"
#include "libdata/bop_checks.h"
#include "libdata/parallel.h"
#include "tools/pipelines/eval_targets.h"

namespace gtforge {

namespace fs = std::filesystem;

namespace {

using ImageKey = std::pair<int, int>;  // scene_id, im_id

bool AllDigits(const std::string& s) {
  return !s.empty() && s.size() <= 9 && s.find_first_not_of("0123456789") == std::string::npos;
}

// The PNGs of a prediction folder: (scene, im, gt) -> file, each checked against the split.
// `gt_counts`: the GT count of each target image, -1 for the other images read (not checked).
// PNGs of a split scene that no target names (its scene_gt.json not read) are `skipped`.
std::map<std::tuple<int, int, int>, fs::path> ListPredictionPngs(const fs::path& pred, const std::string& split,
                                                                 const std::map<ImageKey, int>& gt_counts,
                                                                 const std::set<int>& unread_scenes, long long& skipped) {
  std::map<std::tuple<int, int, int>, fs::path> out;
  for (const auto& scene : fs::directory_iterator(pred)) {
    const fs::path visib = scene.path() / "mask_visib";
    if (!scene.is_directory() || !fs::is_directory(visib)) continue;
    const std::string sname = scene.path().filename().string();
    if (!AllDigits(sname)) throw std::runtime_error(scene.path().string() + ": expected a scene folder named by its scene_id");
    const int scene_id = std::stoi(sname);
    for (const auto& f : fs::directory_iterator(visib)) {
      if (unread_scenes.count(scene_id)) {
        ++skipped;
        continue;
      }
      const std::string name = f.path().filename().string();
      const size_t us = name.find('_');
      const std::string stem = f.path().stem().string();
      if (f.path().extension() != ".png" || us == std::string::npos || !AllDigits(stem.substr(0, us)) ||
          !AllDigits(stem.substr(us + 1)))
        throw std::runtime_error(f.path().string() + ": expected a mask named {im_id:06d}_{gt_id:06d}.png");
      const int im_id = std::stoi(stem.substr(0, us)), gt_id = std::stoi(stem.substr(us + 1));
      auto n = gt_counts.find({scene_id, im_id});
      if (n == gt_counts.end())
        throw std::runtime_error(f.path().string() + ": scene " + std::to_string(scene_id) + " image " +
                                 std::to_string(im_id) + " is not in " + split + "'s scene_gt.json");
      if (n->second >= 0 && gt_id >= n->second)
        throw std::runtime_error(f.path().string() + ": gt_id " + std::to_string(gt_id) + " but the image has " +
                                 std::to_string(n->second) + " GT instance(s) in scene_gt.json");
      out[{scene_id, im_id, gt_id}] = f.path();
    }
  }
  return out;
}

}  // namespace

MaskRle ReadMaskPngRle(const fs::path& path, int width, int height) {
  const Image8 m = ReadPng8(path);
  if (m.channels != 1)
    throw std::runtime_error(path.string() + ": expected a single-channel mask, got " + std::to_string(m.channels) + " channels");
  if (m.width != width || m.height != height)
    throw std::runtime_error(path.string() + ": mask is " + std::to_string(m.width) + "x" + std::to_string(m.height) +
                             ", expected the dataset's " + std::to_string(width) + "x" + std::to_string(height));
  const MaskValueCounts c = CountMaskValues(m);
  if (c.other)
    throw std::runtime_error(path.string() + ": pixel (" + std::to_string(c.first_other_x) + ", " +
                             std::to_string(c.first_other_y) + ") is " + std::to_string(c.first_other_value) +
                             ", expected 0 or 255 (" + std::to_string(c.other) + " such pixels)");
  return RleFromRowMajor(m.data.data(), m.width, m.height);
}

MaskEvalInputs ReadMaskEvalInputs(const fs::path& dataset, const std::string& split, const fs::path& pred,
                                  const fs::path& targets_path, int threads, ProgressReporter& progress) {
  const DatasetPaths paths(dataset, DatasetLayout::kBop);
  MaskEvalInputs in;
  const BopCamera camera = ReadBopCamera(paths.CameraPath());
  in.width = camera.camera.width;
  in.height = camera.camera.height;
  for (const auto& [obj_id, info] : ReadModelsInfo(paths.ModelsInfoPath())) in.obj_ids.push_back(obj_id);
  if (!fs::exists(pred)) throw std::runtime_error(pred.string() + ": no such file or folder (--pred)");
  in.pred_format = fs::is_directory(pred) ? "png" : "coco_rle";
  const EvalTargets targets = ReadEvalTargets(paths, split, targets_path);
  in.targets_source = targets.source;

  std::map<ImageKey, int> gt_counts;  // every image of the scenes read
  for (const EvalTargetImage& t : targets.images) gt_counts[{t.scene_id, t.im_id}] = static_cast<int>(t.gt.size());
  for (const ImageKey& k : targets.dataset_images)
    if (!gt_counts.count(k)) gt_counts[k] = -1;

  std::set<int> unread_scenes = targets.split_scenes;  // split scenes that no target names
  for (const ImageKey& k : targets.dataset_images) unread_scenes.erase(k.first);

  std::map<ImageKey, size_t> index;
  for (const EvalTargetImage& t : targets.images) {
    index[{t.scene_id, t.im_id}] = in.images.size();
    MaskEvalImage im;
    im.scene_id = t.scene_id;
    im.im_id = t.im_id;
    const std::vector<char> valid = ValidTargetGts(t);
    for (size_t g = 0; g < t.gt.size(); ++g) {
      MaskEvalGt gt;
      gt.gt_id = static_cast<int>(g);
      gt.obj_id = t.gt[g].obj_id;
      gt.visib_fract = t.visib_fract[g];
      gt.target = valid[g];
      im.gts.push_back(std::move(gt));
    }
    in.images.push_back(std::move(im));
  }

  std::map<std::tuple<int, int, int>, fs::path> pngs;
  if (in.pred_format == "png") {
    pngs = ListPredictionPngs(pred, split, gt_counts, unread_scenes, in.counts.image_not_a_target);
    in.counts.pred_entries = static_cast<long long>(pngs.size()) + in.counts.image_not_a_target;
    if (in.counts.pred_entries == 0)
      throw std::runtime_error(pred.string() + ": no mask PNG found (expected {scene_id:06d}/mask_visib/"
                               "{im_id:06d}_{gt_id:06d}.png below it)");
    for (const auto& [key, file] : pngs)
      if (!index.count({std::get<0>(key), std::get<1>(key)})) ++in.counts.image_not_a_target;
  }

  // GT masks (and PNG predictions), image by image on `threads` threads.
  {
    ProgressTask task(progress, "masks", static_cast<long long>(in.images.size()));
    ParallelFor(static_cast<int>(in.images.size()), threads, [&](int i) {
      MaskEvalImage& im = in.images[i];
      const fs::path dir = paths.SceneDir(split, im.scene_id);
      for (MaskEvalGt& g : im.gts) {
        g.mask = ReadMaskPngRle(paths.MaskVisibPath(dir, im.im_id, g.gt_id), in.width, in.height);
        g.area = RleArea(g.mask);
        if (in.pred_format != "png") continue;
        auto f = pngs.find({im.scene_id, im.im_id, g.gt_id});
        if (f == pngs.end()) continue;
        MaskEvalDetection d;
        d.obj_id = g.obj_id;
        d.source = g.gt_id;
        d.mask = ReadMaskPngRle(f->second, in.width, in.height);
        d.area = RleArea(d.mask);
        if (d.area == 0) continue;
        g.png_det = static_cast<int>(im.dets.size());
        im.dets.push_back(std::move(d));
      }
      task.Advance();
    });
  }
  if (in.pred_format == "png") {
    for (const MaskEvalImage& im : in.images)
      for (const MaskEvalGt& g : im.gts)
        if (!pngs.count({im.scene_id, im.im_id, g.gt_id})) ++in.counts.missing_png;
        else if (g.png_det < 0) ++in.counts.empty_png;
    for (const MaskEvalImage& im : in.images) in.counts.evaluated += static_cast<long long>(im.dets.size());
    return in;
  }

  std::vector<CocoSegmentationResult> results = ReadCocoSegmentationResults(pred);
  in.counts.pred_entries = static_cast<long long>(results.size());
  const std::set<int> objs(in.obj_ids.begin(), in.obj_ids.end());
  std::map<ImageKey, double> time_of_image;
  bool times = !results.empty();
  for (CocoSegmentationResult& r : results) {
    const std::string where = pred.string() + ": [" + std::to_string(r.index) + "]";
    if (!objs.count(r.category_id))
      throw std::runtime_error(where + ".category_id: " + std::to_string(r.category_id) +
                               " is not an object of models_info.json");
    if (r.mask.height != in.height || r.mask.width != in.width)
      throw std::runtime_error(where + ".segmentation.size: [" + std::to_string(r.mask.height) + ", " +
                               std::to_string(r.mask.width) + "], expected the dataset's [height, width] = [" +
                               std::to_string(in.height) + ", " + std::to_string(in.width) + "]");
    if (unread_scenes.count(r.scene_id)) {  // a scene of the split without targets
      ++in.counts.image_not_a_target;
      continue;
    }
    if (!gt_counts.count({r.scene_id, r.image_id}))
      throw std::runtime_error(where + ".image_id: scene_id " + std::to_string(r.scene_id) + " image_id " +
                               std::to_string(r.image_id) + " is not in " + split + "'s scene_gt.json");
    if (r.time < 0) times = false;
    else time_of_image.emplace(ImageKey{r.scene_id, r.image_id}, r.time);
    auto im = index.find({r.scene_id, r.image_id});
    if (im == index.end()) {
      ++in.counts.image_not_a_target;
      continue;
    }
    MaskEvalDetection d;
    d.obj_id = r.category_id;
    d.score = r.score;
    d.source = r.index;
    d.area = RleArea(r.mask);
    d.mask = std::move(r.mask);
    in.images[im->second].dets.push_back(std::move(d));
    ++in.counts.evaluated;
  }
  if (times && !time_of_image.empty()) {
    double sum = 0;
    for (const auto& [key, t] : time_of_image) sum += t;
    in.counts.mean_time_per_image = sum / static_cast<double>(time_of_image.size());
  }
  return in;
}

}  // namespace gtforge
