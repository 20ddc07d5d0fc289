// gtforge validate on the kinds other than BOP: ScanNet npy exports (VoteNet, mmdet3d, --layout
// both), posed images (`scannet images` and mmdet3d posed_images), fruxel volumes (scene output
// and Z-GAN) and SIXD 2017. For each: a dataset gtforge wrote is clean, one written here by hand
// where it makes the check independent, each seeded defect is caught by the right check, the kind
// is detected from the folder, and bad input exits 1.
#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <limits>
#include <nlohmann/json.hpp>
#include <opencv2/imgcodecs.hpp>

#include "formats/atomic_file.h"
#include "formats/image_io.h"
#include "formats/npy.h"
#include "formats/scene_spec_json.h"
#include "formats/sens_io.h"
#include "formats/sixd_io.h"
#include "tests/test_util.h"
#include "tools/pipelines/dataset_generator.h"
#include "tools/pipelines/validate.h"

namespace gtforge {
namespace {

namespace fs = std::filesystem;
using nlohmann::json;
using testing::Q;
using testing::RunGtforge;
using testing::TempDir;

ValidationReport Validate(const fs::path& root, const std::string& kind = "auto") {
  ValidateOptions o;
  o.dataset = root;
  o.kind = kind;
  o.threads = 2;
  return RunValidate(o);
}

std::string All(const ValidationReport& r) {
  std::string s;
  for (const Finding& f : r.sink.findings())
    s += "  " + std::string(f.severity == Severity::kError ? "error " : "warning ") + f.check + " " + f.file + ": " +
         f.message + "\n";
  return s;
}

// An error of `check` on a file whose name contains `file`.
bool Has(const ValidationReport& r, const std::string& check, const std::string& file, const std::string& text = "") {
  for (const Finding& f : r.sink.findings())
    if (f.check == check && f.severity == Severity::kError && f.file.find(file) != std::string::npos &&
        f.message.find(text) != std::string::npos)
      return true;
  return false;
}

void ExpectClean(const ValidationReport& r) {
  EXPECT_EQ(r.sink.errors(), 0) << All(r);
  EXPECT_EQ(r.sink.warnings(), 0) << All(r);
}

template <typename T>
std::vector<T> Values(const fs::path& p) { return testing::NpyValues<T>(p); }

fs::path SampleScans() { return testing::SourceDir() / "samples" / "scannet"; }

// ---------------------------------------------------------------- ScanNet exports

class ValidateScannetTest : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    dir_ = new TempDir;
    const auto r = RunGtforge("scannet export " + Q(SampleScans() / "scene0000_00") + " " + Q(SampleScans() / "scene0001_00") +
                              " -o " + Q(*dir_ / "both") + " --layout both -q -j 2");
    ASSERT_EQ(r.exit_code, 0) << r.output;
  }
  static void TearDownTestSuite() { delete dir_; }
  fs::path Copy(const std::string& sub, const std::string& name) {
    fs::copy(*dir_ / "both" / sub, *dir_ / name, fs::copy_options::recursive);
    return *dir_ / name;
  }
  static TempDir* dir_;
};
TempDir* ValidateScannetTest::dir_ = nullptr;

TEST_F(ValidateScannetTest, ExportsGtforgeWroteAreCleanInEveryLayout) {
  const ValidationReport both = Validate(*dir_ / "both");
  ExpectClean(both);
  EXPECT_EQ(both.frames_checked, 2);
  EXPECT_NE(both.detection.find("both checked"), std::string::npos) << both.detection;
  const ValidationReport vn = Validate(*dir_ / "both" / "votenet"), mm = Validate(*dir_ / "both" / "mmdet3d");
  EXPECT_EQ(vn.kind, "scannet-votenet");
  EXPECT_EQ(mm.kind, "scannet-mmdet3d");
  ExpectClean(vn);
  ExpectClean(mm);
  EXPECT_GT(vn.sink.tallies().at("boxes").items, 0);
  EXPECT_GT(mm.sink.tallies().at("axis_align").items, 0);
}

