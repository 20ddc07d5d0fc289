// gtforge eval det end to end: JSON and npy-folder ground truth, JSON file and folder predictions,
// the printed table, metrics.json / metrics.csv / PR-curve PNGs, and bad input (nothing written).
#include <gtest/gtest.h>

#include <cstring>
#include <fstream>
#include <opencv2/imgcodecs.hpp>

#include "formats/atomic_file.h"
#include "formats/json_reader.h"
#include "test_util.h"

namespace gtforge {
namespace {

using testing::CountFiles;
using testing::RunGtforge;
using testing::TempDir;

void Write(const std::filesystem::path& p, const std::string& text) { WriteFileAtomic(p, text); }

// A hand-written NPY v1.0 file of float64 or float32 rows (independent of formats/npy.h).
std::string Npy(const std::vector<std::vector<double>>& rows, bool f4 = false) {
  std::string b = testing::NpyHeaderV1(std::string("{'descr': '") + (f4 ? "<f4" : "<f8") +
                                       "', 'fortran_order': False, 'shape': (" + std::to_string(rows.size()) +
                                       ", 7), }");
  for (const auto& r : rows)
    for (double v : r) {
      if (f4) {
        const float f = static_cast<float>(v);
        b.append(reinterpret_cast<const char*>(&f), 4);
      } else {
        b.append(reinterpret_cast<const char*>(&v), 8);
      }
    }
  return b;
}

// Two scenes. chair (class 2, nyu40 5): GT A, B in s1; predictions .9 on A, .8 nowhere, .7 on B
// -> AP .8333 at both thresholds. bed (class 1, nyu40 4): GT in s2, no predictions -> AP 0.
// sink (class 15): one prediction, no GT -> n/a. mAP = (.8333 + 0) / 2.
const char* kGtJson = R"({
  "s1": [{"bbox": [0.5, 0.5, 0.5, 1, 1, 1], "label": "chair"}, {"bbox": [5.5, 0.5, 0.5, 1, 1, 1], "label": 2}],
  "s2": [{"bbox": [0, 0, 0, 2, 2, 1], "label": "bed"}]
})";
const char* kPredJson = R"({
  "s1": [{"bbox": [5.5, 0.5, 0.5, 1, 1, 1], "label": 2, "score": 0.7},
         {"bbox": [20, 0.5, 0.5, 1, 1, 1], "label": "chair", "score": 0.8},
         {"bbox": [0.5, 0.5, 0.5, 1, 1, 1], "label": 2, "score": 0.9}],
  "s2": [{"bbox": [9, 9, 9, 1, 1, 1], "label": "sink", "score": 0.3}]
})";

void ExpectTinyMetrics(const std::filesystem::path& out) {
  const nlohmann::json m = ParseJsonFile(out / "metrics.json");
  ASSERT_EQ(m.at("thresholds").size(), 2u);
  for (const auto& t : m["thresholds"]) {
    EXPECT_NEAR(t.at("mAP").get<double>(), (0.5 + 1.0 / 3) / 2, 1e-15);
    EXPECT_NEAR(t.at("AR").get<double>(), 0.5, 1e-15);
    EXPECT_EQ(t.at("classes_in_mean"), 2);
    ASSERT_EQ(t.at("classes").size(), 3u);
    const auto& bed = t["classes"][0];
    EXPECT_EQ(bed.at("name"), "bed");
    EXPECT_EQ(bed.at("ap"), 0.0);
    EXPECT_EQ(bed.at("num_pred"), 0);
    const auto& chair = t["classes"][1];
    EXPECT_EQ(chair.at("name"), "chair");
    EXPECT_EQ(chair.at("nyu40_id"), 5);
    EXPECT_NEAR(chair.at("ap").get<double>(), 0.5 + 1.0 / 3, 1e-15);
    EXPECT_EQ(chair.at("tp"), 2);
    EXPECT_EQ(chair.at("fp"), 1);
    const auto& sink = t["classes"][2];
    EXPECT_EQ(sink.at("name"), "sink");
    EXPECT_TRUE(sink.at("ap").is_null());
    EXPECT_EQ(sink.at("in_mean"), false);
  }
  const std::string csv = ReadFileBytes(out / "metrics.csv");
  EXPECT_EQ(csv.rfind("iou_threshold,class_index,class,nyu40_id,num_gt,num_pred,tp,fp,ap,recall,in_mean\n", 0), 0u);
  EXPECT_NE(csv.find("0.25,2,chair,5,2,3,2,1,0.8333333333333333,1.0,1\n"), std::string::npos) << csv;
  EXPECT_NE(csv.find("0.5,15,sink,34,0,1,0,1,nan,nan,0\n"), std::string::npos) << csv;
  EXPECT_NE(csv.find("0.5,-1,mean,-1,,,,,0.41666666666666663,0.5,2\n"), std::string::npos) << csv;
  for (const char* png : {"pr_curve_iou0.25.png", "pr_curve_iou0.50.png"}) {
    const cv::Mat img = cv::imread((out / png).string(), cv::IMREAD_COLOR);
    ASSERT_FALSE(img.empty()) << png;
    EXPECT_EQ(img.cols, 1000);
    EXPECT_EQ(img.rows, 700);
    // Not blank: a curve colour (tab20 blue or orange) appears somewhere.
    int coloured = 0;
    for (int y = 0; y < img.rows; ++y)
      for (int x = 0; x < img.cols; ++x) {
        const cv::Vec3b p = img.at<cv::Vec3b>(y, x);
        coloured += (p[0] != p[1] || p[1] != p[2]);
      }
    EXPECT_GT(coloured, 200) << png;
  }
}

