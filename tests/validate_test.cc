// gtforge validate: a dataset `render` writes is clean (exit 0, no finding), and each corruption
// made here in a copy of it is caught and named by the right check; a dataset rendered with
// OpenGL pixel centres is diagnosed as such; --fix rewrites what is derivable; exit codes.
#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <cmath>
#include <nlohmann/json.hpp>

#include "formats/atomic_file.h"
#include "formats/image_io.h"
#include "formats/scene_spec_json.h"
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

// SmallSpec at 256x192 (f = 300): large enough that a 1 degree rotation of the box moves its
// outline by ~1 px.
json ValidateSpec() {
  json spec = testing::SmallSpec();
  spec["camera"] = {{"K", {300, 0, 127.5, 0, 300, 95.5, 0, 0, 1}}, {"width", 256}, {"height", 192}};
  spec["frames_per_scene"] = 2;
  return spec;
}

void Render(const json& spec, const fs::path& out, const TempDir& dir) {
  const fs::path spec_path = dir / ("spec_" + out.filename().string() + ".json");
  WriteFileAtomic(spec_path, spec.dump());
  GeneratorOptions o;
  o.output = out;
  o.threads = 2;
  DatasetGenerator(ParseSceneSpec(spec_path)).Run(o);
}

class ValidateTest : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    dir_ = new TempDir;
    Render(ValidateSpec(), *dir_ / "clean", *dir_);
  }
  static void TearDownTestSuite() { delete dir_; }

  // A fresh copy of the clean dataset.
  fs::path Copy(const std::string& name) {
    const fs::path to = *dir_ / name;
    fs::copy(*dir_ / "clean", to, fs::copy_options::recursive);
    return to;
  }
  static fs::path Scene0(const fs::path& root) { return root / "train_pbr" / "000000"; }

  static ValidationReport Validate(const fs::path& root, bool fix = false) {
    ValidateOptions o;
    o.dataset = root;
    o.threads = 2;
    o.fix = fix;
    return RunValidate(o);
  }
  static json Load(const fs::path& p) { return json::parse(ReadFileBytes(p)); }
  static void Save(const fs::path& p, const json& j) { WriteFileAtomic(p, j.dump(1)); }

  // The gt of scene 0 im 0 with the most visible pixels (optionally of one obj_id).
  static int MostVisibleGt(const fs::path& root, int obj_id = -1) {
    const json info = Load(Scene0(root) / "scene_gt_info.json")["0"];
    const json gt = Load(Scene0(root) / "scene_gt.json")["0"];
    int best = -1, best_px = 0;
    for (size_t g = 0; g < info.size(); ++g) {
      if (obj_id >= 0 && gt[g]["obj_id"] != obj_id) continue;
      if (info[g]["px_count_visib"].get<int>() > best_px) best = static_cast<int>(g), best_px = info[g]["px_count_visib"];
    }
    return best;
  }

  static std::string All(const ValidationReport& r) {
    std::string s;
    for (const Finding& f : r.sink.findings()) s += "  " + f.check + " " + f.file + " " + FindingIds(f) + ": " + f.message + "\n";
    return s;
  }
  // An unfixed error of `check` whose message contains `text`, at (im, gt) of scene 0 when given.
  static bool Has(const ValidationReport& r, const std::string& check, const std::string& text, int im = -1, int gt = -1) {
    for (const Finding& f : r.sink.findings())
      if (f.check == check && f.severity == Severity::kError && !f.fixed &&
          f.message.find(text) != std::string::npos && (im < 0 || (f.scene_id == 0 && f.im_id == im)) &&
          (gt < 0 || f.gt_id == gt))
        return true;
    return false;
  }

  static TempDir* dir_;
};
TempDir* ValidateTest::dir_ = nullptr;

TEST_F(ValidateTest, CleanDatasetHasNoFindingAndExitsZero) {
  const ValidationReport r = Validate(*dir_ / "clean");
  EXPECT_EQ(r.kind, "bop");
  EXPECT_EQ(r.frames_checked, 4);
  EXPECT_TRUE(r.sink.findings().empty()) << All(r);
  for (const char* check : {"pose_mask", "pose_depth", "gt_info", "models_info", "masks", "images", "test_targets"})
    EXPECT_GT(r.sink.tallies().at(check).items, 0) << check;
  const auto cli = RunGtforge("validate " + Q(*dir_ / "clean") + " -q -o " + Q(*dir_ / "clean_report"));
  EXPECT_EQ(cli.exit_code, 0) << cli.output;
  EXPECT_NE(cli.output.find("CLEAN"), std::string::npos) << cli.output;
  const json report = Load(*dir_ / "clean_report" / "report.json");
  EXPECT_EQ(report["findings"].size(), 0u);
  EXPECT_EQ(report["kind"], "bop");
  const std::string html = ReadFileBytes(*dir_ / "clean_report" / "report.html");
  EXPECT_NE(html.find("pose_mask"), std::string::npos);
}