TEST_F(ValidateScannetTest, BoxShiftedFiveCentimetresIsCaught) {
  const fs::path d = Copy("votenet", "shifted");
  const fs::path box = d / "scene0000_00_bbox.npy";
  std::vector<double> rows = Values<double>(box);
  rows[0] += 0.05;  // row 0 centre x
  WriteNpy(box, NpyDtype::kF8, {rows.size() / 7, 7}, rows.data(), rows.size() * 8);
  const ValidationReport r = Validate(d);
  EXPECT_TRUE(Has(r, "boxes", "scene0000_00_bbox.npy", "row 0")) << All(r);
  EXPECT_EQ(r.sink.errors(), 1) << All(r);
}

TEST_F(ValidateScannetTest, WrongDtypeCountsLabelAndAxisAlignmentAreCaught) {
  const fs::path d = Copy("mmdet3d", "broken");
  // _vert as float64, _ins_label one short, a wall (nyu40 1) box, a tilted axis alignment.
  const std::vector<float> v32 = Values<float>(d / "scene0000_00_vert.npy");
  const std::vector<double> v64(v32.begin(), v32.end());
  WriteNpy(d / "scene0000_00_vert.npy", NpyDtype::kF8, {v64.size() / 6, 6}, v64.data(), v64.size() * 8);
  std::vector<uint32_t> ins = Values<uint32_t>(d / "scene0001_00_ins_label.npy");
  ins.pop_back();
  WriteNpy(d / "scene0001_00_ins_label.npy", NpyDtype::kU4, {ins.size()}, ins.data(), ins.size() * 4);
  std::vector<double> rows = Values<double>(d / "scene0001_00_aligned_bbox.npy");
  rows[6] = 1;
  WriteNpy(d / "scene0001_00_aligned_bbox.npy", NpyDtype::kF8, {rows.size() / 7, 7}, rows.data(), rows.size() * 8);
  std::vector<double> a = Values<double>(d / "scene0000_00_axis_align_matrix.npy");
  const double c = std::cos(0.1), s = std::sin(0.1);  // then a rotation about x by 0.1 rad
  std::vector<double> tilted = a;
  for (int col = 0; col < 4; ++col) {
    tilted[4 + col] = c * a[4 + col] - s * a[8 + col];
    tilted[8 + col] = s * a[4 + col] + c * a[8 + col];
  }
  WriteNpy(d / "scene0000_00_axis_align_matrix.npy", NpyDtype::kF8, {4, 4}, tilted.data(), 16 * 8);
  const ValidationReport r = Validate(d);
  EXPECT_TRUE(Has(r, "dtype_shape", "scene0000_00_vert.npy", "'<f8' of shape")) << All(r);
  EXPECT_TRUE(Has(r, "counts", "scene0001_00_ins_label.npy")) << All(r);
  EXPECT_TRUE(Has(r, "labels", "scene0001_00_aligned_bbox.npy", "label 1 ")) << All(r);
  EXPECT_TRUE(Has(r, "axis_align", "scene0000_00_axis_align_matrix.npy", "not a rotation about z")) << All(r);
}

