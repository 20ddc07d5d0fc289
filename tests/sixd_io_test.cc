// SIXD 2017 YAML files and dataset paths of both layouts.
#include "formats/sixd_io.h"

#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <filesystem>
#include <random>
#include <stdexcept>
#include <string>

#include "formats/atomic_file.h"
#include "formats/bop_io.h"
#include "formats/dataset_paths.h"
#include "tests/test_util.h"

namespace gtforge {
namespace {

namespace fs = std::filesystem;
using testing::TempDir;

template <typename F>
std::string ErrorOf(F f) {
  try {
    f();
  } catch (const std::runtime_error& e) {
    return e.what();
  }
  ADD_FAILURE() << "no std::runtime_error thrown";
  return "";
}

Rigid3 RandomPose(std::mt19937& rng) {
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  Eigen::Quaterniond q(u(rng), u(rng), u(rng), u(rng));
  q.normalize();
  return Rigid3(q.toRotationMatrix(), Eigen::Vector3d(u(rng) * 0.3, u(rng) * 0.3, 0.5 + u(rng) * 0.2));
}

void ExpectPoseNear(const Rigid3& a, const Rigid3& b) {
  EXPECT_LT((a.rotation - b.rotation).cwiseAbs().maxCoeff(), 1e-12);
  EXPECT_LT((a.translation - b.translation).cwiseAbs().maxCoeff(), 1e-12);
}

TEST(SixdIo, CameraRoundTripAndText) {
  TempDir dir;
  BopCamera cam;
  cam.camera = PinholeCamera{572.4114, 573.57043, 325.2611, 242.04899, 640, 480};
  WriteSixdCamera(dir / "camera.yml", cam);
  EXPECT_EQ(ReadFileBytes(dir / "camera.yml"),
            "{cx: 325.2611, cy: 242.04899, depth_scale: 1.0, fx: 572.4114, fy: 573.57043, height: 480, "
            "width: 640}\n");
  const BopCamera back = ReadSixdCamera(dir / "camera.yml");
  EXPECT_EQ(back.camera.fx, cam.camera.fx);
  EXPECT_EQ(back.camera.cy, cam.camera.cy);
  EXPECT_EQ(back.camera.width, 640);
  EXPECT_EQ(back.camera.height, 480);
  EXPECT_EQ(back.depth_scale, 1.0);
}

TEST(SixdIo, InfoRoundTrip) {
  TempDir dir;
  std::mt19937 rng(8);
  std::map<int, FrameCamera> cams;
  for (int im_id : {0, 1, 12}) {
    FrameCamera f;
    f.K = PinholeCamera{1075.65, 1073.90, 367.06, 247.72, 720, 540}.K();
    f.depth_scale = im_id == 1 ? 0.1 : 1.0;
    if (im_id != 1) f.cam_from_world = RandomPose(rng);
    cams[im_id] = f;
  }
  const fs::path path = dir / "test" / "01" / "info.yml";
  WriteSixdInfo(path, cams);
  const auto back = ReadSixdInfo(path);
  ASSERT_EQ(back.size(), 3u);
  for (const auto& [im_id, f] : cams) {
    EXPECT_LT((back.at(im_id).K - f.K).cwiseAbs().maxCoeff(), 1e-12);
    EXPECT_EQ(back.at(im_id).depth_scale, f.depth_scale);
    ASSERT_EQ(back.at(im_id).cam_from_world.has_value(), f.cam_from_world.has_value());
    if (f.cam_from_world) ExpectPoseNear(*back.at(im_id).cam_from_world, *f.cam_from_world);
  }
  const std::string text = ReadFileBytes(path);
  EXPECT_NE(text.find("1:\n  cam_K: [1075.65, 0.0, 367.06, 0.0, 1073.9, 247.72, 0.0, 0.0, 1.0]\n"
                      "  depth_scale: 0.1\n12:\n"),
            std::string::npos)
      << text;
}

TEST(SixdIo, GtRoundTripPinnedTextAndObjBb) {
  TempDir dir;
  Eigen::Matrix3d flip;
  flip << 1, 0, 0, 0, -1, 0, 0, 0, -1;
  std::map<int, std::vector<GtPose>> gt{{0, {{1, Rigid3(flip, Eigen::Vector3d(0.125, -0.25, 1.5))},
                                              {12, Rigid3(flip, Eigen::Vector3d(0, 0, 1))}}},
                                         {3, {}}};
  GtInfo a, b;
  a.bbox_obj = {244, 150, 44, 58};
  a.bbox_visib = {250, 150, 38, 58};
  b.bbox_obj = {-5, 10, 20, 30};
  const fs::path path = dir / "gt.yml";
  WriteSixdGt(path, gt, {{0, {a, b}}});
  EXPECT_EQ(ReadFileBytes(path),
            "0:\n"
            "- cam_R_m2c: [1.0, 0.0, 0.0, 0.0, -1.0, 0.0, 0.0, 0.0, -1.0]\n"
            "  cam_t_m2c: [125.0, -250.0, 1500.0]\n"
            "  obj_bb: [244, 150, 44, 58]\n"
            "  obj_id: 1\n"
            "- cam_R_m2c: [1.0, 0.0, 0.0, 0.0, -1.0, 0.0, 0.0, 0.0, -1.0]\n"
            "  cam_t_m2c: [0.0, 0.0, 1000.0]\n"
            "  obj_bb: [-5, 10, 20, 30]\n"
            "  obj_id: 12\n"
            "3: []\n");
  const SixdGt back = ReadSixdGt(path);
  ASSERT_EQ(back.poses.size(), 2u);
  ASSERT_EQ(back.poses.at(0).size(), 2u);
  EXPECT_EQ(back.poses.at(0)[1].obj_id, 12);
  ExpectPoseNear(back.poses.at(0)[0].cam_from_model, gt[0][0].cam_from_model);
  EXPECT_EQ(back.obj_bb.at(0)[0], a.bbox_obj);
  EXPECT_EQ(back.obj_bb.at(0)[1], b.bbox_obj);
  EXPECT_TRUE(back.poses.at(3).empty());

  // Random poses survive exactly enough; no gt_info gives -1 boxes.
  std::mt19937 rng(9);
  std::map<int, std::vector<GtPose>> many;
  for (int i = 0; i < 20; ++i) many[i * 7].push_back({i % 5 + 1, RandomPose(rng)});
  WriteSixdGt(path, many, {});
  const SixdGt mb = ReadSixdGt(path);
  for (const auto& [im_id, poses] : many) {
    ExpectPoseNear(mb.poses.at(im_id)[0].cam_from_model, poses[0].cam_from_model);
    EXPECT_EQ(mb.obj_bb.at(im_id)[0], (std::array<int, 4>{-1, -1, -1, -1}));
  }
  EXPECT_THROW(WriteSixdGt(path, gt, {{0, {a}}}), std::invalid_argument);
}

TEST(SixdIo, ModelsInfoRoundTrip) {
  TempDir dir;
  ModelInfo m;
  m.diameter = 0.10209865663;
  m.min = Eigen::Vector3d(-0.0379343, -0.0387996, -0.0458845);
  m.size = Eigen::Vector3d(0.0758686, 0.0775992, 0.091769);
  const fs::path path = dir / "models" / "models_info.yml";
  WriteSixdModelsInfo(path, {{1, m}, {2, m}});
  const std::string text = ReadFileBytes(path);
  EXPECT_EQ(text.rfind("1: {diameter: 102.0986566", 0), 0u) << text;
  const auto back = ReadSixdModelsInfo(path);
  ASSERT_EQ(back.size(), 2u);
  EXPECT_NEAR(back.at(2).diameter, m.diameter, 1e-15);
  EXPECT_LT((back.at(1).min - m.min).cwiseAbs().maxCoeff(), 1e-15);
  EXPECT_LT((back.at(1).size - m.size).cwiseAbs().maxCoeff(), 1e-15);
}

// Files as sixd_toolkit's yaml.dump wrote them ("%.8f" floats, view_level, comments).
TEST(SixdIo, ReadsSixdToolkitStyleFiles) {
  TempDir dir;
  WriteFileAtomic(dir / "gt.yml",
                  "0:\n"
                  "- cam_R_m2c: [0.09630630, 0.99404401, 0.05100790, 0.57332098, -0.01350810, -0.81922001, "
                  "-0.81365103, 0.10803000, -0.57125300]\n"
                  "  cam_t_m2c: [-105.35775150, -117.52119142, 1014.87701320]\n"
                  "  obj_bb: [244, 150, 44, 58]\n"
                  "  obj_id: 1\n"
                  "\n"
                  "# a comment\n"
                  "1:\n"
                  "  - obj_id: 2\n"
                  "    cam_R_m2c: [1.0, 0.0, 0.0,\n"
                  "      0.0, 1.0, 0.0, 0.0, 0.0, 1.0]\n"
                  "    cam_t_m2c: [1.0e+01, 0, 5e2]\n"
                  "    obj_bb: [0, 0, 1, 1]\n");
  const SixdGt gt = ReadSixdGt(dir / "gt.yml");
  ASSERT_EQ(gt.poses.size(), 2u);
  EXPECT_DOUBLE_EQ(gt.poses.at(0)[0].cam_from_model.rotation(2, 1), 0.10803);
  EXPECT_NEAR(gt.poses.at(0)[0].cam_from_model.translation.z(), 1.0148770132, 1e-15);
  EXPECT_EQ(gt.obj_bb.at(0)[0], (std::array<int, 4>{244, 150, 44, 58}));
  EXPECT_EQ(gt.poses.at(1)[0].obj_id, 2);
  EXPECT_DOUBLE_EQ(gt.poses.at(1)[0].cam_from_model.translation.x(), 0.01);
  EXPECT_DOUBLE_EQ(gt.poses.at(1)[0].cam_from_model.translation.z(), 0.5);

  WriteFileAtomic(dir / "info.yml",
                  "0:\n  cam_K: [572.41140000, 0.00000000, 325.26110000, 0.00000000, 573.57043000, "
                  "242.04899000, 0.00000000, 0.00000000, 1.00000000]\n  depth_scale: 1.0\n  view_level: 0\n"
                  "1:\n  cam_K: [572.4114, 0.0, 325.2611, 0.0, 573.57043, 242.04899, 0.0, 0.0, 1.0]\n");
  const auto info = ReadSixdInfo(dir / "info.yml");
  ASSERT_EQ(info.size(), 2u);
  EXPECT_DOUBLE_EQ(info.at(0).K(0, 2), 325.2611);
  EXPECT_EQ(info.at(1).depth_scale, 1.0);

  WriteFileAtomic(dir / "models_info.yml",
                  "1: {diameter: 102.09865663, min_x: -37.93430000, min_y: -38.79960000, min_z: -45.88450000, "
                  "size_x: 75.86860000, size_y: 77.59920000, size_z: 91.76900000}\n"
                  "2: {diameter: 247.50624233, min_x: -107.83500000, min_y: -60.92790000, min_z: -109.70500000, "
                  "size_x: 215.67000000, size_y: 121.85570000, size_z: 219.41000000}\n");
  const auto models = ReadSixdModelsInfo(dir / "models_info.yml");
  ASSERT_EQ(models.size(), 2u);
  EXPECT_DOUBLE_EQ(models.at(2).size.y(), 0.1218557);
}

TEST(SixdIo, ErrorsNameFileLineAndKey) {
  TempDir dir;
  const fs::path gt = dir / "gt.yml";
  WriteFileAtomic(gt, "0:\n- cam_R_m2c: [1, 0, 0, 0, 1, 0, 0, 0]\n  cam_t_m2c: [0, 0, 1]\n  obj_bb: [0, 0, 1, 1]\n"
                      "  obj_id: 1\n");
  std::string msg = ErrorOf([&] { ReadSixdGt(gt); });
  EXPECT_NE(msg.find("gt.yml: \"0\"[0].cam_R_m2c: expected 9 numbers, got 8"), std::string::npos) << msg;

  WriteFileAtomic(gt, "0:\n- cam_R_m2c: [1, 0, 0, 0, 1, 0, 0, 0, 1]\n    cam_t_m2c: [0, 0, 1]\n");
  msg = ErrorOf([&] { ReadSixdGt(gt); });
  EXPECT_NE(msg.find("gt.yml:3: end of map not found"), std::string::npos) << msg;  // yaml-cpp's words

  WriteFileAtomic(gt, "0:\n- cam_R_m2c: [1, 0, 0\n");
  msg = ErrorOf([&] { ReadSixdGt(gt); });
  EXPECT_NE(msg.find("gt.yml:3: end of sequence flow not found"), std::string::npos) << msg;

  WriteFileAtomic(gt, "x1:\n- obj_id: 1\n");
  msg = ErrorOf([&] { ReadSixdGt(gt); });
  EXPECT_NE(msg.find("key \"x1\""), std::string::npos) << msg;

  WriteFileAtomic(gt, "0:\n- obj_id: 1\n  obj_id: 2\n");
  msg = ErrorOf([&] { ReadSixdGt(gt); });
  EXPECT_NE(msg.find("gt.yml:3: duplicate key \"obj_id\""), std::string::npos) << msg;

  msg = ErrorOf([&] { ReadSixdInfo(dir / "absent" / "info.yml"); });
  EXPECT_NE(msg.find("absent/info.yml: file not found"), std::string::npos) << msg;

  WriteFileAtomic(dir / "camera.yml", "{cx: 1, cy: 1, fx: abc, fy: 1, height: 1, width: 1}\n");
  msg = ErrorOf([&] { ReadSixdCamera(dir / "camera.yml"); });
  EXPECT_NE(msg.find("camera.yml: fx: expected a number, got \"abc\""), std::string::npos) << msg;
}

TEST(SixdIo, YamlNumbersAlwaysReadAsFloats) {
  EXPECT_EQ(SixdYamlFloat(1.0), "1.0");
  EXPECT_EQ(SixdYamlFloat(1e-05), "1.0e-05");
  EXPECT_EQ(SixdYamlFloat(2.5e-07), "2.5e-07");
  EXPECT_EQ(SixdYamlFloat(-0.25), "-0.25");
  const nlohmann::json j = ParseSixdYaml("a: [1.0e-05, 3, -2, x y]\nb: {c: []}\n", "t.yml");
  EXPECT_TRUE(j["a"][0].is_number_float());
  EXPECT_TRUE(j["a"][1].is_number_integer());
  EXPECT_EQ(j["a"][2].get<int>(), -2);
  EXPECT_EQ(j["a"][3], "x y");
  EXPECT_TRUE(j["b"]["c"].is_array());
  EXPECT_EQ(ParseSixdYaml("{}\n", "t.yml"), nlohmann::json::object());
}

TEST(DatasetPaths, BopLayout) {
  const DatasetPaths p("/data/lm", DatasetLayout::kBop);
  const fs::path scene = p.SceneDir("test", 2);
  EXPECT_EQ(scene, fs::path("/data/lm/test/000002"));
  EXPECT_EQ(p.CameraPath(), fs::path("/data/lm/camera.json"));
  EXPECT_EQ(p.ModelsInfoPath(), fs::path("/data/lm/models/models_info.json"));
  EXPECT_EQ(p.ModelPath(1), fs::path("/data/lm/models/obj_000001.ply"));
  EXPECT_EQ(p.TestTargetsPath(), fs::path("/data/lm/test_targets_bop19.json"));
  EXPECT_EQ(p.RgbPath(scene, 12), scene / "rgb/000012.png");
  EXPECT_EQ(p.RgbPath(scene, 12, "jpg"), scene / "rgb/000012.jpg");
  EXPECT_EQ(p.DepthPath(scene, 12), scene / "depth/000012.png");
  EXPECT_EQ(p.MaskPath(scene, 12, 3), scene / "mask/000012_000003.png");
  EXPECT_EQ(p.MaskVisibPath(scene, 12, 3), scene / "mask_visib/000012_000003.png");
  EXPECT_EQ(p.SceneCameraPath(scene), scene / "scene_camera.json");
  EXPECT_EQ(p.SceneGtPath(scene), scene / "scene_gt.json");
  EXPECT_EQ(p.SceneGtInfoPath(scene), scene / "scene_gt_info.json");
  EXPECT_EQ(DatasetPaths().SceneDir("train_pbr", 0), fs::path("train_pbr/000000"));
  EXPECT_THROW(p.ModelPath(-1), std::invalid_argument);
}

TEST(DatasetPaths, SixdLayout) {
  const DatasetPaths p("/data/hinterstoisser", DatasetLayout::kSixd);
  const fs::path scene = p.SceneDir("test", 1);
  EXPECT_EQ(scene, fs::path("/data/hinterstoisser/test/01"));
  EXPECT_EQ(p.CameraPath(), fs::path("/data/hinterstoisser/camera.yml"));
  EXPECT_EQ(p.ModelsInfoPath(), fs::path("/data/hinterstoisser/models/models_info.yml"));
  EXPECT_EQ(p.ModelPath(1), fs::path("/data/hinterstoisser/models/obj_01.ply"));
  EXPECT_TRUE(p.TestTargetsPath().empty());
  EXPECT_EQ(p.RgbPath(scene, 12), scene / "rgb/0012.png");
  EXPECT_EQ(p.DepthPath(scene, 12345), scene / "depth/12345.png");
  EXPECT_EQ(p.MaskPath(scene, 12, 3), scene / "mask/0012_03.png");
  EXPECT_EQ(p.MaskVisibPath(scene, 12, 3), scene / "mask_visib/0012_03.png");
  EXPECT_EQ(p.SceneCameraPath(scene), scene / "info.yml");
  EXPECT_EQ(p.SceneGtPath(scene), scene / "gt.yml");
  EXPECT_TRUE(p.SceneGtInfoPath(scene).empty());
  EXPECT_EQ(p.ImageStem(7), "0007");
  EXPECT_EQ(DatasetPaths("", DatasetLayout::kBop).ImageStem(7), "000007");
}

TEST(DatasetPaths, LayoutWritersRoundTrip) {
  for (DatasetLayout layout : {DatasetLayout::kBop, DatasetLayout::kSixd}) {
    TempDir dir;
    const DatasetPaths p(dir.path(), layout);
    std::mt19937 rng(10);
    BopScene scene;
    scene.scene_id = 3;
    FrameCamera f;
    f.K = PinholeCamera{600, 600, 320, 240, 640, 480}.K();
    f.cam_from_world = RandomPose(rng);
    scene.camera[0] = f;
    scene.gt[0] = {{5, RandomPose(rng)}};
    GtInfo g;
    g.bbox_obj = {1, 2, 3, 4};
    scene.gt_info[0] = {g};
    const fs::path scene_dir = p.SceneDir("test", 3);
    WriteSceneFiles(p, scene_dir, scene);
    BopCamera cam;
    cam.camera = PinholeCamera{600, 600, 320, 240, 640, 480};
    ModelInfo m;
    m.diameter = 0.1;
    WriteDatasetFiles(p, cam, {{5, m}}, {{3, 0, 5, 1}});
    EXPECT_TRUE(fs::exists(p.CameraPath()));
    EXPECT_TRUE(fs::exists(p.ModelsInfoPath()));
    EXPECT_TRUE(fs::exists(p.SceneCameraPath(scene_dir)));
    EXPECT_TRUE(fs::exists(p.SceneGtPath(scene_dir)));
    if (layout == DatasetLayout::kBop) {
      EXPECT_TRUE(fs::exists(p.TestTargetsPath()));
      const BopScene back = ReadBopSceneFolder(scene_dir);
      EXPECT_EQ(back.scene_id, 3);
      EXPECT_EQ(back.gt_info.at(0)[0].bbox_obj, g.bbox_obj);
      ExpectPoseNear(back.gt.at(0)[0].cam_from_model, scene.gt[0][0].cam_from_model);
    } else {
      const SixdGt back = ReadSixdGt(p.SceneGtPath(scene_dir));
      EXPECT_EQ(back.obj_bb.at(0)[0], g.bbox_obj);
      ExpectPoseNear(back.poses.at(0)[0].cam_from_model, scene.gt[0][0].cam_from_model);
      EXPECT_NEAR(ReadSixdModelsInfo(p.ModelsInfoPath()).at(5).diameter, 0.1, 1e-15);
    }
    EXPECT_EQ(testing::CountFiles(dir.path()), layout == DatasetLayout::kBop ? 6 : 4);
  }
}

}  // namespace
}  // namespace gtforge