TEST_F(ValidateTest, PoseShiftedThreeMillimetres) {
  const fs::path d = Copy("shift3mm");
  const int g = MostVisibleGt(d);
  json gt = Load(Scene0(d) / "scene_gt.json");
  gt["0"][g]["cam_t_m2c"][0] = gt["0"][g]["cam_t_m2c"][0].get<double>() + 3.0;
  Save(Scene0(d) / "scene_gt.json", gt);
  const ValidationReport r = Validate(d);
  EXPECT_TRUE(Has(r, "pose_mask", "IoU of the stored mask", 0, g)) << All(r);
}

TEST_F(ValidateTest, PoseRotatedOneDegree) {
  const fs::path d = Copy("rot1deg");
  const int g = MostVisibleGt(d, 2);  // the box: the torus and the sphere are symmetric
  ASSERT_GE(g, 0);
  json gt = Load(Scene0(d) / "scene_gt.json");
  Eigen::Matrix3d R;
  for (int i = 0; i < 9; ++i) R(i / 3, i % 3) = gt["0"][g]["cam_R_m2c"][i];
  R = Eigen::AngleAxisd(M_PI / 180, Eigen::Vector3d::UnitX()).toRotationMatrix() * R;
  for (int i = 0; i < 9; ++i) gt["0"][g]["cam_R_m2c"][i] = R(i / 3, i % 3);
  Save(Scene0(d) / "scene_gt.json", gt);
  const ValidationReport r = Validate(d);
  EXPECT_TRUE(r.exact) << "a folder gtforge render wrote is checked in exact mode";
  EXPECT_TRUE(Has(r, "pose_depth", "differs slightly", 0, g)) << All(r);
  EXPECT_EQ(r.sink.tallies().at("rotation").failures, 0) << "a rotated R is still a rotation";
}

TEST_F(ValidateTest, DepthScaleTenTimesTooLarge) {
  const fs::path d = Copy("depth_scale");
  json cam = Load(Scene0(d) / "scene_camera.json");
  for (auto& [im, e] : cam.items()) e["depth_scale"] = e["depth_scale"].get<double>() * 10;
  Save(Scene0(d) / "scene_camera.json", cam);
  const ValidationReport r = Validate(d);
  EXPECT_TRUE(Has(r, "pose_depth", "off by that factor", 0)) << All(r);
  bool ratio_ten = false;
  for (const Finding& f : r.sink.findings())
    if (f.check == "pose_depth") ratio_ten |= std::abs(f.numbers["median_ratio"].get<double>() - 10) < 0.05;
  EXPECT_TRUE(ratio_ten) << All(r);
}

TEST_F(ValidateTest, MasksOfTwoObjectsSwapped) {
  const fs::path d = Copy("swapped");
  const json info = Load(Scene0(d) / "scene_gt_info.json")["0"];
  std::vector<int> visible;
  for (size_t g = 0; g < info.size(); ++g)
    if (info[g]["visib_fract"].get<double>() > 0.9) visible.push_back(static_cast<int>(g));
  ASSERT_GE(visible.size(), 2u) << info.dump();
  const int a = visible[0], b = visible[1];
  for (const char* folder : {"mask", "mask_visib"}) {
    const fs::path pa = Scene0(d) / folder / ("000000_00000" + std::to_string(a) + ".png");
    const fs::path pb = Scene0(d) / folder / ("000000_00000" + std::to_string(b) + ".png");
    const fs::path tmp = Scene0(d) / folder / "swap.tmp";
    fs::rename(pa, tmp);
    fs::rename(pb, pa);
    fs::rename(tmp, pb);
  }
  const ValidationReport r = Validate(d);
  EXPECT_TRUE(Has(r, "pose_mask", "swapped", 0, a)) << All(r);
  EXPECT_TRUE(Has(r, "pose_mask", "swapped", 0, b)) << All(r);
}

TEST_F(ValidateTest, MaskShiftedByOnePixel) {
  const fs::path d = Copy("mask_shift");
  const int g = MostVisibleGt(d);
  const fs::path p = Scene0(d) / "mask" / ("000000_00000" + std::to_string(g) + ".png");
  const Image8 m = ReadPng8(p);
  Image8 shifted(m.width, m.height, 1, 0);
  for (int y = 0; y < m.height; ++y)
    for (int x = 1; x < m.width; ++x) shifted.at(x, y) = m.at(x - 1, y);
  WritePng(p, shifted);
  const ValidationReport r = Validate(d);
  EXPECT_TRUE(Has(r, "pose_mask", "offset by (+1, +0) px", 0, g)) << All(r);
}