// A VoteNet folder written here with hand-computed boxes (files by hand, independent of
// formats/npy.h): instance 1 (chair, nyu40 5) spans (0,0,0)..(1,2,3), instance 2 (wall, nyu40 1)
// gets no box, instance 3 (table, 7) spans (-1,-1,0)..(-0.5,0,0.25).
// drop_table_points: instance 3's points unlabelled (as a subset that missed it would leave it);
// drop_chair_box: the chair's row left out of _bbox.npy.
void WriteHandMadeVotenet(const fs::path& dir, double shift_table_box, bool drop_table_points = false,
                          bool drop_chair_box = false) {
  const std::vector<std::array<float, 3>> pts = {{0, 0, 0}, {1, 2, 3}, {0.5f, 1, 1}, {5, 5, 5}, {-1, -1, 0}, {-0.5f, 0, 0.25f}, {9, 9, 9}};
  std::vector<uint32_t> sem = {5, 5, 5, 1, 7, 7, 0}, ins = {1, 1, 1, 2, 3, 3, 0};
  if (drop_table_points) sem[4] = sem[5] = ins[4] = ins[5] = 0;
  std::vector<float> vert;
  for (const auto& p : pts) vert.insert(vert.end(), {p[0], p[1], p[2], 10, 20, 30});
  std::vector<double> bbox = {0.5, 1, 1.5, 1, 2, 3, 5, -0.75 + shift_table_box, -0.5, 0.125, 0.5, 1, 0.25, 7};
  if (drop_chair_box) bbox.erase(bbox.begin(), bbox.begin() + 7);
  const std::string rows = std::to_string(bbox.size() / 7);
  auto put = [&](const std::string& name, const std::string& dict, const void* data, size_t bytes) {
    WriteFileAtomic(dir / name, testing::NpyHeaderV1(dict) + std::string(static_cast<const char*>(data), bytes));
  };
  put("scene0100_00_vert.npy", "{'descr': '<f4', 'fortran_order': False, 'shape': (7, 6), }", vert.data(), vert.size() * 4);
  put("scene0100_00_sem_label.npy", "{'descr': '<u4', 'fortran_order': False, 'shape': (7,), }", sem.data(), 28);
  put("scene0100_00_ins_label.npy", "{'descr': '<u4', 'fortran_order': False, 'shape': (7,), }", ins.data(), 28);
  put("scene0100_00_bbox.npy", "{'descr': '<f8', 'fortran_order': False, 'shape': (" + rows + ", 7), }", bbox.data(),
      bbox.size() * 8);
}

TEST(ValidateScannet, HandMadeVotenetFolderAgreesAndItsBadBoxIsNamed) {
  TempDir dir;
  WriteHandMadeVotenet(dir.path(), 0);
  ExpectClean(Validate(dir.path()));
  TempDir bad;
  WriteHandMadeVotenet(bad.path(), 0.01);
  const ValidationReport r = Validate(bad.path());
  EXPECT_TRUE(Has(r, "boxes", "scene0100_00_bbox.npy", "row 1 (instance 3)")) << All(r);
  EXPECT_EQ(r.sink.errors(), 1) << All(r);
}

TEST(ValidateScannet, BoxWithoutPointsIsAWarningAndPointsWithoutBoxAnError) {
  TempDir subset, missing;
  WriteHandMadeVotenet(subset.path(), 0, /*drop_table_points=*/true);
  const ValidationReport s = Validate(subset.path());
  EXPECT_EQ(s.sink.errors(), 0) << All(s);
  ASSERT_EQ(s.sink.warnings(), 1) << All(s);
  EXPECT_NE(s.sink.findings()[0].message.find("1 without any point"), std::string::npos) << All(s);
  WriteHandMadeVotenet(missing.path(), 0, false, /*drop_chair_box=*/true);
  const ValidationReport m = Validate(missing.path());
  EXPECT_TRUE(Has(m, "boxes", "scene0100_00_bbox.npy", "instance 1 (nyu40 5) has points but no box row")) << All(m);
  EXPECT_EQ(m.sink.errors(), 1) << All(m);
}

TEST(ValidateScannet, MaxPointsExportBoxesAreWarningsNotErrors) {
  TempDir dir;
  const auto e = RunGtforge("scannet export " + Q(SampleScans() / "scene0000_00") + " -o " + Q(dir / "sub") +
                            " --max-points 300 -q");
  ASSERT_EQ(e.exit_code, 0) << e.output;
  const ValidationReport r = Validate(dir / "sub");
  EXPECT_EQ(r.sink.errors(), 0) << All(r);
  const auto cli = RunGtforge("validate " + Q(dir / "sub") + " -q");
  EXPECT_EQ(cli.exit_code, 0) << cli.output;
}

// ---------------------------------------------------------------- posed images

