// formats/bop_dataset.h: BOP and SIXD datasets written by the tests (exact box silhouettes) read
// back frame by frame; fruxels and keypoints when present; what is missing names the command.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

#include "formats/bop_dataset.h"
#include "formats/keypoints_io.h"
#include "formats/scene_fruxel_io.h"
#include "tests/bop_fixture.h"
#include "tests/test_util.h"

namespace gtforge {
namespace {

namespace fs = std::filesystem;
using testing::ErrorOf;
using testing::TempDir;

void ExpectFrameMatches(const BopFrame& f, const std::vector<testing::BoxObject>& objs) {
  const PinholeCamera cam = testing::FixtureCamera();
  EXPECT_EQ(f.width, 96);
  EXPECT_EQ(f.height, 72);
  EXPECT_LT((f.K - cam.K()).norm(), 1e-9);
  ASSERT_EQ(f.objects.size(), objs.size());
  for (size_t g = 0; g < objs.size(); ++g) {
    const FrameObject& o = f.objects[g];
    EXPECT_EQ(o.obj_id, objs[g].obj_id);
    EXPECT_EQ(o.gt_id, static_cast<int>(g));
    EXPECT_LT((o.cam_from_model.translation - objs[g].cam_from_model.translation).norm(), 1e-9);
    EXPECT_LT((o.cam_from_model.rotation - objs[g].cam_from_model.rotation).norm(), 1e-6);
    const Image8 m = testing::BoxSilhouette(cam, objs[g]);
    EXPECT_EQ(o.mask_visib.data, m.data);
    EXPECT_EQ(o.bbox_visib, MaskBox(m));
  }
}

TEST(BopDataset, ReadsBopAndSixdFramesAlike) {
  for (DatasetLayout layout : {DatasetLayout::kBop, DatasetLayout::kSixd}) {
    TempDir dir;
    const auto objs = testing::WriteBoxDataset(dir.path(), layout, 2);
    const BopDatasetReader reader({dir.path(), {}});
    EXPECT_EQ(reader.layout(), layout);
    ASSERT_EQ(reader.size(), 2u);
    EXPECT_EQ(reader.id(1).split, "train");
    EXPECT_EQ(reader.id(1).scene_id, 1);
    EXPECT_EQ(reader.id(1).im_id, 1);
    BopReadOptions all;
    all.depth = all.masks = true;
    for (size_t i = 0; i < 2; ++i) {
      const BopFrame f = reader.Read(i, all);
      ExpectFrameMatches(f, objs[i]);
      EXPECT_EQ(f.rgb.channels, 3);
      EXPECT_EQ(f.rgb.at(10, 5, 0), 20);
      EXPECT_EQ(f.objects[0].mask.data, f.objects[0].mask_visib.data);
      EXPECT_FLOAT_EQ(f.depth_mm.at(3, 4), 600.0f);  // 6000 * depth_scale 0.1
      if (layout == DatasetLayout::kBop) {
        EXPECT_DOUBLE_EQ(f.objects[1].visib_fract, 1.0);
      }
      EXPECT_EQ(f.objects[1].bbox_obj, MaskBox(f.objects[1].mask));  // SIXD: gt.yml obj_bb
    }
    const auto models = reader.ReadModels();
    ASSERT_EQ(models.size(), 2u);
    for (const Eigen::Vector3f& p : models.at(2).points)
      EXPECT_LT((p.cwiseAbs() - Eigen::Vector3f(0.015f, 0.025f, 0.02f)).maxCoeff(), 1e-6f);  // mm -> m
    EXPECT_TRUE(models.at(1).keypoints.empty());
  }
}

TEST(BopDataset, FruxelsAndKeypointsWhenPresentElseTheCommandToRun) {
  TempDir dir;
  testing::WriteBoxDataset(dir.path(), DatasetLayout::kBop, 1);
  const BopDatasetReader before({dir.path(), {}});
  BopReadOptions fr;
  fr.fruxel = true;
  EXPECT_FALSE(before.has_fruxels());
  EXPECT_NE(ErrorOf([&] { before.Require(fr, false, false); }).find("run `gtforge fruxel"), std::string::npos);
  EXPECT_NE(ErrorOf([&] { before.Require({}, true, true); }).find("run `gtforge keypoints"), std::string::npos);

  const fs::path scene = dir / "train/000001";
  fs::create_directories(scene / "fruxel");
  const nlohmann::json sf = {{"z_near", 0.4}, {"z_far", 0.8}, {"slices", 5}, {"downsample", 4}, {"width", 24},
                             {"height", 18}, {"labels", "instance"}, {"files", "fruxel/{im_id:06d}.npy"}};
  std::ofstream(scene / "scene_fruxel.json") << sf.dump();
  std::vector<uint16_t> labels(18 * 24 * 5, 0);
  labels[(7 * 24 + 3) * 5 + 2] = 2;  // row j = 7, column i = 3, slice 2
  WriteNpy(scene / "fruxel/000000.npy", NpyDtype::kU2, {18, 24, 5}, labels.data(), labels.size() * 2);
  ModelKeypoints kp;
  kp.fps = {{0.01f, 0, 0}, {0, 0.01f, 0}};
  kp.centre = {0, 0, 0.001f};
  kp.fps_indices = {0, 1};
  kp.point_count = 8;
  WriteKeypointsJson(dir / "models/keypoints.json", {{1, kp}, {2, kp}});

  const BopDatasetReader reader({dir.path(), {}});
  EXPECT_TRUE(reader.has_fruxels());
  EXPECT_NO_THROW(reader.Require(fr, true, true));
  const BopFrame f = reader.Read(0, fr);
  ASSERT_TRUE(f.fruxel.has_value());
  EXPECT_EQ(f.fruxel->kind, FruxelLabels::kInstance);
  EXPECT_EQ(f.fruxel->grid.width(), 24);
  EXPECT_EQ(f.fruxel->at(3, 7, 2), 2);
  EXPECT_DOUBLE_EQ(f.fruxel->grid.camera.fx, 120);
  const auto models = reader.ReadModels({1});
  ASSERT_EQ(models.at(1).keypoints.size(), 3u);  // fps + centre
  EXPECT_FLOAT_EQ(models.at(1).keypoints[2].z(), 0.001f);

  // A volume of the wrong shape names the file.
  WriteNpy(scene / "fruxel/000000.npy", NpyDtype::kU2, {18, 24, 4}, labels.data(), 18 * 24 * 4 * 2);
  EXPECT_NE(ErrorOf([&] { reader.Read(0, fr); }).find("000000.npy: expected"), std::string::npos);
}

TEST(BopDataset, BadInputNamesTheFile) {
  TempDir dir;
  EXPECT_NE(ErrorOf([&] { BopDatasetReader({dir.path(), {}}); }).find("no camera.json"), std::string::npos);
  testing::WriteBoxDataset(dir.path(), DatasetLayout::kBop, 1);
  fs::remove_all(dir / "train");
  fs::create_directories(dir / "train/000001");
  EXPECT_NE(ErrorOf([&] { BopDatasetReader({dir.path(), {}}); }).find("no annotated frames"), std::string::npos);

  TempDir d2;
  testing::WriteBoxDataset(d2.path(), DatasetLayout::kBop, 1);
  WritePng(d2 / "train/000001/rgb/000000.png", Image8(50, 40, 3));
  const BopDatasetReader reader({d2.path(), {}});
  EXPECT_NE(ErrorOf([&] { reader.Read(0, {}); }).find("000000.png: image is 50x40, the camera file says 96x72"),
            std::string::npos);
  fs::remove(d2 / "train/000001/mask_visib/000000_000001.png");
  BopReadOptions m;
  m.rgb = false;
  EXPECT_NE(ErrorOf([&] { reader.Read(0, m); }).find("000000_000001.png: missing"), std::string::npos);
  fs::remove_all(d2 / "train/000001/mask_visib");
  EXPECT_NE(ErrorOf([&] { reader.Require(m, false, false); }).find("mask_visib: missing"), std::string::npos);
  EXPECT_NE(ErrorOf([&] { BopDatasetReader({d2.path(), {"val"}}); }).find("no such split"), std::string::npos);
}

}  // namespace
}  // namespace gtforge
