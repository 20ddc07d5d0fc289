// The ImVoxelNet dataset (formats/multiview_io.h + tools/pipelines/imvoxel_dataset.h) and
// `gtforge sample` on the committed synthetic ScanNet scan (samples/scannet/scene0001_00, a
// non-identity axis alignment) through the real pipelines: `scannet images` and `scannet export
// --layout mmdet3d`. Projection matrices and the resize against ImVoxelNet's formulas in numpy
// (tests/imvoxel_reference.py, reading the layout's own files), both image layouts, boxes, the
// sampler's draws, bad input, and the command's files and sheets.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdlib>
#include <nlohmann/json.hpp>

#include "formats/atomic_file.h"
#include "formats/image_io.h"
#include "formats/multiview_io.h"
#include "libdata/scannet_det_classes.h"
#include "tests/test_util.h"
#include "tools/pipelines/imvoxel_dataset.h"

namespace gtforge {
namespace {

namespace fs = std::filesystem;
using nlohmann::json;
using testing::Q;
using testing::RunGtforge;
using testing::TempDir;

const char kScene[] = "scene0001_00";

class ImVoxelDatasetTest : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    dir_ = new TempDir();
    const fs::path scan = testing::SourceDir() / "samples/scannet" / kScene;
    auto r = RunGtforge("scannet images " + Q(scan) + " -o " + Q(Posed()) + " --frames 0 -q");
    ASSERT_EQ(r.exit_code, 0) << r.output;
    r = RunGtforge("scannet export " + Q(scan) + " -o " + Q(Boxes()) + " --layout mmdet3d -q");
    ASSERT_EQ(r.exit_code, 0) << r.output;
    // mmdet3d's posed_images: the same files without gtforge's index.json.
    fs::create_directories(Mm() / kScene);
    for (const auto& e : fs::directory_iterator(Posed() / kScene))
      if (e.path().filename() != "index.json" && e.path().filename().string()[0] != '.')
        fs::copy_file(e.path(), Mm() / kScene / e.path().filename());
  }
  static void TearDownTestSuite() { delete dir_; }
  static fs::path Posed() { return dir_->path() / "posed"; }
  static fs::path Boxes() { return dir_->path() / "boxes"; }
  static fs::path Mm() { return dir_->path() / "mm"; }
  static ImVoxelDatasetOptions Options(const fs::path& images, size_t views = 3) {
    ImVoxelDatasetOptions o;
    o.data.images = images;
    o.data.boxes = Boxes();
    o.views = views;
    o.encoder.rays = 200;
    o.seed = 4;
    return o;
  }
  static TempDir* dir_;
};
TempDir* ImVoxelDatasetTest::dir_ = nullptr;

TEST_F(ImVoxelDatasetTest, ProjectionsMatchImVoxelNetFormulasOnTheLayoutsFiles) {
  const ImVoxelDataset ds(Options(Posed(), 4));
  ASSERT_EQ(ds.size(), 1u);
  EXPECT_FALSE(ds.scenes()[0].axis_align.isIdentity(1e-3)) << "the sample scan has a non-identity alignment";
  const Batch b = ds.Get(0, 0);
  const auto& ids = b.Get<int32_t>("view_ids");
  TempDir tmp;
  json cfg = {{"axis_align_npy", (Boxes() / (std::string(kScene) + "_axis_align_matrix.npy")).string()},
              {"intrinsic_txt", (Posed() / kScene / "intrinsic.txt").string()},
              {"ori_width", 80}, {"ori_height", 60}};  // the scan's colour size (its .txt)
  for (int id : ids) {
    char name[32];
    std::snprintf(name, sizeof name, "%05d.txt", id);
    cfg["poses"].push_back((Posed() / kScene / name).string());
  }
  WriteFileAtomic(tmp / "in.json", cfg.dump());
  const std::string cmd = "/usr/bin/python3 " + Q(testing::SourceDir() / "tests/imvoxel_reference.py") +
                          " projection " + Q(tmp / "in.json") + " " + Q(tmp.path());
  ASSERT_EQ(std::system(cmd.c_str()), 0) << cmd;
  // 80x60 fitted into 640x480: scale 8 -> 640x480; feature map 160x120.
  EXPECT_EQ(b.Get<int32_t>("img_shape"), testing::NpyValues<int32_t>(tmp / "img_shape.npy"));
  EXPECT_EQ(b.Get<int32_t>("img_shape"), (std::vector<int32_t>{480, 640}));
  EXPECT_EQ(b.Get<int32_t>("ori_shape"), (std::vector<int32_t>{60, 80}));
  EXPECT_EQ(b.Get<int32_t>("feature_size"), (std::vector<int32_t>{120, 160}));
  // The index.json poses are the .sens floats; the .txt poses ImVoxelNet reads are printed with
  // "%f": they agree to ~1e-6, which bounds the difference here.
  const auto want_e = testing::NpyValues<float>(tmp / "extrinsic.npy");
  const auto want_p = testing::NpyValues<float>(tmp / "projection.npy");
  const auto& got_e = b.Get<float>("extrinsic");
  const auto& got_p = b.Get<float>("projection");
  ASSERT_EQ(got_e.size(), want_e.size());
  ASSERT_EQ(got_p.size(), want_p.size());
  for (size_t i = 0; i < got_e.size(); ++i) EXPECT_NEAR(got_e[i], want_e[i], 1e-5) << "extrinsic " << i;
  for (size_t i = 0; i < got_p.size(); ++i) EXPECT_NEAR(got_p[i], want_p[i], 1e-4 * (1 + std::fabs(want_p[i]))) << i;

  // Read from the mmdet3d layout (the .txt poses, as ImVoxelNet does): bit-exact to float32 rounding.
  const ImVoxelDataset mm(Options(Mm(), 4));
  EXPECT_EQ(mm.scenes()[0].layout, "mmdet3d posed_images");
  const Batch m = mm.Get(0, 0);
  EXPECT_EQ(m.Get<int32_t>("view_ids"), ids) << "same seed, same draw in both layouts";
  const auto& mm_e = m.Get<float>("extrinsic");
  const auto& mm_p = m.Get<float>("projection");
  for (size_t i = 0; i < mm_e.size(); ++i) EXPECT_NEAR(mm_e[i], want_e[i], 2e-7 * (1 + std::fabs(want_e[i]))) << i;
  for (size_t i = 0; i < mm_p.size(); ++i) EXPECT_NEAR(mm_p[i], want_p[i], 1e-6 * (1 + std::fabs(want_p[i]))) << i;
  EXPECT_EQ(m.Get<uint8_t>("images"), b.Get<uint8_t>("images"));
}