TEST_F(ValidateTest, VisibFractEdited) {
  const fs::path d = Copy("visib_fract");
  json info = Load(Scene0(d) / "scene_gt_info.json");
  int g = 0;
  while (info["1"][g]["visib_fract"].get<double>() < 0.5) ++g;
  info["1"][g]["visib_fract"] = info["1"][g]["visib_fract"].get<double>() * 0.9;
  Save(Scene0(d) / "scene_gt_info.json", info);
  const ValidationReport r = Validate(d);
  EXPECT_TRUE(Has(r, "gt_info", "visib_fract", 1, g)) << All(r);
  EXPECT_EQ(r.sink.tallies().at("gt_info").failures, 1) << All(r);
  // --fix rewrites scene_gt_info.json (the old one kept as .bak) and leaves images alone.
  const auto images_before = testing::Snapshot(Scene0(d) / "rgb");
  const ValidationReport fixed = Validate(d, /*fix=*/true);
  EXPECT_EQ(fixed.sink.errors(), 0) << All(fixed);
  EXPECT_TRUE(fs::exists(Scene0(d) / "scene_gt_info.json.bak"));
  EXPECT_EQ(Load(Scene0(d) / "scene_gt_info.json.bak"), info);
  EXPECT_EQ(testing::Snapshot(Scene0(d) / "rgb"), images_before);
  EXPECT_EQ(ReadFileBytes(Scene0(d) / "scene_gt_info.json"), ReadFileBytes(Scene0(*dir_ / "clean") / "scene_gt_info.json"));
  const ValidationReport again = Validate(d);
  EXPECT_EQ(again.sink.errors(), 0) << All(again);
}

TEST_F(ValidateTest, ModelDiameterOffByHalfAPercent) {
  const fs::path d = Copy("diameter");
  json info = Load(d / "models" / "models_info.json");
  info["1"]["diameter"] = info["1"]["diameter"].get<double>() * 1.005;
  Save(d / "models" / "models_info.json", info);
  const ValidationReport r = Validate(d);
  bool named = false;
  for (const Finding& f : r.sink.findings())
    named |= f.check == "models_info" && f.obj_id == 1 && f.numbers["field"] == "diameter";
  EXPECT_TRUE(named) << All(r);
  EXPECT_EQ(r.sink.errors(), 1) << All(r);
  const ValidationReport fixed = Validate(d, /*fix=*/true);
  EXPECT_EQ(fixed.sink.errors(), 0) << All(fixed);
  EXPECT_EQ(Validate(d).sink.errors(), 0);
}

TEST_F(ValidateTest, MissingImage) {
  const fs::path d = Copy("missing_image");
  fs::remove(Scene0(d) / "rgb" / "000001.png");
  const ValidationReport r = Validate(d);
  EXPECT_TRUE(Has(r, "ids", "has no rgb image", 1)) << All(r);
}

TEST_F(ValidateTest, TruncatedPng) {
  const fs::path d = Copy("truncated");
  const fs::path p = Scene0(d) / "depth" / "000000.png";
  const std::string bytes = ReadFileBytes(p);
  WriteFileAtomic(p, bytes.substr(0, bytes.size() / 2));
  const ValidationReport r = Validate(d);
  EXPECT_TRUE(Has(r, "images", "PNG", 0)) << All(r);
  const auto cli = RunGtforge("validate " + Q(d) + " -q");
  EXPECT_EQ(cli.exit_code, 3) << cli.output;
  EXPECT_NE(cli.output.find("depth/000000.png"), std::string::npos) << cli.output;
}

TEST_F(ValidateTest, ImageOfSceneGtMissingFromSceneGtInfo) {
  const fs::path d = Copy("gt_info_id");
  json info = Load(Scene0(d) / "scene_gt_info.json");
  info.erase("1");
  Save(Scene0(d) / "scene_gt_info.json", info);
  const ValidationReport r = Validate(d);
  EXPECT_TRUE(Has(r, "ids", "no entry for im_id 1", 1)) << All(r);
}

TEST_F(ValidateTest, UnknownKeyIsAWarningOnly) {
  const fs::path d = Copy("unknown_key");
  json cam = Load(Scene0(d) / "scene_camera.json");
  cam["0"]["elev"] = 30;
  Save(Scene0(d) / "scene_camera.json", cam);
  const ValidationReport r = Validate(d);
  EXPECT_EQ(r.sink.errors(), 0) << All(r);
  ASSERT_EQ(r.sink.warnings(), 1) << All(r);
  EXPECT_NE(r.sink.findings()[0].message.find("\"elev\""), std::string::npos);
  EXPECT_EQ(RunGtforge("validate " + Q(d) + " -q").exit_code, 0);
}

