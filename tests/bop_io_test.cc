// BOP19 JSON / CSV files: round trips, byte-pinned layout, bop_toolkit-style input, errors.
#include "formats/bop_io.h"

#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <filesystem>
#include <random>
#include <stdexcept>
#include <string>

#include "formats/atomic_file.h"
#include "formats/json_reader.h"
#include "tests/test_util.h"

namespace gtforge {
namespace {

namespace fs = std::filesystem;
using testing::ErrorOf;
using testing::HasTempFiles;
using testing::TempDir;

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

void WriteText(const fs::path& path, const std::string& text) { WriteFileAtomic(path, text); }

TEST(BopIo, CameraRoundTrip) {
  TempDir dir;
  BopCamera cam;
  cam.camera = PinholeCamera{572.4114, 573.57043, 325.2611, 242.04899, 640, 480};
  cam.depth_scale = 0.1;
  WriteBopCamera(dir / "camera.json", cam);
  const BopCamera back = ReadBopCamera(dir / "camera.json");
  EXPECT_EQ(back.camera.fx, cam.camera.fx);
  EXPECT_EQ(back.camera.fy, cam.camera.fy);
  EXPECT_EQ(back.camera.cx, cam.camera.cx);
  EXPECT_EQ(back.camera.cy, cam.camera.cy);
  EXPECT_EQ(back.camera.width, 640);
  EXPECT_EQ(back.camera.height, 480);
  EXPECT_EQ(back.depth_scale, 0.1);
  EXPECT_EQ(ReadFileBytes(dir / "camera.json"),
            "{\n  \"cx\": 325.2611,\n  \"cy\": 242.04899,\n  \"depth_scale\": 0.1,\n  \"fx\": 572.4114,\n"
            "  \"fy\": 573.57043,\n  \"height\": 480,\n  \"width\": 640\n}");
}

TEST(BopIo, SceneCameraRoundTrip) {
  TempDir dir;
  std::mt19937 rng(1);
  std::map<int, FrameCamera> cams;
  for (int im_id : {0, 2, 10, 1234567}) {
    FrameCamera f;
    f.K = PinholeCamera{500.25 + im_id, 501.5, 319.75, 239.125, 640, 480}.K();
    f.depth_scale = im_id == 2 ? 0.1 : 1.0;
    if (im_id != 10) f.cam_from_world = RandomPose(rng);
    cams[im_id] = f;
  }
  const fs::path path = dir / "scene_camera.json";
  WriteSceneCamera(path, cams);
  const auto back = ReadSceneCamera(path);
  ASSERT_EQ(back.size(), cams.size());
  for (const auto& [im_id, f] : cams) {
    const FrameCamera& b = back.at(im_id);
    EXPECT_LT((b.K - f.K).cwiseAbs().maxCoeff(), 1e-12);
    EXPECT_EQ(b.depth_scale, f.depth_scale);
    ASSERT_EQ(b.cam_from_world.has_value(), f.cam_from_world.has_value()) << im_id;
    if (f.cam_from_world) ExpectPoseNear(*b.cam_from_world, *f.cam_from_world);
  }
  // Keys in numeric order, one per line.
  const std::string text = ReadFileBytes(path);
  EXPECT_LT(text.find("\"2\""), text.find("\"10\""));
  EXPECT_LT(text.find("\"10\""), text.find("\"1234567\""));
  EXPECT_FALSE(HasTempFiles(dir.path()));
}

TEST(BopIo, SceneGtRoundTripAndMillimetres) {
  TempDir dir;
  std::mt19937 rng(2);
  std::map<int, std::vector<GtPose>> gt;
  for (int im_id = 0; im_id < 12; ++im_id) {
    gt[im_id];  // images 0, 4, 8 keep an empty list
    for (int k = 0; k < im_id % 4; ++k) gt[im_id].push_back({1 + k * 3, RandomPose(rng)});
  }
  const fs::path path = dir / "scene_gt.json";
  WriteSceneGt(path, gt);
  const auto back = ReadSceneGt(path);
  ASSERT_EQ(back.size(), gt.size());
  for (const auto& [im_id, poses] : gt) {
    ASSERT_EQ(back.at(im_id).size(), poses.size());
    for (size_t i = 0; i < poses.size(); ++i) {
      EXPECT_EQ(back.at(im_id)[i].obj_id, poses[i].obj_id);
      ExpectPoseNear(back.at(im_id)[i].cam_from_model, poses[i].cam_from_model);
    }
  }
  // The file holds millimetres.
  const nlohmann::json j = ParseJsonFile(path);
  EXPECT_NEAR(j["1"][0]["cam_t_m2c"][2].get<double>(), gt[1][0].cam_from_model.translation.z() * 1000, 1e-9);
  EXPECT_EQ(j["0"], nlohmann::json::array());
}

TEST(BopIo, SceneGtPinnedBytes) {
  TempDir dir;
  Eigen::Matrix3d flip;
  flip << 1, 0, 0, 0, -1, 0, 0, 0, -1;
  Eigen::Matrix3d rz;
  rz << 0, -1, 0, 1, 0, 0, 0, 0, 1;
  std::map<int, std::vector<GtPose>> gt;
  gt[12] = {{2, Rigid3(rz, Eigen::Vector3d(0.0, 0.0625, 0.75))}, {7, Rigid3(flip, Eigen::Vector3d(0.5, 0, 1))}};
  gt[3] = {{7, Rigid3(flip, Eigen::Vector3d(0.125, -0.25, 1.5))}};
  WriteSceneGt(dir / "scene_gt.json", gt);
  const std::string expected =
      "{\n"
      "  \"3\": [{\"cam_R_m2c\": [1.0, 0.0, 0.0, 0.0, -1.0, 0.0, 0.0, 0.0, -1.0], "
      "\"cam_t_m2c\": [125.0, -250.0, 1500.0], \"obj_id\": 7}],\n"
      "  \"12\": [{\"cam_R_m2c\": [0.0, -1.0, 0.0, 1.0, 0.0, 0.0, 0.0, 0.0, 1.0], "
      "\"cam_t_m2c\": [0.0, 62.5, 750.0], \"obj_id\": 2}, "
      "{\"cam_R_m2c\": [1.0, 0.0, 0.0, 0.0, -1.0, 0.0, 0.0, 0.0, -1.0], "
      "\"cam_t_m2c\": [500.0, 0.0, 1000.0], \"obj_id\": 7}]\n"
      "}";
  EXPECT_EQ(ReadFileBytes(dir / "scene_gt.json"), expected);
}

TEST(BopIo, SceneGtInfoPinnedBytesAndRoundTrip) {
  TempDir dir;
  GtInfo a;
  a.bbox_obj = {10, 20, 30, 40};
  a.bbox_visib = {12, 22, 25, 35};
  a.px_count_all = 1000;
  a.px_count_valid = 950;
  a.px_count_visib = 800;
  a.visib_fract = 0.8;
  GtInfo hidden;  // defaults: boxes -1, counts 0
  hidden.px_count_all = 5;
  std::map<int, std::vector<GtInfo>> info{{0, {a, hidden}}, {1, {}}};
  const fs::path path = dir / "scene_gt_info.json";
  WriteSceneGtInfo(path, info);
  EXPECT_EQ(ReadFileBytes(path),
            "{\n"
            "  \"0\": [{\"bbox_obj\": [10, 20, 30, 40], \"bbox_visib\": [12, 22, 25, 35], "
            "\"px_count_all\": 1000, \"px_count_valid\": 950, \"px_count_visib\": 800, \"visib_fract\": 0.8}, "
            "{\"bbox_obj\": [-1, -1, -1, -1], \"bbox_visib\": [-1, -1, -1, -1], \"px_count_all\": 5, "
            "\"px_count_valid\": 0, \"px_count_visib\": 0, \"visib_fract\": 0.0}],\n"
            "  \"1\": []\n"
            "}");
  const auto back = ReadSceneGtInfo(path);
  ASSERT_EQ(back.size(), 2u);
  ASSERT_EQ(back.at(0).size(), 2u);
  EXPECT_EQ(back.at(0)[0].bbox_obj, a.bbox_obj);
  EXPECT_EQ(back.at(0)[0].bbox_visib, a.bbox_visib);
  EXPECT_EQ(back.at(0)[0].px_count_all, 1000);
  EXPECT_EQ(back.at(0)[0].px_count_valid, 950);
  EXPECT_EQ(back.at(0)[0].px_count_visib, 800);
  EXPECT_EQ(back.at(0)[0].visib_fract, 0.8);
  EXPECT_EQ(back.at(0)[1].bbox_obj, hidden.bbox_obj);
  EXPECT_EQ(back.at(0)[1].px_count_all, 5);
  EXPECT_TRUE(back.at(1).empty());
}

TEST(BopIo, ModelsInfoRoundTrip) {
  TempDir dir;
  ModelInfo m;
  m.diameter = 0.10209865663;
  m.min = Eigen::Vector3d(-0.0379343, -0.0387996, -0.0458845);
  m.size = Eigen::Vector3d(0.0758686, 0.0775992, 0.091769);
  Eigen::Matrix4d s = Eigen::Matrix4d::Identity();
  s.topLeftCorner<3, 3>() = Eigen::AngleAxisd(M_PI, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  s(2, 3) = 0.0123;
  m.symmetries_discrete = {s};
  ContinuousSymmetry c;
  c.offset = Eigen::Vector3d(0, 0, 0.004);
  m.symmetries_continuous = {c};
  ModelInfo plain;
  plain.diameter = 0.2;
  plain.size = Eigen::Vector3d(0.1, 0.1, 0.1);
  const fs::path path = dir / "models_info.json";
  WriteModelsInfo(path, {{1, m}, {15, plain}});
  const auto back = ReadModelsInfo(path);
  ASSERT_EQ(back.size(), 2u);
  const ModelInfo& b = back.at(1);
  EXPECT_NEAR(b.diameter, m.diameter, 1e-15);
  EXPECT_LT((b.min - m.min).cwiseAbs().maxCoeff(), 1e-15);
  EXPECT_LT((b.size - m.size).cwiseAbs().maxCoeff(), 1e-15);
  ASSERT_EQ(b.symmetries_discrete.size(), 1u);
  EXPECT_LT((b.symmetries_discrete[0] - s).cwiseAbs().maxCoeff(), 1e-15);
  ASSERT_EQ(b.symmetries_continuous.size(), 1u);
  EXPECT_EQ(b.symmetries_continuous[0].axis, c.axis);
  EXPECT_LT((b.symmetries_continuous[0].offset - c.offset).cwiseAbs().maxCoeff(), 1e-15);
  EXPECT_TRUE(back.at(15).symmetries_discrete.empty());
  EXPECT_TRUE(back.at(15).symmetries_continuous.empty());
  // mm in the file; no symmetry keys for a model without symmetries.
  const nlohmann::json j = ParseJsonFile(path);
  EXPECT_NEAR(j["1"]["diameter"].get<double>(), 102.09865663, 1e-9);
  EXPECT_NEAR(j["1"]["symmetries_discrete"][0][11].get<double>(), 12.3, 1e-9);
  EXPECT_NEAR(j["1"]["symmetries_continuous"][0]["offset"][2].get<double>(), 4.0, 1e-9);
  EXPECT_FALSE(j["15"].contains("symmetries_discrete"));
}

TEST(BopIo, TestTargetsRoundTripAndLayout) {
  TempDir dir;
  const std::vector<TestTarget> targets{{48, 3, 1, 1}, {48, 3, 5, 2}, {2, 10, 8, 1}};
  const fs::path path = dir / "test_targets_bop19.json";
  WriteTestTargets(path, targets);
  EXPECT_EQ(ReadFileBytes(path),
            "[\n  {\"im_id\": 3, \"inst_count\": 1, \"obj_id\": 1, \"scene_id\": 48},\n"
            "  {\"im_id\": 3, \"inst_count\": 2, \"obj_id\": 5, \"scene_id\": 48},\n"
            "  {\"im_id\": 10, \"inst_count\": 1, \"obj_id\": 8, \"scene_id\": 2}\n]");
  const auto back = ReadTestTargets(path);
  ASSERT_EQ(back.size(), 3u);
  for (size_t i = 0; i < 3; ++i) {
    EXPECT_EQ(back[i].scene_id, targets[i].scene_id);
    EXPECT_EQ(back[i].im_id, targets[i].im_id);
    EXPECT_EQ(back[i].obj_id, targets[i].obj_id);
    EXPECT_EQ(back[i].inst_count, targets[i].inst_count);
  }
}

// Files as bop_toolkit (and datasets in the wild) write them: integers where floats are
// expected, extra keys, any key order and whitespace.
TEST(BopIo, ReadsBopToolkitStyleSceneFolder) {
  TempDir dir;
  const fs::path scene = dir / "test" / "000048";
  WriteText(scene / "scene_camera.json",
            "{\n"
            "  \"1\": {\"cam_K\": [572.4114, 0.0, 325.2611, 0.0, 573.57043, 242.04899, 0.0, 0.0, 1.0], "
            "\"depth_scale\": 1.0},\n"
            "  \"2\": {\"cam_K\": [572, 0, 325, 0, 573, 242, 0, 0, 1], \"depth_scale\": 1, \"elev\": 45, "
            "\"mode\": 0, \"cam_R_w2c\": [1, 0, 0, 0, 1, 0, 0, 0, 1], \"cam_t_w2c\": [0, 0, 700.5]}\n"
            "}");
  WriteText(scene / "scene_gt.json",
            "{\n"
            "  \"1\": [{\"cam_R_m2c\": [0.0963063, 0.99404401, 0.0510079, 0.57332098, -0.0135081, -0.81922001, "
            "-0.81365103, 0.10803, -0.57125300], \"cam_t_m2c\": [-105.3577515, -117.52119142, 1014.8770132], "
            "\"obj_id\": 1}],\n"
            "  \"2\": []\n"
            "}");
  WriteText(scene / "scene_gt_info.json",
            "{\n  \"1\": [{\"bbox_obj\": [244, 150, 44, 58], \"bbox_visib\": [244, 150, 44, 58], "
            "\"px_count_all\": 1738, \"px_count_valid\": 1738, \"px_count_visib\": 1738, \"visib_fract\": 1.0}],\n"
            "  \"2\": []\n}");
  const BopScene s = ReadBopSceneFolder(scene);
  EXPECT_EQ(s.scene_id, 48);
  ASSERT_EQ(s.camera.size(), 2u);
  EXPECT_DOUBLE_EQ(s.camera.at(1).K(0, 0), 572.4114);
  EXPECT_DOUBLE_EQ(s.camera.at(1).K(1, 2), 242.04899);
  EXPECT_FALSE(s.camera.at(1).cam_from_world.has_value());
  ASSERT_TRUE(s.camera.at(2).cam_from_world.has_value());
  EXPECT_DOUBLE_EQ(s.camera.at(2).cam_from_world->translation.z(), 0.7005);
  ASSERT_EQ(s.gt.at(1).size(), 1u);
  EXPECT_EQ(s.gt.at(1)[0].obj_id, 1);
  EXPECT_DOUBLE_EQ(s.gt.at(1)[0].cam_from_model.rotation(2, 1), 0.10803);
  EXPECT_NEAR(s.gt.at(1)[0].cam_from_model.translation.x(), -0.1053577515, 1e-15);
  EXPECT_TRUE(s.gt.at(2).empty());
  ASSERT_EQ(s.gt_info.at(1).size(), 1u);
  EXPECT_EQ(s.gt_info.at(1)[0].px_count_all, 1738);

  // gt_info is optional, but when present it must match scene_gt.
  fs::remove(scene / "scene_gt_info.json");
  EXPECT_TRUE(ReadBopSceneFolder(scene).gt_info.empty());
  WriteText(scene / "scene_gt_info.json", "{\"1\": [], \"2\": []}");
  const std::string msg = ErrorOf([&] { ReadBopSceneFolder(scene); });
  EXPECT_NE(msg.find("scene_gt_info.json"), std::string::npos) << msg;
  EXPECT_NE(msg.find("\"1\""), std::string::npos) << msg;
}

TEST(BopIo, ErrorsNameFileKeyAndExpectation) {
  TempDir dir;
  const fs::path cam = dir / "scene_camera.json";
  WriteText(cam, "{\"0\": {\"cam_K\": [1, 0, 0, 0, 1, 0, 0, 0], \"depth_scale\": 1.0}}");
  std::string msg = ErrorOf([&] { ReadSceneCamera(cam); });
  EXPECT_NE(msg.find(cam.string()), std::string::npos) << msg;
  EXPECT_NE(msg.find("\"0\".cam_K: expected 9 numbers, got 8"), std::string::npos) << msg;

  const fs::path gt = dir / "scene_gt.json";
  WriteText(gt, "{\"3\": [{\"obj_id\": 1, \"cam_R_m2c\": [1,0,0,0,1,0,0,0,1], \"cam_t_m2c\": [0,0,1]},"
                " {\"obj_id\": 1, \"cam_R_m2c\": [1,0,0,0,1,0,0,0,1,0,0,0], \"cam_t_m2c\": [0,0,1]}]}");
  msg = ErrorOf([&] { ReadSceneGt(gt); });
  EXPECT_NE(msg.find("scene_gt.json: \"3\"[1].cam_R_m2c: expected 9 numbers, got 12"), std::string::npos) << msg;

  WriteText(gt, "{\"abc\": []}");
  msg = ErrorOf([&] { ReadSceneGt(gt); });
  EXPECT_NE(msg.find("scene_gt.json"), std::string::npos) << msg;
  EXPECT_NE(msg.find("\"abc\""), std::string::npos) << msg;
  EXPECT_NE(msg.find("non-negative integer"), std::string::npos) << msg;

  WriteText(gt, "{\"3\": [{\"cam_R_m2c\": [1,0,0,0,1,0,0,0,1], \"cam_t_m2c\": [0,0,1]}]}");
  msg = ErrorOf([&] { ReadSceneGt(gt); });
  EXPECT_NE(msg.find("\"3\"[0]: missing field \"obj_id\""), std::string::npos) << msg;

  WriteText(gt, "{\"3\": [{\"obj_id\": \"1\", \"cam_R_m2c\": [1,0,0,0,1,0,0,0,1], \"cam_t_m2c\": [0,0,1]}]}");
  msg = ErrorOf([&] { ReadSceneGt(gt); });
  EXPECT_NE(msg.find("\"3\"[0].obj_id: expected an integer"), std::string::npos) << msg;

  WriteText(gt, "{\"3\": [{\"obj_id\": 1, \"cam_R_m2c\": [1,0,0,0,1,0,0,0,\"x\"], \"cam_t_m2c\": [0,0,1]}]}");
  msg = ErrorOf([&] { ReadSceneGt(gt); });
  EXPECT_NE(msg.find("\"3\"[0].cam_R_m2c[8]: expected a number"), std::string::npos) << msg;

  WriteText(gt, "{\n  \"3\": [\n  oops]\n}");
  msg = ErrorOf([&] { ReadSceneGt(gt); });
  EXPECT_NE(msg.find("scene_gt.json: JSON syntax error at line 3"), std::string::npos) << msg;

  msg = ErrorOf([&] { ReadSceneGtInfo(dir / "nope" / "scene_gt_info.json"); });
  EXPECT_NE(msg.find("nope/scene_gt_info.json"), std::string::npos) << msg;
  EXPECT_NE(msg.find("not found"), std::string::npos) << msg;

  const fs::path camera = dir / "camera.json";
  WriteText(camera, "{\"cx\": 1, \"cy\": 1, \"fx\": 1, \"fy\": 1, \"width\": 640}");
  msg = ErrorOf([&] { ReadBopCamera(camera); });
  EXPECT_NE(msg.find("camera.json: missing field \"height\""), std::string::npos) << msg;

  const fs::path models = dir / "models_info.json";
  WriteText(models, "{\"1\": {\"diameter\": 1, \"min_x\": 0, \"min_y\": 0, \"min_z\": 0, \"size_x\": 1, "
                    "\"size_y\": 1, \"size_z\": 1, \"symmetries_discrete\": [[1, 0, 0]]}}");
  msg = ErrorOf([&] { ReadModelsInfo(models); });
  EXPECT_NE(msg.find("\"1\".symmetries_discrete[0]: expected 16 numbers, got 3"), std::string::npos) << msg;

  const fs::path targets = dir / "test_targets_bop19.json";
  WriteText(targets, "[{\"im_id\": 3, \"obj_id\": 1, \"scene_id\": 2}]");
  msg = ErrorOf([&] { ReadTestTargets(targets); });
  EXPECT_NE(msg.find("[0]: missing field \"inst_count\""), std::string::npos) << msg;
}

TEST(BopIo, ResultsCsvRoundTripAndBopToolkitInput) {
  TempDir dir;
  std::mt19937 rng(3);
  std::vector<BopPoseResult> results;
  for (int i = 0; i < 5; ++i) {
    BopPoseResult r;
    r.scene_id = 48;
    r.im_id = i / 2;
    r.obj_id = 1 + i;
    r.score = 0.25 * i;
    r.cam_from_model = RandomPose(rng);
    r.time = i / 2 == 1 ? 0.5 : -1;
    results.push_back(r);
  }
  const fs::path path = dir / "results.csv";
  WriteBopResults(path, results);
  const std::string text = ReadFileBytes(path);
  EXPECT_EQ(text.rfind("scene_id,im_id,obj_id,score,R,t,time\n48,0,1,0.0,", 0), 0u) << text;
  const auto back = ReadBopResults(path);
  ASSERT_EQ(back.size(), results.size());
  for (size_t i = 0; i < results.size(); ++i) {
    EXPECT_EQ(back[i].scene_id, results[i].scene_id);
    EXPECT_EQ(back[i].im_id, results[i].im_id);
    EXPECT_EQ(back[i].obj_id, results[i].obj_id);
    EXPECT_EQ(back[i].score, results[i].score);
    EXPECT_EQ(back[i].time, results[i].time);
    ExpectPoseNear(back[i].cam_from_model, results[i].cam_from_model);
  }

  WriteText(path, "scene_id,im_id,obj_id,score,R,t,time\n"
                  "1,2,3,0.9,1 0 0 0 1 0 0 0 1,10 20 300,-1\n");
  const auto hand = ReadBopResults(path);
  ASSERT_EQ(hand.size(), 1u);
  EXPECT_EQ(hand[0].obj_id, 3);
  EXPECT_DOUBLE_EQ(hand[0].cam_from_model.translation.z(), 0.3);
  EXPECT_EQ(hand[0].time, -1);

  WriteText(path, "scene_id,im_id,obj_id,score,R,t,time\n1,2,3,0.9,1 0 0 0 1 0 0 0,10 20 300,-1\n");
  const std::string msg = ErrorOf([&] { ReadBopResults(path); });
  EXPECT_NE(msg.find("results.csv:2: R: expected 9 numbers, got 8"), std::string::npos) << msg;
  EXPECT_FALSE(HasTempFiles(dir.path()));
}

TEST(BopIo, WritesAreDeterministicAndLeaveNoTempFiles) {
  TempDir dir;
  std::mt19937 rng(4);
  std::map<int, std::vector<GtPose>> gt{{0, {{1, RandomPose(rng)}}}, {5, {{2, RandomPose(rng)}}}};
  WriteSceneGt(dir / "a.json", gt);
  WriteSceneGt(dir / "b.json", gt);
  EXPECT_EQ(ReadFileBytes(dir / "a.json"), ReadFileBytes(dir / "b.json"));
  WriteSceneGt(dir / "a.json", gt);  // overwrite in place
  EXPECT_EQ(testing::CountFiles(dir.path()), 2);
  EXPECT_FALSE(HasTempFiles(dir.path()));
}

TEST(JsonError, PythonReprNumbers) {
  EXPECT_EQ(FormatDouble(1.0), "1.0");
  EXPECT_EQ(FormatDouble(0.1), "0.1");
  EXPECT_EQ(FormatDouble(-0.0), "-0.0");
  EXPECT_EQ(FormatDouble(1e-05), "1e-05");
  EXPECT_EQ(FormatDouble(0.0001), "0.0001");
  EXPECT_EQ(FormatDouble(572.4114), "572.4114");
  EXPECT_THROW(FormatDouble(std::numeric_limits<double>::quiet_NaN()), std::invalid_argument);
  EXPECT_EQ(PythonJsonDumps(nlohmann::json{{"b", 1}, {"a", {1.5, 2}}}), "{\"a\": [1.5, 2], \"b\": 1}");
}

}  // namespace
}  // namespace gtforge