// A .sens of 6 frames (20x16 colour, 8x6 depth), frame 3 with ScanNet's invalid pose.
void WriteScan(const fs::path& folder, const std::string& scene) {
  SensHeader h;
  h.sensor_name = "StructureSensor";
  h.intrinsic_color = {18, 0, 9.5f, 0, 0, 18, 7.5f, 0, 0, 0, 1, 0, 0, 0, 0, 1};
  h.intrinsic_depth = {7, 0, 3.5f, 0, 0, 7, 2.5f, 0, 0, 0, 1, 0, 0, 0, 0, 1};
  h.color_width = 20, h.color_height = 16, h.depth_width = 8, h.depth_height = 6;
  SensWriter w(folder / (scene + ".sens"), h);
  for (int i = 0; i < 6; ++i) {
    cv::Mat img(16, 20, CV_8UC3, cv::Scalar(20 * i, 100, 200));
    std::vector<uchar> buf;
    cv::imencode(".jpg", img, buf);
    const double a = 0.2 * i;
    SensMatrix m = {static_cast<float>(std::cos(a)), static_cast<float>(-std::sin(a)), 0, 0.5f * i,
                    static_cast<float>(std::sin(a)), static_cast<float>(std::cos(a)), 0, 1, 0, 0, 1, 1.5f, 0, 0, 0, 1};
    if (i == 3) m[0] = -std::numeric_limits<float>::infinity();
    w.AddFrame(m, i, i, std::string(buf.begin(), buf.end()), Image16(8, 6, 1, static_cast<uint16_t>(1000 + i)));
  }
  w.Close();
  WriteFileAtomic(folder / (scene + ".txt"), "axisAlignment = 0 -1 0 2.5 1 0 0 -1 0 0 1 0.25 0 0 0 1\n");
}

class ValidatePosedImagesTest : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    dir_ = new TempDir;
    WriteScan(*dir_ / "scans" / "scene0005_00", "scene0005_00");
    const auto r = RunGtforge("scannet images " + Q(*dir_ / "scans" / "scene0005_00") + " -o " + Q(*dir_ / "posed") +
                              " --frames 0 --depth -q");
    ASSERT_EQ(r.exit_code, 0) << r.output;
  }
  static void TearDownTestSuite() { delete dir_; }
  fs::path Copy(const std::string& name) {
    fs::copy(*dir_ / "posed", *dir_ / name, fs::copy_options::recursive);
    return *dir_ / name;
  }
  static fs::path Scene(const fs::path& root) { return root / "scene0005_00"; }
  static TempDir* dir_;
};
TempDir* ValidatePosedImagesTest::dir_ = nullptr;

TEST_F(ValidatePosedImagesTest, ScannetImagesOutputIsClean) {
  const ValidationReport r = Validate(*dir_ / "posed");
  EXPECT_EQ(r.kind, "posed-images");
  ExpectClean(r);
  EXPECT_EQ(r.frames_checked, 5);  // the invalid pose was dropped by scannet images
  EXPECT_EQ(r.sink.tallies().at("depth").items, 5);
}

TEST_F(ValidatePosedImagesTest, NonRigidPoseTruncatedImageAndMissingDepthAreCaught) {
  const fs::path d = Copy("bad");
  json index = json::parse(ReadFileBytes(Scene(d) / "index.json"));
  for (int k : {0, 5, 10}) index["images"][1]["camera_to_world"][k] = index["images"][1]["camera_to_world"][k].get<double>() * 1.1;
  WriteFileAtomic(Scene(d) / "index.json", index.dump(1));
  const std::string jpg = ReadFileBytes(Scene(d) / "00002.jpg");
  WriteFileAtomic(Scene(d) / "00002.jpg", jpg.substr(0, jpg.size() / 2));
  fs::remove(Scene(d) / "00004.png");
  const ValidationReport r = Validate(d);
  EXPECT_TRUE(Has(r, "poses", "index.json", "00001.jpg: camera_to_world rotation")) << All(r);
  EXPECT_TRUE(Has(r, "index", "00001.txt", "differs from index.json")) << All(r);
  EXPECT_TRUE(Has(r, "images", "00002.jpg", "JPEG")) << All(r);
  EXPECT_TRUE(Has(r, "depth", "00004.png", "missing")) << All(r);
}

