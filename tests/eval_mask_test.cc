// `gtforge eval mask`: the COCO RLE codec (round trips, hand-encoded strings, malformed input), a
// hand-computed COCOeval case, a randomised dataset scored against an independent numpy
// reimplementation of pycocotools' COCOeval and clean-pvnet's AP70 (tests/coco_mask_reference.py),
// PNG predictions, and bad inputs through the CLI (exit 1, nothing written).
#include <gtest/gtest.h>

#include <fstream>
#include <functional>
#include <sstream>
#include <nlohmann/json.hpp>
#include <random>

#include "formats/atomic_file.h"
#include "formats/bop_io.h"
#include "formats/coco_results_io.h"
#include "formats/coco_rle.h"
#include "formats/dataset_paths.h"
#include "formats/image_io.h"
#include "libdata/coco_mask_eval.h"
#include "libdata/mask_eval.h"
#include "tests/test_util.h"
#include "tools/pipelines/eval_mask.h"

namespace gtforge {
namespace {

namespace fs = std::filesystem;
using testing::Q;

MaskRle Rle(const std::vector<uint8_t>& m, int w, int h) { return RleFromRowMajor(m.data(), w, h); }

TEST(CocoRle, RoundTripsRandomMasks) {
  std::mt19937 rng(3);
  for (int trial = 0; trial < 200; ++trial) {
    const int w = 1 + rng() % 40, h = 1 + rng() % 30;
    std::vector<uint8_t> m(w * h);
    const int density = rng() % 4;
    for (auto& v : m) v = density == 0 ? 0 : density == 3 ? 1 : (rng() % density == 0);
    const MaskRle rle = Rle(m, w, h);
    EXPECT_EQ(RleToRowMajor(rle), m);
    long long area = 0;
    for (uint8_t v : m) area += v;
    EXPECT_EQ(RleArea(rle), area);
    const MaskRle back = DecodeCocoRleString(EncodeCocoRleString(rle), h, w, "t");
    EXPECT_EQ(back.counts, rle.counts);
  }
}

TEST(CocoRle, HandEncodedStrings) {
  // 5, 3 and 100 (= 4 + 3*32: '0'+4+0x20 'T', then '3') as they are; the fourth as 40 - 3 = 37.
  MaskRle a{148, 1, {5, 3, 100, 40}};
  EXPECT_EQ(EncodeCocoRleString(a), "53T3U1");
  // A negative difference: 4 - 10 = -6 = ...11010: one group 26 with the sign bit, 'J'.
  MaskRle b{16, 1, {0, 10, 2, 4}};
  EXPECT_EQ(EncodeCocoRleString(b), "0:2J");
  EXPECT_EQ(DecodeCocoRleString("0:2J", 16, 1, "t").counts, b.counts);
  // Column-major: a 2x3 mask (w 3, h 2) with the middle column set is runs 2, 2, 2.
  const std::vector<uint8_t> m = {0, 1, 0, 0, 1, 0};
  EXPECT_EQ(Rle(m, 3, 2).counts, (std::vector<uint32_t>{2, 2, 2}));
}

TEST(CocoRle, MalformedStringsNameTheProblem) {
  EXPECT_NE(testing::ErrorOf([] { DecodeCocoRleString("0:2", 16, 1, "r.json: [3].segmentation.counts"); })
                .find("r.json: [3].segmentation.counts: counts sum to 12, expected height * width = 16 * 1 = 16"),
            std::string::npos);
  EXPECT_NE(testing::ErrorOf([] { DecodeCocoRleString("0:~", 16, 1, "f"); }).find("outside '0'..'o'"), std::string::npos);
  EXPECT_NE(testing::ErrorOf([] { DecodeCocoRleString("0:T", 16, 1, "f"); }).find("ends inside a count"), std::string::npos);
  EXPECT_NE(testing::ErrorOf([] { DecodeCocoRleString("0@", 16, 1, "f"); }).find("is -16"), std::string::npos);
  EXPECT_NE(testing::ErrorOf([] { CocoRleFromCounts({3, -1, 14}, 16, 1, "f"); }).find("f[1]: count -1"), std::string::npos);
}

// Two GT of one category on a 4x4 image; det 1 = GT A (IoU 1), det 2 disjoint (IoU 0), det 3
// half of GT B (IoU 0.5). By hand: at IoU 0.5 TP FP TP, recall .5 .5 1, precision 1 2/3 2/3 after
// the monotone pass: AP = (51 * 1 + 50 * 2/3) / 101; above 0.5 TP FP FP: AP = 51 / 101.
TEST(CocoMaskEval, HandComputedCase) {
  auto mask = [](std::initializer_list<int> px) {
    std::vector<uint8_t> m(16, 0);
    for (int p : px) m[p] = 1;
    return RleFromRowMajor(m.data(), 4, 4);
  };
  const MaskRle ga = mask({0, 1}), gb = mask({10, 11, 14, 15}), d1 = mask({0, 1}), d2 = mask({4, 5, 6}),
                d3 = mask({10, 11});
  auto ref = [](const MaskRle& m) { return CocoMaskRef{&m, RleArea(m)}; };
  CocoEvalCell c;
  c.category = 7;
  c.gts = {ref(ga), ref(gb)};
  c.dts = {ref(d2), ref(d1), ref(d3)};
  c.dt_scores = {0.8, 0.9, 0.7};
  const CocoMaskScores s = EvaluateCocoMasks({c}, {7, 8});
  const double ap50 = (51 + 50 * 2.0 / 3) / 101, ap_high = 51.0 / 101;
  EXPECT_NEAR(s.ap50, ap50, 1e-12);
  EXPECT_NEAR(s.ap75, ap_high, 1e-12);
  EXPECT_NEAR(s.ap, (ap50 + 9 * ap_high) / 10, 1e-12);
  ASSERT_EQ(s.ar.size(), 3u);
  EXPECT_NEAR(s.ar[0], 0.5, 1e-12);  // maxDets 1: only det 1
  EXPECT_NEAR(s.ar[2], (1 + 9 * 0.5) / 10, 1e-12);
  EXPECT_EQ(s.categories[1].ap, -1);  // category 8: no GT
  // Per instance: det 1 -> A, det 3 -> B (det 2 overlaps nothing): IoU 1 and 0.5.
  const std::vector<int> a = AssignDetectionsToGts(CocoIouMatrix(c.dts, c.gts), c.dt_scores, 2);
  EXPECT_EQ(a, (std::vector<int>{1, 2}));
  const IouSummary sum = SummarizeIous({1.0, 0.5});
  EXPECT_DOUBLE_EQ(sum.mean, 0.75);
  EXPECT_DOUBLE_EQ(sum.ap70, 0.5);
  EXPECT_DOUBLE_EQ(SummarizeIous({0.0, 0.2, 0.4, 1.0}).q25, 0.15);  // np.quantile: h = 0.75
}

// A random BOP dataset of 40x30 masks: 2 scenes x 4 images, objects 1..5 (4: predictions only,
// 5: GT only), one empty GT, one image that no target names, one image with 105 detections.
class EvalMaskDataset : public ::testing::Test {
 protected:
  static constexpr int kW = 40, kH = 30;
  void SetUp() override {
    std::mt19937 rng(5);
    const DatasetPaths paths(dir_.path() / "ds", DatasetLayout::kBop);
    BopCamera cam;
    cam.camera = PinholeCamera{100, 100, 19.5, 14.5, kW, kH};
    fs::create_directories(paths.ModelsDir());
    WriteBopCamera(paths.CameraPath(), cam);
    std::map<int, ModelInfo> models;
    for (int o = 1; o <= 5; ++o) models[o].diameter = 0.1;
    WriteModelsInfo(paths.ModelsInfoPath(), models);
    std::vector<TestTarget> targets;
    nlohmann::json ref_images = nlohmann::json::array();
    std::uniform_real_distribution<double> u(0, 1);
    for (int scene = 0; scene < 2; ++scene) {
      const fs::path sdir = paths.SceneDir("test", scene);
      fs::create_directories(sdir / "mask_visib");
      BopScene s;
      for (int im = 0; im < 4; ++im) {
        std::vector<int> obj_of = {1, 1, 2, 3, 5, 2};
        std::vector<std::vector<uint8_t>> masks(obj_of.size(), std::vector<uint8_t>(kW * kH, 0));
        std::vector<int> owner(kW * kH, -1), full(obj_of.size(), 0);
        for (size_t g = 0; g < obj_of.size(); ++g) {
          if (scene == 1 && im == 2 && g == 5) continue;  // an empty GT
          const int x0 = rng() % 30, y0 = rng() % 20, w = 4 + rng() % 10, h = 4 + rng() % 10;
          for (int y = y0; y < std::min(kH, y0 + h); ++y)
            for (int x = x0; x < std::min(kW, x0 + w); ++x) owner[y * kW + x] = static_cast<int>(g), ++full[g];
        }
        for (int p = 0; p < kW * kH; ++p)
          if (owner[p] >= 0) masks[owner[p]][p] = 1;
        nlohmann::json gts = nlohmann::json::array();
        std::map<int, int> inst;
        for (size_t g = 0; g < obj_of.size(); ++g) {
          GtPose pose;
          pose.obj_id = obj_of[g];
          s.gt[im].push_back(pose);
          GtInfo info;
          long long n = 0;
          for (uint8_t v : masks[g]) n += v;
          info.px_count_all = full[g];
          info.px_count_visib = static_cast<int>(n);
          info.visib_fract = full[g] ? static_cast<double>(n) / full[g] : 0;
          s.gt_info[im].push_back(info);
          s.camera[im] = FrameCamera{cam.camera.K(), 1.0, std::nullopt};
          Image8 png(kW, kH, 1);
          png.data = masks[g];
          WriteMaskPng(paths.MaskVisibPath(sdir, im, static_cast<int>(g)), png);
          gts.push_back({{"obj_id", obj_of[g]}, {"visib_fract", info.visib_fract}, {"mask", masks[g]}});
          ++inst[obj_of[g]];
        }
        const bool target = !(scene == 0 && im == 3);
        if (target) {
          inst[1] = 1;  // fewer than the GT count: the more visible one is the target
          for (const auto& [o, n] : inst) targets.push_back({scene, im, o, n});
        }
        nlohmann::json ic;
        for (const auto& [o, n] : inst) ic[std::to_string(o)] = n;
        ref_images.push_back({{"scene_id", scene}, {"im_id", im}, {"target", target}, {"gts", gts}, {"inst_count", ic}});
        // Predictions: most GTs shifted by up to a pixel with holes, scores with ties, false positives.
        auto add = [&](int obj, const std::vector<uint8_t>& m, double score) {
          CocoSegmentationResult r;
          r.scene_id = scene;
          r.image_id = im;
          r.category_id = obj;
          r.score = score;
          r.mask = RleFromRowMajor(m.data(), kW, kH);
          results_.push_back(r);
        };
        for (size_t g = 0; g < obj_of.size(); ++g) {
          if (obj_of[g] == 5 || u(rng) < 0.15) continue;
          std::vector<uint8_t> m(kW * kH, 0);
          const int shift[5] = {-1, 0, 0, 0, 1}, dx = shift[rng() % 5], dy = shift[rng() % 5];
          for (int y = 0; y < kH; ++y)
            for (int x = 0; x < kW; ++x) {
              const int sx = x - dx, sy = y - dy;
              const bool in = sx >= 0 && sy >= 0 && sx < kW && sy < kH && masks[g][sy * kW + sx];
              m[y * kW + x] = in && u(rng) > 0.05;  // shifted, 5% of its pixels dropped
            }
          add(obj_of[g], m, 0.1 * (1 + rng() % 5));
        }
        const int fps = (scene == 1 && im == 1) ? 105 : 3;
        for (int k = 0; k < fps; ++k) {
          std::vector<uint8_t> m(kW * kH, 0);
          const int x0 = rng() % 36, y0 = rng() % 26;
          for (int y = y0; y < y0 + 4; ++y)
            for (int x = x0; x < x0 + 4; ++x) m[y * kW + x] = 1;
          add(fps > 3 ? 1 : 1 + rng() % 4, m, 0.1 * (1 + rng() % 5));
        }
      }
      WriteSceneFiles(paths, sdir, s);
    }
    WriteTestTargets(paths.TestTargetsPath(), targets);
    ref_in_ = {{"height", kH}, {"width", kW}, {"categories", {1, 2, 3, 4, 5}}, {"images", ref_images}};
  }
  fs::path Dataset() const { return dir_.path() / "ds"; }
  void WriteResults(const fs::path& path, bool compressed) const {
    WriteFileAtomic(path, CocoSegmentationResultsJson(results_, compressed));
  }
  testing::TempDir dir_;
  std::vector<CocoSegmentationResult> results_;
  nlohmann::json ref_in_;
};

TEST_F(EvalMaskDataset, MatchesIndependentCocoEvalAndAp70) {
  ASSERT_EQ(std::system("/usr/bin/python3 -c 'import numpy' >/dev/null 2>&1"), 0) << "Debian's python3-numpy";
  WriteResults(dir_ / "res.json", true);
  WriteResults(dir_ / "res_lists.json", false);
  std::ofstream(dir_ / "ref_in.json") << ref_in_.dump();
  const std::string cmd = "/usr/bin/python3 " + Q(testing::SourceDir() / "tests" / "coco_mask_reference.py") + " " +
                          Q(dir_ / "ref_in.json") + " " + Q(dir_ / "res.json") + " " + Q(dir_ / "ref_out.json");
  ASSERT_EQ(std::system(cmd.c_str()), 0) << cmd;
  const nlohmann::json ref = nlohmann::json::parse(std::ifstream(dir_ / "ref_out.json"));
  for (const char* res : {"res.json", "res_lists.json"}) {
    EvalMaskOptions o;
    o.dataset = Dataset();
    o.pred = dir_ / res;
    o.output = dir_ / (std::string("out_") + res);
    o.threads = 2;
    const EvalMaskReport r = RunEvalMask(o, SilentProgress());
    const MaskEvalScores& s = r.scores;
    EXPECT_NEAR(s.coco.ap, ref["AP"].get<double>(), 1e-12) << res;
    EXPECT_NEAR(s.coco.ap50, ref["AP50"].get<double>(), 1e-12);
    EXPECT_NEAR(s.coco.ap75, ref["AP75"].get<double>(), 1e-12);
    EXPECT_NEAR(s.coco.ar[0], ref["AR1"].get<double>(), 1e-12);
    EXPECT_NEAR(s.coco.ar[1], ref["AR10"].get<double>(), 1e-12);
    EXPECT_NEAR(s.coco.ar[2], ref["AR100"].get<double>(), 1e-12);
    ASSERT_EQ(s.coco.ap_by_area.size(), 4u);  // all, small, medium, large: every mask here is small
    for (size_t a = 0; a < 4; ++a) {
      EXPECT_NEAR(s.coco.ap_by_area[a], ref["AP_area"][a].get<double>(), 1e-12) << "area " << a;
      EXPECT_NEAR(s.coco.ar_by_area[a], ref["AR_area"][a].get<double>(), 1e-12) << "area " << a;
    }
    EXPECT_EQ(s.coco.ap_by_area[0], s.coco.ap);
    EXPECT_EQ(s.coco.ap_by_area[2], -1);  // no GT of 32^2 pixels or more
    for (const CocoCategoryScores& c : s.coco.categories)
      EXPECT_NEAR(c.ap, ref["category_ap"][std::to_string(c.category)].get<double>(), 1e-12) << c.category;
    EXPECT_EQ(s.coco.categories[3].ap, -1);   // obj 4: detections, no GT
    EXPECT_EQ(s.coco.categories[4].ap, 0.0);  // obj 5: GT, no detections
    EXPECT_EQ(s.all_iou.count, ref["instances"].get<long long>());
    EXPECT_NEAR(s.all_iou.mean, ref["mean_iou"].get<double>(), 1e-12);
    EXPECT_NEAR(s.all_iou.median, ref["median_iou"].get<double>(), 1e-12);
    EXPECT_NEAR(s.all_iou.q25, ref["q25_iou"].get<double>(), 1e-12);
    EXPECT_NEAR(s.all_iou.q90, ref["q90_iou"].get<double>(), 1e-12);
    EXPECT_NEAR(s.all_iou.ap70, ref["ap70"].get<double>(), 1e-12);
    EXPECT_GT(r.inputs.counts.image_not_a_target, 0);
    EXPECT_TRUE(fs::exists(o.output / "pr_curve_iou0.50.png"));
    EXPECT_TRUE(fs::exists(o.output / "instances.csv"));
  }
  std::printf("reference: %s\n", ref.dump().c_str());
  EXPECT_GT(ref["AP"].get<double>(), 0.1);  // a case where matching matters, not all 0 or 1
  EXPECT_LT(ref["AP"].get<double>(), 0.9);
}

// Area ranges scaled to this small image (its masks have 16 to 169 pixels), so that GTs and
// detections fall on both sides of each bound and on a bound itself: ignored GTs, matches to
// them, and unmatched detections outside the range, against the same numpy COCOeval.
TEST_F(EvalMaskDataset, AreaRangesMatchIndependentCocoEval) {
  WriteResults(dir_ / "res.json", true);
  const std::vector<std::pair<double, double>> ranges{{0, 1e10}, {0, 36}, {36, 100}, {100, 1e10}};
  nlohmann::json in = ref_in_;
  for (const auto& [lo, hi] : ranges) in["area_ranges"].push_back({lo, hi});
  std::ofstream(dir_ / "ref_in.json") << in.dump();
  const std::string cmd = "/usr/bin/python3 " + Q(testing::SourceDir() / "tests" / "coco_mask_reference.py") + " " +
                          Q(dir_ / "ref_in.json") + " " + Q(dir_ / "res.json") + " " + Q(dir_ / "ref_out.json");
  ASSERT_EQ(std::system(cmd.c_str()), 0) << cmd;
  const nlohmann::json ref = nlohmann::json::parse(std::ifstream(dir_ / "ref_out.json"));
  CocoEvalParams params = DefaultCocoEvalParams();
  params.area_ranges = ranges;
  const MaskEvalInputs inputs = ReadMaskEvalInputs(Dataset(), "test", dir_ / "res.json", "", 1, SilentProgress());
  long long on_bound = 0;
  for (const MaskEvalImage& im : inputs.images)
    for (const MaskEvalGt& g : im.gts) on_bound += g.area == 36 || g.area == 100;
  EXPECT_GT(on_bound, 0);  // a GT on a bound: in both ranges
  for (int threads : {1, 3}) {
    const CocoMaskScores s = ScoreMaskEval(inputs, threads, params).coco;
    for (size_t a = 0; a < ranges.size(); ++a) {
      EXPECT_NEAR(s.ap_by_area[a], ref["AP_area"][a].get<double>(), 1e-12) << "area " << a;
      EXPECT_NEAR(s.ar_by_area[a], ref["AR_area"][a].get<double>(), 1e-12) << "area " << a;
      EXPECT_GT(s.ap_by_area[a], 0.01) << "area " << a;  // every range has GT and matches
    }
    EXPECT_NE(s.ap_by_area[1], s.ap_by_area[3]);
  }
  std::printf("reference by area: AP %s AR %s\n", ref["AP_area"].dump().c_str(), ref["AR_area"].dump().c_str());
}

// Scoring on several threads writes the same bytes as on one.
TEST_F(EvalMaskDataset, OutputIsTheSameForAnyThreadCount) {
  WriteResults(dir_ / "res.json", true);
  std::string first_scores, first_instances;
  for (int threads : {1, 2, 5}) {
    EvalMaskOptions o;
    o.dataset = Dataset();
    o.pred = dir_ / "res.json";
    o.output = dir_ / ("out_j" + std::to_string(threads));
    o.threads = threads;
    RunEvalMask(o, SilentProgress());
    const std::string scores = ReadFileBytes(o.output / "scores.json");
    const std::string instances = ReadFileBytes(o.output / "instances.csv");
    if (threads == 1) {
      first_scores = scores, first_instances = instances;
      EXPECT_NE(scores.find("\"APs\""), std::string::npos);
      continue;
    }
    EXPECT_EQ(scores, first_scores) << threads << " threads";
    EXPECT_EQ(instances, first_instances) << threads << " threads";
  }
}

// A split scene that no target names: its entries are skipped and counted, not refused.
TEST_F(EvalMaskDataset, EntriesOfScenesWithoutTargetsAreCounted) {
  const DatasetPaths paths(Dataset(), DatasetLayout::kBop);
  std::vector<TestTarget> scene0;
  for (const TestTarget& t : ReadTestTargets(paths.TestTargetsPath()))
    if (t.scene_id == 0) scene0.push_back(t);
  WriteTestTargets(paths.TestTargetsPath(), scene0);
  WriteResults(dir_ / "res.json", true);
  EvalMaskOptions o;
  o.dataset = Dataset();
  o.pred = dir_ / "res.json";
  o.output = dir_ / "out";
  const EvalMaskReport r = RunEvalMask(o, SilentProgress());
  long long skipped = 0;
  for (const CocoSegmentationResult& e : results_) skipped += e.scene_id == 1 || e.image_id == 3;
  EXPECT_EQ(r.inputs.counts.image_not_a_target, skipped);
  EXPECT_EQ(r.inputs.images.size(), 3u);
}

TEST_F(EvalMaskDataset, PngPredictionsOfTheGtScoreOne) {
  // The split folder itself mirrors PRED/{scene}/mask_visib/{im}_{gt}.png.
  const testing::CommandResult r =
      testing::RunGtforge("eval mask " + Q(Dataset()) + " --pred " + Q(Dataset() / "test") + " -o " + Q(dir_ / "o") + " -q");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  const nlohmann::json s = nlohmann::json::parse(std::ifstream(dir_ / "o" / "scores.json"));
  EXPECT_DOUBLE_EQ(s["coco"]["AP"].get<double>(), 1.0) << s.dump(1);
  // Every target scores IoU 1 but the empty ones (IoU 0: nothing to match, as clean-pvnet's NaN).
  std::ifstream csv(dir_ / "o" / "instances.csv");
  std::string line;
  std::getline(csv, line);
  int n = 0, empty = 0;
  while (std::getline(csv, line)) {
    std::vector<std::string> f;
    std::stringstream ss(line);
    for (std::string x; std::getline(ss, x, ',');) f.push_back(x);
    ++n;
    empty += f.at(5) == "0";
    EXPECT_EQ(f.at(8), f.at(5) == "0" ? "0.0" : "1.0") << line;
  }
  EXPECT_GE(empty, 1);
  EXPECT_EQ(n, s["counts"]["target_instances"].get<int>());
  EXPECT_DOUBLE_EQ(s["instances"]["ap70"].get<double>(), 1.0 - static_cast<double>(empty) / n);
  EXPECT_NE(r.output.find("all"), std::string::npos);
}

TEST_F(EvalMaskDataset, BadInputsFailWithOneLineAndWriteNothing) {
  auto expect_error = [&](const fs::path& pred, const std::string& message) {
    const testing::CommandResult r =
        testing::RunGtforge("eval mask " + Q(Dataset()) + " --pred " + Q(pred) + " -o " + Q(dir_ / "bad") + " -q");
    EXPECT_EQ(r.exit_code, 1) << r.output;
    EXPECT_NE(r.output.find(message), std::string::npos) << r.output;
    EXPECT_FALSE(fs::exists(dir_ / "bad"));
  };
  nlohmann::json list = nlohmann::json::parse(CocoSegmentationResultsJson({results_[0]}));
  auto with = [&](const std::string& name, const std::function<void(nlohmann::json&)>& edit) {
    nlohmann::json l = list;
    edit(l[0]);
    std::ofstream(dir_ / name) << l.dump();
    return dir_ / name;
  };
  expect_error(with("size.json", [](nlohmann::json& e) { e["segmentation"] = {{"size", {30, 41}}, {"counts", {1230}}}; }),
               "[0].segmentation.size: [30, 41], expected the dataset's [height, width] = [30, 40]");
  expect_error(with("sum.json", [](nlohmann::json& e) { e["segmentation"]["counts"] = "0:2J"; }), "counts sum to");
  expect_error(with("char.json", [](nlohmann::json& e) { e["segmentation"]["counts"] = "0~"; }), "outside '0'..'o'");
  expect_error(with("scene.json", [](nlohmann::json& e) { e["scene_id"] = 9; }),
               "[0].image_id: scene_id 9 image_id 0 is not in test's scene_gt.json");
  expect_error(with("cat.json", [](nlohmann::json& e) { e["category_id"] = 6; }),
               "[0].category_id: 6 is not an object of models_info.json");
  expect_error(with("poly.json", [](nlohmann::json& e) { e["segmentation"] = {{1, 2, 3, 4, 5, 6}}; }),
               "polygon segmentations are not supported");
  // PNG folders: a grey value, a wrong size, an image not in the split.
  const fs::path png = dir_ / "png" / "000000" / "mask_visib";
  fs::create_directories(png);
  Image8 grey(kW, kH, 1, 0);
  grey.at(3, 2) = 17;
  WritePng(png / "000000_000000.png", grey);
  expect_error(dir_ / "png", "000000_000000.png: pixel (3, 2) is 17, expected 0 or 255");
  WritePng(png / "000000_000000.png", Image8(kW + 1, kH, 1, 0));
  expect_error(dir_ / "png", "mask is 41x30, expected the dataset's 40x30");
  fs::remove(png / "000000_000000.png");
  WritePng(png / "000007_000000.png", Image8(kW, kH, 1, 0));
  expect_error(dir_ / "png", "000007_000000.png: scene 0 image 7 is not in test's scene_gt.json");
}

}  // namespace
}  // namespace gtforge