TEST(EvalDetCliTest, JsonGtAndJsonPredictions) {
  TempDir dir;
  Write(dir / "gt.json", kGtJson);
  Write(dir / "pred.json", kPredJson);
  const auto r = RunGtforge("eval det --gt '" + (dir / "gt.json").string() + "' --pred '" +
                            (dir / "pred.json").string() + "' -o '" + (dir / "out").string() + "' -j 2");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  EXPECT_NE(r.output.find("   cab    bed  chair"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("AP@0.25       -    0.0   83.3"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("n/a"), std::string::npos);
  EXPECT_NE(r.output.find("41.67  (mAP over 2 classes)"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("sink (1 predictions)"), std::string::npos) << r.output;
  ExpectTinyMetrics(dir / "out");
  EXPECT_EQ(CountFiles(dir / "out"), 5);  // 4 metrics files and the manifest

  // Existing output is not overwritten without --overwrite.
  const auto again = RunGtforge("eval det --gt '" + (dir / "gt.json").string() + "' --pred '" +
                                (dir / "pred.json").string() + "' -o '" + (dir / "out").string() + "'");
  EXPECT_EQ(again.exit_code, 1);
  EXPECT_NE(again.output.find("--overwrite"), std::string::npos) << again.output;
}

TEST(EvalDetCliTest, NpyFolderGtAndPredictionFolder) {
  TempDir dir;
  // nyu40 5 = chair, 4 = bed; a wall (nyu40 1) is ignored; s2 stored as float32.
  Write(dir / "gt" / "s1_bbox.npy", Npy({{0.5, 0.5, 0.5, 1, 1, 1, 5}, {5.5, 0.5, 0.5, 1, 1, 1, 5}, {0, 0, 0, 9, 9, 1, 1}}));
  Write(dir / "gt" / "s2_bbox.npy", Npy({{0, 0, 0, 2, 2, 1, 4}}, true));
  Write(dir / "gt" / "s1_vert.npy", "not read");
  Write(dir / "gt" / "s1_unaligned_bbox.npy", "not read");
  const nlohmann::json pred = ParseJsonText(kPredJson, "pred");
  for (const auto& [scene, list] : pred.items()) Write(dir / "pred" / (scene + ".json"), list.dump());
  const auto r = RunGtforge("eval det --gt '" + (dir / "gt").string() + "' --pred '" + (dir / "pred").string() +
                            "' -o '" + (dir / "out").string() + "'");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  EXPECT_NE(r.output.find("1 boxes of other nyu40 classes ignored"), std::string::npos) << r.output;
  ExpectTinyMetrics(dir / "out");
}

TEST(EvalDetCliTest, Nyu40IntegerLabels) {
  TempDir dir;
  Write(dir / "gt.json", R"({"s": [{"bbox": [0, 0, 0, 1, 1, 1], "label": 5}]})");
  Write(dir / "pred.json", R"({"s": [{"bbox": [0, 0, 0, 1, 1, 1], "label": 5, "score": 1}]})");
  const auto r = RunGtforge("eval det --labels nyu40 --iou 0.5 --gt '" + (dir / "gt.json").string() + "' --pred '" +
                            (dir / "pred.json").string() + "' -o '" + (dir / "out").string() + "'");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  const nlohmann::json m = ParseJsonFile(dir / "out" / "metrics.json");
  ASSERT_EQ(m["thresholds"].size(), 1u);
  EXPECT_EQ(m["thresholds"][0]["classes"][0]["name"], "chair");
  EXPECT_EQ(m["thresholds"][0]["mAP"], 1.0);
}

struct BadCase {
  const char* gt;
  const char* pred;
  const char* message;  // must appear in the output
};

TEST(EvalDetCliTest, BadInputNamesFileSceneAndFieldAndWritesNothing) {
  const std::string ok_gt = R"({"s1": [{"bbox": [0, 0, 0, 1, 1, 1], "label": "chair"}]})";
  const BadCase cases[] = {
      {nullptr, R"({"s1": [{"bbox": [0, 0, 0, 1, 1], "label": 2, "score": 1}]})", R"(pred.json: s1[0].bbox: expected 6 numbers)"},
      {nullptr, R"({"s1": [{"bbox": [0, 0, 0, 1, 1, 1, 0.3], "label": 2, "score": 1}]})", "drop the yaw"},
      {nullptr, R"({"s1": [{"bbox": [0, 0, 0, 1, 1, 1], "label": "chiar", "score": 1}]})", R"(s1[0].label: unknown class name "chiar")"},
      {nullptr, R"({"s1": [{"bbox": [0, 0, 0, 1, 1, 1], "label": 18, "score": 1}]})", "class index 18 is not in 0..17"},
      {nullptr, R"({"s1": [{"bbox": [0, 0, 0, 1, 1, 1], "label": 2}]})", R"(s1[0]: missing field "score")"},
      {nullptr, R"({"s1": [{"bbox": [0, 0, 0, 1, -1, 1], "label": 2, "score": 1}]})", R"(s1[0].bbox: size 1 must be finite and >= 0)"},
      {nullptr, R"({"s9": []})", R"(predictions for scene "s9")"},
      {nullptr, R"({"s1": [{"bbox": [0, 0, 0, 1, 1, 1], "label": 2, "score": 1},])", "pred.json: JSON syntax error at line 1"},
      {R"({"s1": [{"bbox": [0, 0, 0, 1, 1, 1]}]})", R"({})", R"(gt.json: s1[0]: missing field "label")"},
      {R"(["s1"])", R"({})", "gt.json: expected an object"},
  };
  for (const BadCase& c : cases) {
    TempDir dir;
    Write(dir / "gt.json", c.gt ? c.gt : ok_gt);
    Write(dir / "pred.json", c.pred);
    const auto r = RunGtforge("eval det --gt '" + (dir / "gt.json").string() + "' --pred '" +
                              (dir / "pred.json").string() + "' -o '" + (dir / "out").string() + "'");
    EXPECT_EQ(r.exit_code, 1) << c.pred << "\n" << r.output;
    EXPECT_NE(r.output.find(c.message), std::string::npos) << "expected: " << c.message << "\ngot: " << r.output;
    EXPECT_EQ(CountFiles(dir / "out"), 0) << r.output;
  }
}

TEST(EvalDetCliTest, BadNpyAndUsageErrors) {
  TempDir dir;
  Write(dir / "pred.json", "{}");
  std::string wrong = Npy({{0, 0, 0, 1, 1, 1, 5}});
  wrong.replace(wrong.find("(1, 7)"), 6, "(7,)  ");
  Write(dir / "gt" / "s1_bbox.npy", wrong);
  const std::string args = " --pred '" + (dir / "pred.json").string() + "' -o '" + (dir / "out").string() + "'";
  auto r = RunGtforge("eval det --gt '" + (dir / "gt").string() + "'" + args);
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_NE(r.output.find("s1_bbox.npy: expected shape (M, 7)"), std::string::npos) << r.output;
  Write(dir / "gt" / "s1_bbox.npy", Npy({{0, 0, 0, 1, 1, 1, 5.5}}));
  r = RunGtforge("eval det --gt '" + (dir / "gt").string() + "'" + args);
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_NE(r.output.find("s1_bbox.npy: row 0: nyu40 id (column 6) is not an integer"), std::string::npos) << r.output;
  r = RunGtforge("eval det --gt '" + (dir / "empty").string() + "'" + args);
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_NE(r.output.find("no such file or folder"), std::string::npos) << r.output;
  r = RunGtforge("eval det --iou 0.25,1.5 --gt '" + (dir / "gt").string() + "'" + args);
  EXPECT_EQ(r.exit_code, 2) << r.output;
  r = RunGtforge("eval det --labels xyz --gt '" + (dir / "gt").string() + "'" + args);
  EXPECT_EQ(r.exit_code, 2) << r.output;
  EXPECT_EQ(CountFiles(dir / "out"), 0);
}

TEST(EvalDetCliTest, BenchRunsOnASmallProblem) {
  const auto r = RunGtforge("bench eval-det --scenes 5 --preds 50 --repeats 1 -j 2");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  EXPECT_NE(r.output.find("EvaluateDetections"), std::string::npos) << r.output;
}

}  // namespace
}  // namespace gtforge
