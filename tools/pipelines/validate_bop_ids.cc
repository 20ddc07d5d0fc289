// validate, BOP: ids across a scene's files: scene_gt against scene_camera, scene_gt_info, the
// rgb / depth images and the masks (missing entries and files are errors, files without an
// annotation warnings), and every obj_id against models/ and models_info.json.
#include <set>

#include "formats/dataset_paths.h"
#include "tools/pipelines/validate_bop.h"

namespace gtforge {

namespace fs = std::filesystem;

namespace {

std::set<std::string> FileNames(const fs::path& dir) {
  std::set<std::string> out;
  std::error_code ec;
  for (const auto& e : fs::directory_iterator(dir, ec))
    if (e.is_regular_file()) out.insert(e.path().filename().string());
  return out;
}

Finding IdFinding(const std::string& file, const BopSceneOnDisk& s, int im_id, const std::string& message,
                  Severity severity = Severity::kError) {
  Finding f = MakeFinding("ids", file, message, severity);
  f.scene_id = s.scene_id, f.im_id = im_id;
  return f;
}

// Ids across scene_gt, scene_gt_info, scene_camera, the image files and the masks of a scene.
}  // namespace

void CheckSceneIds(const BopOnDisk& d, BopSceneOnDisk& s, const std::set<int>& known_objects, FindingSink& sink) {
  const DatasetPaths paths(d.root, d.layout);
  const std::string gt_file = RelPath(d, paths.SceneGtPath(s.dir)), cam_file = RelPath(d, paths.SceneCameraPath(s.dir));
  const std::string info_file = RelPath(d, paths.SceneGtInfoPath(s.dir));
  const std::set<std::string> rgb = FileNames(s.dir / "rgb"), depth = FileNames(s.dir / "depth"),
                              mask = FileNames(s.dir / "mask"), visib = FileNames(s.dir / "mask_visib");
  s.has_depth = fs::is_directory(s.dir / "depth");
  s.has_masks = fs::is_directory(s.dir / "mask") && fs::is_directory(s.dir / "mask_visib");
  std::set<std::string> expected_rgb, expected_masks;
  for (const auto& [im_id, poses] : s.gt) {
    sink.Items("ids");
    const std::string stem = paths.ImageStem(im_id);
    if (!s.camera.count(im_id))
      sink.Add(IdFinding(cam_file, s, im_id, "no entry for im_id " + std::to_string(im_id) + " of " + gt_file));
    if (s.gt_info) {
      auto it = s.gt_info->find(im_id);
      if (it == s.gt_info->end())
        sink.Add(IdFinding(info_file, s, im_id, "no entry for im_id " + std::to_string(im_id) + " of " + gt_file));
      else if (it->second.size() != poses.size())
        sink.Add(IdFinding(info_file, s, im_id, "\"" + std::to_string(im_id) + "\" has " + std::to_string(it->second.size()) +
                                                    " entries, " + gt_file + " has " + std::to_string(poses.size())));
    }
    if (rgb.count(stem + ".png")) s.rgb_ext[im_id] = "png";
    else if (rgb.count(stem + ".jpg")) s.rgb_ext[im_id] = "jpg";
    else
      sink.Add(IdFinding(RelPath(d, s.dir / "rgb" / (stem + ".png")), s, im_id,
                         "missing: im_id " + std::to_string(im_id) + " of " + gt_file + " has no rgb image (.png or .jpg)"));
    expected_rgb.insert(stem + ".png"), expected_rgb.insert(stem + ".jpg");
    if (s.has_depth && !depth.count(stem + ".png"))
      sink.Add(IdFinding(RelPath(d, paths.DepthPath(s.dir, im_id)), s, im_id,
                         "missing: im_id " + std::to_string(im_id) + " of " + gt_file + " has no depth image"));
    for (size_t g = 0; g < poses.size(); ++g) {
      const int gt_id = static_cast<int>(g);
      if (!known_objects.count(poses[g].obj_id)) {
        Finding f = IdFinding(gt_file, s, im_id, "obj_id " + std::to_string(poses[g].obj_id) +
                                                     " has no model (models/obj_*.ply) or no models_info entry");
        f.gt_id = gt_id, f.obj_id = poses[g].obj_id;
        sink.Add(std::move(f));
      }
      if (!s.has_masks) continue;
      const std::string name = paths.MaskPath(s.dir, im_id, gt_id).filename().string();
      expected_masks.insert(name);
      for (const auto& [folder, files] : {std::pair<const char*, const std::set<std::string>*>{"mask", &mask}, {"mask_visib", &visib}}) {
        if (files->count(name)) continue;
        Finding f = IdFinding(RelPath(d, s.dir / folder / name), s, im_id, std::string("missing: gt ") + std::to_string(gt_id) +
                                                                            " of " + gt_file + " has no " + folder + " file");
        f.gt_id = gt_id, f.obj_id = poses[g].obj_id;
        sink.Add(std::move(f));
      }
    }
  }
  if (s.gt_info) {
    for (const auto& [im_id, infos] : *s.gt_info)
      if (!s.gt.count(im_id))
        sink.Add(IdFinding(info_file, s, im_id, "im_id " + std::to_string(im_id) + " is not in " + gt_file));
  }
  for (const auto& [im_id, cam] : s.camera)
    if (!s.gt.count(im_id))
      sink.Add(IdFinding(cam_file, s, im_id, "im_id " + std::to_string(im_id) + " has a camera but no " + gt_file + " entry",
                         Severity::kWarning));
  for (const std::string& f : rgb)
    if (!expected_rgb.count(f))
      sink.Add(IdFinding(RelPath(d, s.dir / "rgb" / f), s, -1, "image without a " + gt_file + " entry", Severity::kWarning));
  if (s.has_masks) {
    for (const auto& [folder, files] : {std::pair<const char*, const std::set<std::string>*>{"mask", &mask}, {"mask_visib", &visib}})
      for (const std::string& f : *files)
        if (!expected_masks.count(f))
          sink.Add(IdFinding(RelPath(d, s.dir / folder / f), s, -1, "mask without a " + gt_file + " entry", Severity::kWarning));
  } else {
    sink.Add(IdFinding(RelPath(d, s.dir), s, -1, "no mask/ and mask_visib/ folders: mask, gt_info and pose-mask checks skipped",
                       Severity::kWarning));
  }
}


}  // namespace gtforge