TEST_F(ValidatePosedImagesTest, Mmdet3dPosedImagesLayout) {
  // The same files without index.json are mmdet3d's layout; ScanNet's -inf pose is a warning there
  // (mmdet3d skips the frame), a pose without its image an error.
  const fs::path d = Copy("mmdet3d");
  fs::remove(Scene(d) / "index.json");
  const ValidationReport clean = Validate(d);
  EXPECT_EQ(clean.kind, "posed-images");
  EXPECT_NE(clean.detection.find("mmdet3d posed_images"), std::string::npos) << clean.detection;
  ExpectClean(clean);
  WriteFileAtomic(Scene(d) / "00000.txt", "-inf -inf -inf -inf\n-inf -inf -inf -inf\n-inf -inf -inf -inf\n-inf -inf -inf -inf\n");
  WriteFileAtomic(Scene(d) / "00099.txt", ReadFileBytes(Scene(d) / "00001.txt"));
  const ValidationReport r = Validate(d);
  EXPECT_TRUE(Has(r, "layout", "00099.txt", "has no image")) << All(r);
  EXPECT_EQ(r.sink.errors(), 1) << All(r);
  EXPECT_EQ(r.sink.warnings(), 1) << All(r);
  // A second scene without its intrinsic.txt is named, not skipped.
  fs::copy(Scene(d), d / "scene0006_00", fs::copy_options::recursive);
  fs::remove(d / "scene0006_00" / "intrinsic.txt");
  EXPECT_TRUE(Has(Validate(d), "intrinsics", "scene0006_00", "no intrinsic.txt")) << All(Validate(d));
}

// ---------------------------------------------------------------- fruxel, SIXD (rendered here)

json TinySpec() {
  json spec = testing::SmallSpec();
  spec["scenes"] = 1;
  spec["frames_per_scene"] = 2;
  return spec;
}

void Render(const fs::path& out, DatasetLayout layout, const TempDir& dir) {
  const fs::path spec_path = dir / ("spec_" + out.filename().string() + ".json");
  WriteFileAtomic(spec_path, TinySpec().dump());
  GeneratorOptions o;
  o.output = out;
  o.threads = 2;
  o.layout = layout;
  DatasetGenerator(ParseSceneSpec(spec_path)).Run(o);
}

class ValidateRenderedKindsTest : public ::testing::Test {
 protected:
  static void SetUpTestSuite() { dir_ = new TempDir; }
  static void TearDownTestSuite() { delete dir_; }
  // Rendered on first use (ctest runs each test in its own process): "bop" with its fruxel
  // volumes and "zgan", or "sixd".
  static void Need(const std::string& what) {
    if (fs::exists(*dir_ / what)) return;
    if (what == "sixd") return Render(*dir_ / "sixd", DatasetLayout::kSixd, *dir_);
    Render(*dir_ / "bop", DatasetLayout::kBop, *dir_);
    const auto r = RunGtforge("fruxel " + Q(*dir_ / "bop") + " --near 0.2 --far 1.2 --slices 32 --downsample 2 "
                              "--labels instance -j 2 -q --zgan " + Q(*dir_ / "zgan"));
    ASSERT_EQ(r.exit_code, 0) << r.output;
  }
  fs::path Copy(const std::string& from, const std::string& name) {
    Need(from);
    fs::copy(*dir_ / from, *dir_ / name, fs::copy_options::recursive);
    return *dir_ / name;
  }
  static fs::path Volume(const fs::path& root, int im) {
    return root / "train_pbr" / "000000" / "fruxel" / ("00000" + std::to_string(im) + ".npy");
  }
  // Rolls a (H, W, D) '<u2' volume by `di` columns and `dk` slices.
  static void Roll(const fs::path& file, int di, int dk) {
    const NpyArray a = ReadNpy(file);
    const size_t H = a.shape[0], W = a.shape[1], D = a.shape[2];
    std::vector<uint16_t> in(a.size()), out(a.size(), 0);
    std::memcpy(in.data(), a.data.data(), a.data.size());
    for (size_t j = 0; j < H; ++j)
      for (size_t i = 0; i < W; ++i)
        for (size_t k = 0; k < D; ++k) out[(j * W + (i + di) % W) * D + (k + dk) % D] = in[(j * W + i) * D + k];
    WriteNpy(file, NpyDtype::kU2, a.shape, out.data(), out.size() * 2);
  }
  static TempDir* dir_;
};
TempDir* ValidateRenderedKindsTest::dir_ = nullptr;