// A dataset gtforge did not write as such: rendered with pixel centres at (u + 0.5, v + 0.5) in
// K's frame (OpenGL, as bop_toolkit's renderers) by shifting the principal point by half a pixel,
// then labelled with the unshifted K.
TEST_F(ValidateTest, OpenGlPixelCentresAreDiagnosed) {
  json spec = ValidateSpec();
  spec["scenes"] = 1;
  spec["camera"]["K"][2] = 127.0;
  spec["camera"]["K"][5] = 95.0;
  const fs::path d = *dir_ / "opengl";
  Render(spec, d, *dir_);
  for (const fs::path& p : {d / "camera.json"}) {
    json cam = Load(p);
    cam["cx"] = 127.5, cam["cy"] = 95.5;
    Save(p, cam);
  }
  json cams = Load(Scene0(d) / "scene_camera.json");
  for (auto& [im, e] : cams.items()) e["cam_K"][2] = 127.5, e["cam_K"][5] = 95.5;
  Save(Scene0(d) / "scene_camera.json", cams);
  const ValidationReport r = Validate(d);
  EXPECT_TRUE(Has(r, "pose_mask", "OpenGL pixel centres")) << All(r);
  EXPECT_TRUE(Has(r, "gt_info", "")) << All(r);  // px_count_all / bbox_obj of the half-pixel render differ
}

// Another route to a BOP dataset: `aruco label` on a simulated capture. Its masks are rendered at
// the tracked poses, its depth is the capture's (the true poses): validate reports exactly that
// difference (the tracking error, ~1 mm) in exact mode and nothing else; with --exact off (the
// tolerances for captured depth) it is clean.
TEST_F(ValidateTest, ArucoLabelledCaptureDiffersByTheTrackingError) {
  const fs::path aruco = testing::SourceDir() / "samples" / "aruco";
  json objects = Load(aruco / "objects.json");
  for (auto& obj : objects["objects"]) obj["model"] = (aruco / obj["model"].get<std::string>()).string();
  Save(*dir_ / "aruco_objects.json", objects);
  const fs::path cap = *dir_ / "capture", lab = *dir_ / "labelled";
  for (const std::string& cmd :
       {"aruco simulate --board " + Q(aruco / "board.json") + " --objects " + Q(*dir_ / "aruco_objects.json") + " -o " +
            Q(cap) + " --frames 3 -q",
        "aruco track " + Q(cap / "rgb") + " --camera " + Q(cap / "camera.json") + " --board " + Q(aruco / "board.json") +
            " -o " + Q(*dir_ / "track.json") + " -q",
        "aruco label --track " + Q(*dir_ / "track.json") + " --objects " + Q(*dir_ / "aruco_objects.json") + " -o " +
            Q(lab) + " --depth " + Q(cap / "depth") + " -q"}) {
    const auto run = RunGtforge(cmd);
    ASSERT_EQ(run.exit_code, 0) << cmd << "\n" << run.output;
  }
  const ValidationReport r = Validate(lab);
  EXPECT_GT(r.sink.tallies().at("pose_depth").items, 0);
  for (const Finding& f : r.sink.findings()) {
    EXPECT_TRUE(f.check == "pose_depth" || f.check == "pose_mask") << All(r);
    if (f.check == "pose_depth") {
      EXPECT_LT(f.numbers["p95_abs_residual_mm"].get<double>(), 5.0) << f.message;  // millimetres, not a gross error
      EXPECT_NE(f.message.find("differs slightly"), std::string::npos) << f.message;
    }
  }
  const auto lenient = RunGtforge("validate " + Q(lab) + " --exact off -q");
  EXPECT_EQ(lenient.exit_code, 0) << lenient.output;
}

TEST_F(ValidateTest, ExitCodes) {
  TempDir empty;
  EXPECT_EQ(RunGtforge("validate " + Q(empty.path()) + " -q").exit_code, 1);
  EXPECT_EQ(RunGtforge("validate " + Q(*dir_ / "clean") + " --every 0 -q").exit_code, 2);
  EXPECT_EQ(RunGtforge("validate " + Q(*dir_ / "clean") + " --fix --max-frames 1 -q").exit_code, 2);
  const auto quick = RunGtforge("validate " + Q(*dir_ / "clean") + " --max-frames 1 --every 2 -q");
  EXPECT_EQ(quick.exit_code, 0) << quick.output;
  EXPECT_NE(quick.output.find("1 of 4 frame(s) checked"), std::string::npos) << quick.output;
}

}  // namespace
}  // namespace gtforge