TEST_F(ImVoxelDatasetTest, ImagesBoxesRaysAndDeterminism) {
  ImVoxelDatasetOptions o = Options(Posed());
  const ImVoxelDataset ds(o);
  const Batch b = ds.Get(0, 2);
  // Images: the JPEG decoded and resized with OpenCV bilinear to 640x480 (no padding needed here).
  const auto& ids = b.Get<int32_t>("view_ids");
  const auto& images = b.Get<uint8_t>("images");
  ASSERT_EQ(b.Find("images")->shape, (std::vector<size_t>{3, 480, 640, 3}));
  char name[32];
  std::snprintf(name, sizeof name, "%05d.jpg", ids[1]);
  const ResizedImage r = ReadResizedImage(Posed() / kScene / name, 640, 480, 640, 480);
  EXPECT_TRUE(std::equal(r.image.data.begin(), r.image.data.end(), images.begin() + 480 * 640 * 3));
  // Boxes: the export's aligned boxes, labels the 18-class index of their nyu40 id.
  const auto aligned = testing::NpyValues<double>(Boxes() / (std::string(kScene) + "_aligned_bbox.npy"));
  const auto& boxes = b.Get<float>("boxes");
  const auto& labels = b.Get<int32_t>("labels");
  ASSERT_EQ(labels.size() * 7, aligned.size());
  ASSERT_GT(labels.size(), 0u);
  for (size_t m = 0; m < labels.size(); ++m) {
    for (int c = 0; c < 6; ++c) EXPECT_EQ(boxes[6 * m + c], static_cast<float>(aligned[7 * m + c]));
    EXPECT_EQ(ScanNetDetClassNyu40(labels[m]), static_cast<int>(aligned[7 * m + 6]));
  }
  // Rays: as many as asked, each meeting >= 2 voxels.
  const auto& met = b.Get<int32_t>("ray_voxels_met");
  EXPECT_EQ(met.size(), 200u);
  for (int k : met) EXPECT_GE(k, 2);
  // Deterministic from (seed, epoch, index), for any thread count; another epoch draws anew.
  o.threads = 3;
  const Batch again = ImVoxelDataset(o).Get(0, 2);
  for (const BatchArray& a : b.arrays) EXPECT_TRUE(again.Find(a.name)->data == a.data) << a.name;
  bool differs = false;
  for (uint64_t e = 3; e < 8; ++e) differs |= ds.Get(0, e).Get<int32_t>("view_ids") != ids;
  EXPECT_TRUE(differs);
  // Fewer frames (4) than views: drawn with replacement (MultiViewPipeline).
  const Batch many = ImVoxelDataset(Options(Posed(), 9)).Get(0, 0);
  EXPECT_EQ(many.Get<int32_t>("view_ids").size(), 9u);
  for (int id : many.Get<int32_t>("view_ids")) EXPECT_LT(id, 4);
}

