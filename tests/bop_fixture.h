// A small BOP / SIXD dataset written by the tests themselves, with exact geometry: box-shaped
// objects (convex), so each object's silhouette is exactly the convex hull of its 8 projected
// corners (a pixel centre inside the hull is in the mask). Objects do not overlap, so mask_visib
// equals mask; they stay inside the image, so bbox_obj is the mask's box.
#pragma once

#include <Eigen/Geometry>
#include <algorithm>
#include <filesystem>
#include <vector>

#include "formats/dataset_paths.h"
#include "formats/image_io.h"
#include "formats/npy.h"
#include "formats/ply_writer.h"
#include "libdata/bop.h"
#include "libdata/bop_frame.h"
#include "libdata/mesh.h"

namespace gtforge::testing {

struct BoxObject {
  int obj_id = 1;
  Eigen::Vector3d size{0.06, 0.04, 0.03};  // metres
  Rigid3 cam_from_model;
};

inline std::vector<Eigen::Vector3d> BoxCorners(const Eigen::Vector3d& size) {
  std::vector<Eigen::Vector3d> c;
  for (int i = 0; i < 8; ++i)
    c.push_back(0.5 * Eigen::Vector3d(i & 4 ? size.x() : -size.x(), i & 2 ? size.y() : -size.y(), i & 1 ? size.z() : -size.z()));
  return c;
}

// The exact silhouette (0/1) of a convex box under K.
inline Image8 BoxSilhouette(const PinholeCamera& cam, const BoxObject& o) {
  std::vector<Eigen::Vector2d> p;
  for (const Eigen::Vector3d& c : BoxCorners(o.size)) p.push_back(cam.Project(o.cam_from_model * c));
  std::sort(p.begin(), p.end(), [](const auto& a, const auto& b) { return a.x() < b.x() || (a.x() == b.x() && a.y() < b.y()); });
  auto cross = [](const Eigen::Vector2d& o, const Eigen::Vector2d& a, const Eigen::Vector2d& b) {
    return (a - o).x() * (b - o).y() - (a - o).y() * (b - o).x();
  };
  std::vector<Eigen::Vector2d> hull(16);  // Andrew's monotone chain, counter-clockwise
  int k = 0;
  for (size_t i = 0; i < p.size(); ++i) {
    while (k >= 2 && cross(hull[k - 2], hull[k - 1], p[i]) <= 0) --k;
    hull[k++] = p[i];
  }
  for (int i = static_cast<int>(p.size()) - 2, t = k + 1; i >= 0; --i) {
    while (k >= t && cross(hull[k - 2], hull[k - 1], p[i]) <= 0) --k;
    hull[k++] = p[i];
  }
  hull.resize(k - 1);
  Image8 mask(cam.width, cam.height, 1, 0);
  for (int y = 0; y < cam.height; ++y)
    for (int x = 0; x < cam.width; ++x) {
      bool inside = true;
      for (size_t i = 0; i < hull.size() && inside; ++i)
        inside = cross(hull[i], hull[(i + 1) % hull.size()], Eigen::Vector2d(x, y)) >= 0;
      mask.at(x, y) = inside;
    }
  return mask;
}

inline PinholeCamera FixtureCamera() {
  return PinholeCamera::FromK((Eigen::Matrix3d() << 120, 0, 47.3, 0, 118, 35.8, 0, 0, 1).finished(), 96, 72);
}

// Two boxes per frame, `frames` frames in {split}/{scene 1}; rgb a gradient with the objects
// tinted, depth 600 mm (depth_scale 0.1), models obj_1 / obj_2 PLY in mm.
inline std::vector<std::vector<BoxObject>> WriteBoxDataset(const std::filesystem::path& root, DatasetLayout layout,
                                                          int frames = 2, const std::string& split = "train") {
  namespace fs = std::filesystem;
  const DatasetPaths paths(root, layout);
  const PinholeCamera cam = FixtureCamera();
  BopCamera bc{cam, 1.0};
  std::map<int, ModelInfo> infos;
  std::vector<BoxObject> base(2);
  base[1].obj_id = 2;
  base[1].size = {0.03, 0.05, 0.04};
  for (const BoxObject& o : base) {
    fs::create_directories(paths.ModelsDir());
    WritePly(paths.ModelPath(o.obj_id), MakeBox(o.size.cast<float>()), 1000.0, true);
    ModelInfo mi;
    mi.diameter = o.size.norm();
    mi.min = -o.size / 2;
    mi.size = o.size;
    infos[o.obj_id] = mi;
  }
  WriteDatasetFiles(paths, bc, infos, {});
  const fs::path scene_dir = paths.SceneDir(split, 1);
  for (const char* d : {"rgb", "depth", "mask", "mask_visib"}) fs::create_directories(scene_dir / d);
  BopScene scene;
  scene.scene_id = 1;
  std::vector<std::vector<BoxObject>> all;
  for (int im = 0; im < frames; ++im) {
    std::vector<BoxObject> objs = base;
    objs[0].cam_from_model = Rigid3(Eigen::AngleAxisd(0.4 + 0.3 * im, Eigen::Vector3d(1, 2, 0.5).normalized()).toRotationMatrix(),
                                    {-0.07 + 0.01 * im, -0.01, 0.55});
    objs[1].cam_from_model = Rigid3(Eigen::AngleAxisd(1.1 - 0.2 * im, Eigen::Vector3d(0.3, -1, 1).normalized()).toRotationMatrix(),
                                    {0.08, 0.02 - 0.01 * im, 0.6});
    FrameCamera fc;
    fc.K = cam.K();
    fc.depth_scale = 0.1;
    scene.camera[im] = fc;
    Image8 rgb(cam.width, cam.height, 3);
    for (int y = 0; y < cam.height; ++y)
      for (int x = 0; x < cam.width; ++x) rgb.at(x, y, 0) = x * 2, rgb.at(x, y, 1) = y * 3, rgb.at(x, y, 2) = 40;
    for (size_t g = 0; g < objs.size(); ++g) {
      const Image8 m = BoxSilhouette(cam, objs[g]);
      WriteMaskPng(paths.MaskPath(scene_dir, im, g), m);
      WriteMaskPng(paths.MaskVisibPath(scene_dir, im, g), m);
      GtInfo gi;
      const PixelBox b = MaskBox(m);
      for (int k = 0; k < 4; ++k) gi.bbox_obj[k] = gi.bbox_visib[k] = static_cast<int>(b[k]);
      for (uint8_t v : m.data) gi.px_count_all += v;
      gi.px_count_visib = gi.px_count_valid = gi.px_count_all;
      gi.visib_fract = 1;
      for (int y = 0; y < cam.height; ++y)
        for (int x = 0; x < cam.width; ++x)
          if (m.at(x, y)) rgb.at(x, y, 2) = static_cast<uint8_t>(120 + 80 * g);
      scene.gt[im].push_back({objs[g].obj_id, objs[g].cam_from_model});
      scene.gt_info[im].push_back(gi);
    }
    WritePng(paths.RgbPath(scene_dir, im, "png"), rgb);
    WritePng16(paths.DepthPath(scene_dir, im), Image16(cam.width, cam.height, 1, 6000));
    all.push_back(objs);
  }
  WriteSceneFiles(paths, scene_dir, scene);
  return all;
}

}  // namespace gtforge::testing