TEST_F(ValidateRenderedKindsTest, FruxelVolumesGtforgeWroteAreClean) {
  Need("bop");
  EXPECT_EQ(DetectDatasetKind(*dir_ / "bop").kind, "bop");
  EXPECT_NE(DetectDatasetKind(*dir_ / "bop").because.find("--kind fruxel"), std::string::npos);
  const ValidationReport r = Validate(*dir_ / "bop", "fruxel");
  ExpectClean(r);
  EXPECT_EQ(r.frames_checked, 2);
  EXPECT_EQ(r.sink.tallies().at("front_depth").items, 2);
  const ValidationReport z = Validate(*dir_ / "zgan");
  EXPECT_EQ(z.kind, "fruxel");
  ExpectClean(z);
}

TEST_F(ValidateRenderedKindsTest, FruxelSeededDefectsAreCaught) {
  const fs::path d = Copy("bop", "fruxel_bad");
  Roll(Volume(d, 0), 2, 0);  // two columns sideways: silhouette
  Roll(Volume(d, 1), 0, 3);  // three slices deeper: front depth
  const ValidationReport r = Validate(d, "fruxel");
  EXPECT_TRUE(Has(r, "silhouette", "fruxel/000000.npy", "occupied outside every mask")) << All(r);
  EXPECT_TRUE(Has(r, "front_depth", "fruxel/000001.npy", "more than one slice")) << All(r);
  EXPECT_FALSE(Has(r, "silhouette", "fruxel/000001.npy")) << All(r);
  ValidateOptions o;
  o.dataset = d;
  o.kind = "fruxel";
  o.report_dir = *dir_ / "fruxel_report";
  const ValidationReport pictured = RunValidate(o);
  ASSERT_EQ(pictured.figures.size(), 2u);
  EXPECT_EQ(pictured.figures[0].images.size(), 2u);  // the column map and the stored RGB
  const std::string html = ReadFileBytes(*dir_ / "fruxel_report" / "report.html");
  EXPECT_NE(html.find("fruxel columns"), std::string::npos);
  // Occupancy bytes where '<u2' instance labels are stated, and a missing volume.
  const NpyArray a = ReadNpy(Volume(d, 0));
  const std::vector<uint8_t> narrow(a.size(), 0);
  WriteNpy(Volume(d, 0), NpyDtype::kU1, a.shape, narrow.data(), narrow.size());
  fs::remove(Volume(d, 1));
  const ValidationReport r2 = Validate(d, "fruxel");
  EXPECT_TRUE(Has(r2, "dtype_shape", "fruxel/000000.npy", "'|u1'")) << All(r2);
  EXPECT_TRUE(Has(r2, "ids", "fruxel/000001.npy", "missing")) << All(r2);
  // scene_fruxel.json whose slice thickness does not follow from near, far and slices.
  const fs::path meta = d / "train_pbr" / "000000" / "scene_fruxel.json";
  json j = json::parse(ReadFileBytes(meta));
  j["slice_thickness"] = j["slice_thickness"].get<double>() * 2;
  WriteFileAtomic(meta, j.dump(1));
  const ValidationReport r3 = Validate(d, "fruxel");
  EXPECT_TRUE(Has(r3, "schema", "scene_fruxel.json", "slice_thickness")) << All(r3);
  fs::create_directories(d / "train_pbr" / "000007");
  fs::copy(d / "train_pbr" / "000000" / "fruxel", d / "train_pbr" / "000007" / "fruxel", fs::copy_options::recursive);
  EXPECT_TRUE(Has(Validate(d, "fruxel"), "layout", "train_pbr/000007/fruxel", "without scene_fruxel.json"));
}

