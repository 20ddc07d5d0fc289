// The pose and fruxel training datasets end to end (tools/pipelines/bop_training_dataset.h,
// `gtforge sample --encoder pose|fruxel`): on a test-written BOP dataset of boxes, fruxel targets
// against a brute-force inside-the-box test of every cell centre (also after a flip, mirrored),
// determinism from (seed, epoch, index), the files and sheets written, and the refusals.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

#include "tests/bop_fixture.h"
#include "tests/test_util.h"
#include "tools/pipelines/bop_training_dataset.h"
#include "tools/pipelines/sample_export.h"

namespace gtforge {
namespace {

namespace fs = std::filesystem;
using testing::ErrorOf;
using testing::Q;
using testing::RunGtforge;
using testing::TempDir;

bool InsideAnyBox(const std::vector<testing::BoxObject>& objs, const Eigen::Vector3d& p_cam) {
  for (const auto& o : objs) {
    const Eigen::Vector3d m = Inverse(o.cam_from_model) * p_cam;
    if ((m.cwiseAbs() - o.size / 2).maxCoeff() < 0) return true;
  }
  return false;
}

TEST(BopSample, FruxelTargetsAreTheCellsInsideTheBoxesAlsoFlipped) {
  TempDir dir;
  const auto frames = testing::WriteBoxDataset(dir.path(), DatasetLayout::kBop, 2);
  const auto r = RunGtforge("fruxel " + Q(dir.path()) + " --near 0.4 --far 0.8 --slices 40 --rule center --z-test midpoint -q -j 1");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  BopTrainingOptions o;
  o.data.root = dir.path();
  o.encoder = BopEncoder::kFruxel;
  o.augment.flip = 0.5;
  o.augment.brightness = 0.1;
  const BopTrainingDataset ds(o);
  ASSERT_EQ(ds.size(), 2u);
  int flipped = 0;
  for (uint64_t epoch = 0; epoch < 6; ++epoch)
    for (size_t i = 0; i < 2; ++i) {
      const BopFrame f = ds.Frame(i, epoch);
      const Batch b = ds.Get(i, epoch);
      const auto& occ = b.Get<uint8_t>("fruxel");
      const FruxelGrid& g = f.fruxel->grid;
      ASSERT_EQ(b.Find("fruxel")->shape, (std::vector<size_t>{18, 24, 40}));
      flipped += f.mirrored;
      long filled = 0, wrong = 0;
      for (int j = 0; j < g.height(); ++j)
        for (int c = 0; c < g.width(); ++c)
          for (int k = 0; k < g.slices; ++k) {
            Eigen::Vector3d p = g.CellCentre(c, j, k);
            if (f.mirrored) p.x() = -p.x();
            const bool in = InsideAnyBox(frames[i], p);
            filled += in;
            wrong += in != (occ[g.Index(c, j, k)] == 1);
          }
      EXPECT_GT(filled, 20);
      EXPECT_EQ(wrong, 0) << "frame " << i << " epoch " << epoch;
    }
  EXPECT_GT(flipped, 0);
  EXPECT_LT(flipped, 12);
}

TEST(BopSample, PoseSamplesAreDeterministicAndWrittenWithSheets) {
  TempDir dir;
  testing::WriteBoxDataset(dir.path(), DatasetLayout::kSixd, 3);
  BopTrainingOptions o;
  o.data.root = dir.path();
  o.augment.flip = 0.5;
  o.augment.scale_min = 0.9;
  o.augment.scale_max = 1.2;
  o.augment.saturation = 0.3;
  o.pose.crop_size = 48;
  o.pose.points = 16;
  o.seed = 4;
  const BopTrainingDataset a(o), b(o);
  bool differs = false;
  for (size_t i = 0; i < 3; ++i) {
    const Batch x = a.Get(i, 1), y = b.Get(i, 1), z = a.Get(i, 2);
    ASSERT_EQ(x.arrays.size(), y.arrays.size());
    for (size_t k = 0; k < x.arrays.size(); ++k) EXPECT_EQ(x.arrays[k].data, y.arrays[k].data) << x.arrays[k].name;
    differs |= x.Get<uint8_t>("rgb") != z.Get<uint8_t>("rgb");
    EXPECT_EQ(x.Find("rgb")->shape, (std::vector<size_t>{2, 48, 48, 3}));
  }
  EXPECT_TRUE(differs);  // another epoch, other augmentations

  const fs::path out = dir / "samples";
  const auto r = RunGtforge("sample " + Q(dir.path()) + " --encoder pose --crop-size 48 --points 16 --flip 1 --index 2,0 -o " +
                            Q(out) + " --show -q");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  const nlohmann::json index = nlohmann::json::parse(std::ifstream(out / "index.json"));
  EXPECT_EQ(index["encoder"], "pose");
  ASSERT_EQ(index["samples"].size(), 2u);
  EXPECT_EQ(index["samples"][0]["index"], 2);
  EXPECT_EQ(index["samples"][0]["info"]["mirrored"], "1");
  EXPECT_EQ(index["samples"][0]["arrays"]["pose"]["shape"], nlohmann::json({2, 3, 4}));
  EXPECT_EQ(testing::NpyValues<int32_t>(out / "000000/obj_id.npy"), (std::vector<int32_t>{1, 2}));
  EXPECT_TRUE(fs::is_regular_file(out / "show/000001_crops.png"));
}

TEST(BopSample, RefusalsNameTheCommandAndWriteNothing) {
  TempDir dir;
  testing::WriteBoxDataset(dir.path(), DatasetLayout::kBop, 1);
  const fs::path out = dir / "samples";
  auto r = RunGtforge("sample " + Q(dir.path()) + " --encoder fruxel -o " + Q(out) + " -q");
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_NE(r.output.find("run `gtforge fruxel"), std::string::npos) << r.output;
  EXPECT_FALSE(fs::exists(out));
  r = RunGtforge("sample " + Q(dir.path()) + " --encoder pose --need-keypoints -o " + Q(out) + " -q");
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_NE(r.output.find("run `gtforge keypoints"), std::string::npos) << r.output;
  r = RunGtforge("sample " + Q(dir.path()) + " --encoder fruxel --scale 1,2 -o " + Q(out) + " -q");
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.output.find("--scale"), std::string::npos) << r.output;
  r = RunGtforge("sample " + Q(dir.path()) + " --encoder pose --scale 2,1 -o " + Q(out) + " -q");
  EXPECT_EQ(r.exit_code, 2) << r.output;
  fs::remove(dir / "models/obj_000002.ply");
  r = RunGtforge("sample " + Q(dir.path()) + " --encoder pose -o " + Q(out) + " -q");
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_NE(r.output.find("obj_000002.ply: missing"), std::string::npos) << r.output;
  EXPECT_FALSE(fs::exists(out));
}

}  // namespace
}  // namespace gtforge