TEST_F(ImVoxelDatasetTest, BadInputNamesTheProblemAndWhatToRun) {
  TempDir tmp;
  auto error = [](const ImVoxelDatasetOptions& o) { return testing::ErrorOf([&] { ImVoxelDataset ds(o); }); };
  ImVoxelDatasetOptions o = Options(tmp / "none");
  EXPECT_NE(error(o).find("gtforge scannet images"), std::string::npos) << error(o);
  fs::create_directories(tmp / "empty");
  o.data.images = tmp / "empty";
  EXPECT_NE(error(o).find("holds no scene folders"), std::string::npos) << error(o);
  fs::create_directories(tmp / "noscene" / "scene0002_00");
  o.data.images = tmp / "noscene";
  EXPECT_NE(error(o).find("no index.json or intrinsic.txt"), std::string::npos) << error(o);
  // posed_images without a boxes folder: no axis alignment.
  o = Options(Mm());
  o.data.boxes.clear();
  EXPECT_NE(error(o).find("axis alignment"), std::string::npos) << error(o);
  // A scene with no images; a boxes folder without the scene's boxes.
  fs::create_directories(tmp / "noimg" / kScene);
  json index = json::parse(ReadFileBytes(Posed() / kScene / "index.json"));
  index["images"] = json::array();
  WriteFileAtomic(tmp / "noimg" / kScene / "index.json", index.dump());
  o = Options(tmp / "noimg");
  EXPECT_NE(error(o).find("no images"), std::string::npos) << error(o);
  o = Options(Posed());
  o.data.boxes = tmp / "empty";
  EXPECT_NE(error(o).find("run: gtforge scannet export"), std::string::npos) << error(o);
  // An image whose size differs from the scene's colour size.
  fs::copy(Posed(), tmp / "resized", fs::copy_options::recursive);
  Image8 small(40, 30, 3, 128);
  WriteJpeg(tmp / "resized" / kScene / "00002.jpg", small);
  o = Options(tmp / "resized", 4);
  const std::string e = testing::ErrorOf([&] { ImVoxelDataset(o).Get(0, 0); });
  EXPECT_NE(e.find("00002.jpg: image is 40x30, expected 80x60"), std::string::npos) << e;
  EXPECT_NE(testing::ErrorOf([&] { ImVoxelDataset(Options(Posed())).Get(1, 0); }).find("index 1 of 1"),
            std::string::npos);
}

TEST_F(ImVoxelDatasetTest, SampleCommandWritesNpyIndexAndSheets) {
  TempDir tmp;
  const fs::path out = tmp / "samples";
  const std::string base = "sample " + Q(Posed()) + " --boxes " + Q(Boxes()) + " --views 3 --rays 100 --seed 4";
  auto r = RunGtforge(base + " -o " + Q(out) + " --show -q --epoch 2");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  EXPECT_NE(r.output.find("1 sample(s)"), std::string::npos) << r.output;
  const json index = json::parse(ReadFileBytes(out / "index.json"));
  EXPECT_EQ(index["format"], "gtforge sample 1");
  const json& s = index["samples"][0];
  EXPECT_EQ(s["scene"], kScene);
  ImVoxelDatasetOptions o = Options(Posed());
  o.encoder.rays = 100;
  const Batch b = ImVoxelDataset(o).Get(0, 2);
  EXPECT_EQ(testing::NpyValues<int32_t>(out / s["arrays"]["pixel"]["file"].get<std::string>()), b.Get<int32_t>("pixel"));
  EXPECT_EQ(testing::NpyValues<int32_t>(out / s["arrays"]["valid_count"]["file"].get<std::string>()),
            b.Get<int32_t>("valid_count"));
  EXPECT_EQ(s["arrays"]["pixel"]["shape"], json({3, 40, 40, 16}));
  EXPECT_EQ(s["arrays"]["pixel"]["dtype"], "<i4");
  for (const char* png : {"show/000000_rays.png", "show/000000_valid.png"}) {
    const Image8 sheet = ReadPng8(out / png);
    EXPECT_GT(sheet.width, 100) << png;
  }
  // numpy reads every array as described.
  const std::string check =
      "import json, numpy as np, sys; d = sys.argv[1]; s = json.load(open(d + '/index.json'))['samples'][0]\n"
      "for n, a in s['arrays'].items():\n"
      "  x = np.load(d + '/' + a['file']); assert list(x.shape) == a['shape'] and x.dtype.str == a['dtype'], n\n";
  WriteFileAtomic(tmp / "check.py", check);
  EXPECT_EQ(std::system(("/usr/bin/python3 " + Q(tmp / "check.py") + " " + Q(out)).c_str()), 0);
  // Existing output needs --overwrite; usage errors exit 2; bad input exits 1 and writes nothing.
  EXPECT_EQ(RunGtforge(base + " -o " + Q(out) + " -q").exit_code, 1);
  EXPECT_EQ(RunGtforge(base + " -o " + Q(out) + " -q --overwrite").exit_code, 0);
  EXPECT_EQ(RunGtforge(base + " -o " + Q(tmp / "x") + " --voxels 0,4,4 -q").exit_code, 2);
  EXPECT_EQ(RunGtforge(base + " -o " + Q(tmp / "x") + " --encoder votenet -q").exit_code, 2);
  r = RunGtforge("sample " + Q(Mm()) + " -o " + Q(tmp / "x") + " -q");
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_NE(r.output.find("axis alignment"), std::string::npos) << r.output;
  EXPECT_FALSE(fs::exists(tmp / "x"));
}

}  // namespace
}  // namespace gtforge