TEST_F(ValidateRenderedKindsTest, ZganImageOfTheWrongSizeIsCaught) {
  const fs::path d = Copy("zgan", "zgan_bad");
  const fs::path img = d / "ColorImages" / "train_pbr_000000_000001.png";
  WritePng(img, Image8(100, 96, 3, 7));
  const ValidationReport r = Validate(d);
  EXPECT_TRUE(Has(r, "images", "train_pbr_000000_000001.png", "integer multiple")) << All(r);
  EXPECT_EQ(r.sink.errors(), 1) << All(r);
}

TEST_F(ValidateRenderedKindsTest, SixdDatasetIsCleanAndItsDefectsAreCaught) {
  Need("sixd");
  const ValidationReport clean = Validate(*dir_ / "sixd");
  EXPECT_EQ(clean.kind, "sixd");
  ExpectClean(clean);
  EXPECT_GT(clean.sink.tallies().at("pose_mask").items, 0);
  EXPECT_GT(clean.sink.tallies().at("gt_info").items, 0);
  const fs::path d = Copy("sixd", "sixd_bad");
  const fs::path gt_path = d / "train_pbr" / "00" / "gt.yml";
  SixdGt gt = ReadSixdGt(gt_path);
  gt.poses.at(1)[0].cam_from_model.translation.z() += 0.003;  // 3 mm along the view axis
  std::map<int, std::vector<GtInfo>> info;
  for (const auto& [im, boxes] : gt.obj_bb)
    for (const auto& b : boxes) info[im].emplace_back().bbox_obj = b;
  info.at(0)[0].bbox_obj[0] += 2;  // obj_bb off by 2 px
  WriteSixdGt(gt_path, gt.poses, info);
  const ValidationReport r = Validate(d);
  EXPECT_TRUE(Has(r, "gt_info", "gt.yml", "0[0].obj_bb")) << All(r);
  EXPECT_TRUE(Has(r, "pose_depth", "gt.yml")) << All(r);
  const auto fix = RunGtforge("validate " + Q(d) + " --fix -q");
  EXPECT_EQ(fix.exit_code, 2) << fix.output;
}

// ---------------------------------------------------------------- detection and bad input

TEST(ValidateKinds, BadInputExitsOne) {
  TempDir dir;
  fs::create_directories(dir / "empty_scene");
  WriteFileAtomic(dir / "notes.txt", "x");
  auto r = RunGtforge("validate " + Q(dir.path()) + " -q");
  EXPECT_EQ(r.exit_code, 1) << r.output;
  EXPECT_NE(r.output.find("not a dataset gtforge knows"), std::string::npos) << r.output;
  for (const char* kind : {"scannet-votenet", "posed-images", "fruxel"}) {
    r = RunGtforge("validate " + Q(dir.path()) + " --kind " + kind + " -q");
    EXPECT_EQ(r.exit_code, 1) << kind << ": " << r.output;
    EXPECT_NE(r.output.find(dir.path().string()), std::string::npos) << r.output;
  }
  // A truncated .npy is a finding (exit 3), named.
  WriteHandMadeVotenet(dir.path(), 0);
  const std::string v = ReadFileBytes(dir / "scene0100_00_vert.npy");
  WriteFileAtomic(dir / "scene0100_00_vert.npy", v.substr(0, v.size() - 10));
  r = RunGtforge("validate " + Q(dir.path()) + " -q -o " + Q(dir / "report"));
  EXPECT_EQ(r.exit_code, 3) << r.output;
  EXPECT_NE(r.output.find("error dtype_shape: scene0100_00_vert.npy"), std::string::npos) << r.output;
  const json report = json::parse(ReadFileBytes(dir / "report" / "report.json"));
  EXPECT_EQ(report["kind"], "scannet-votenet");
  EXPECT_EQ(report["summary"][0]["check"], "layout");
  EXPECT_NE(ReadFileBytes(dir / "report" / "report.html").find("dtype_shape"), std::string::npos);
}

}  // namespace
}  // namespace gtforge
