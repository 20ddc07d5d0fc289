// `gtforge eval pose` end to end on a small rendered dataset: perfect and perturbed predictions
// (scripts/perturb_bop_poses.py), the BOP19 scores recomputed from errors.csv by an independent
// Python reimplementation of bop_toolkit's matching, and bad inputs.
#include <gtest/gtest.h>

#include <fstream>
#include <memory>
#include <nlohmann/json.hpp>

#include "formats/bop_io.h"
#include "formats/dataset_paths.h"
#include "tests/test_util.h"

namespace gtforge {
namespace {

namespace fs = std::filesystem;
using testing::Q;
using testing::RunGtforge;

class EvalPoseCli : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    dir_ = new testing::TempDir;
    std::ofstream(*dir_ / "spec.json") << testing::SmallSpec().dump();
    const testing::CommandResult r = RunGtforge("render " + Q(*dir_ / "spec.json") + " -o " + Q(*dir_ / "ds") + " -q");
    ASSERT_EQ(r.exit_code, 0) << r.output;
  }
  static void TearDownTestSuite() { delete dir_; }
  static fs::path Dataset() { return *dir_ / "ds"; }
  // Every GT of the split as an estimate (score 1 - 0.01 gt_id).
  static std::vector<BopPoseResult> GtAsEstimates() {
    std::vector<BopPoseResult> out;
    for (int scene = 0; scene < 2; ++scene) {
      const BopScene s = ReadBopSceneFolder(DatasetPaths(Dataset(), DatasetLayout::kBop).SceneDir("train_pbr", scene));
      for (const auto& [im, gts] : s.gt)
        for (size_t g = 0; g < gts.size(); ++g) {
          BopPoseResult r;
          r.scene_id = scene;
          r.im_id = im;
          r.obj_id = gts[g].obj_id;
          r.score = 1 - 0.01 * g;
          r.cam_from_model = gts[g].cam_from_model;
          out.push_back(r);
        }
    }
    return out;
  }
  static testing::CommandResult Eval(const fs::path& csv, const fs::path& out, const std::string& extra = "") {
    return RunGtforge("eval pose --dataset " + Q(Dataset()) + " --split train_pbr --pred " + Q(csv) + " -o " + Q(out) +
                      " -q -j 2 " + extra);
  }
  static nlohmann::json Scores(const fs::path& out) { return nlohmann::json::parse(std::ifstream(out / "scores.json")); }
  static testing::TempDir* dir_;
};
testing::TempDir* EvalPoseCli::dir_ = nullptr;

TEST_F(EvalPoseCli, PerfectPredictionsScoreOne) {
  testing::TempDir t;
  WriteBopResults(t / "gt.csv", GtAsEstimates());
  const testing::CommandResult r = Eval(t / "gt.csv", t / "out");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  const nlohmann::json s = Scores(t / "out");
  EXPECT_NEAR(s["bop19_average_recall"].get<double>(), 1.0, 1e-12) << s.dump(1);
  for (const char* k : {"bop19_average_recall_vsd", "bop19_average_recall_mssd", "bop19_average_recall_mspd",
                        "add_s_accuracy", "proj_accuracy", "5cm5deg_accuracy"})
    EXPECT_NEAR(s[k].get<double>(), 1.0, 1e-12) << k;
  EXPECT_GT(s["counts"]["target_instances"].get<int>(), 5);
  EXPECT_TRUE(fs::exists(t / "out" / "plots" / "recall_mssd.png"));
  EXPECT_TRUE(fs::exists(t / "out" / "plots" / "add_hist_obj_000001.png"));
  EXPECT_NE(r.output.find("all"), std::string::npos);
}

// The scores of perturbed estimates, recomputed from errors.csv, scene_gt(_info).json and
// test_targets_bop19.json by bop_toolkit's matching written again in Python.
TEST_F(EvalPoseCli, PerturbedPredictionsMatchAnIndependentScorer) {
  testing::TempDir t;
  const std::string perturb = "/usr/bin/python3 " + Q(testing::SourceDir() / "scripts" / "perturb_bop_poses.py") + " " +
                              Q(Dataset()) + " --split train_pbr --rot-deg 8 --trans-mm 12 --drop 0.1 --seed 4 -o " +
                              Q(t / "p.csv") + " > /dev/null";
  ASSERT_EQ(std::system(perturb.c_str()), 0);
  const testing::CommandResult r = Eval(t / "p.csv", t / "out");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  const nlohmann::json s = Scores(t / "out");
  const double ar = s["bop19_average_recall"].get<double>();
  EXPECT_GT(ar, 0.05);
  EXPECT_LT(ar, 0.95);
  std::ofstream(t / "score.py") << R"PY(
import csv, json, os, sys
ds, out = sys.argv[1], sys.argv[2]
models = {int(k): v for k, v in json.load(open(os.path.join(ds, "models", "models_info.json"))).items()}
width = json.load(open(os.path.join(ds, "camera.json")))["width"]
targets = {}
for t in json.load(open(os.path.join(ds, "test_targets_bop19.json"))):
    targets.setdefault((t["scene_id"], t["im_id"]), {})[t["obj_id"]] = t["inst_count"]
errs = {}
rows = list(csv.DictReader(open(os.path.join(out, "errors.csv"))))
for r in rows:
    key = (int(r["scene_id"]), int(r["im_id"]))
    est = errs.setdefault(key, {}).setdefault(int(r["csv_line"]), {"obj": int(r["obj_id"]), "score": float(r["score"]), "e": {}})
    est["e"][int(r["gt_id"])] = r
def recall(name, th, norm):
    tars = tps = 0
    for key, objs in targets.items():
        d = os.path.join(ds, "train_pbr", "%06d" % key[0])
        gt = json.load(open(os.path.join(d, "scene_gt.json")))[str(key[1])]
        info = json.load(open(os.path.join(d, "scene_gt_info.json")))[str(key[1])]
        order = sorted(range(len(gt)), key=lambda g: info[g]["visib_fract"], reverse=True)
        left = dict(objs); valid = [False] * len(gt)
        for g in order:
            if left.get(gt[g]["obj_id"], 0) > 0: valid[g] = True; left[gt[g]["obj_id"]] -= 1
        tars += sum(valid)
        ests = sorted(sorted(errs.get(key, {}).items()), key=lambda kv: kv[1]["score"], reverse=True)
        matched = set()
        for line, e in ests:
            best, best_e = -1, th
            for g, r in sorted(e["e"].items()):
                v = norm(float(r[name]), e["obj"])
                if valid[g] and g not in matched and v < best_e: best, best_e = g, v
            if best >= 0: matched.add(best)
        tps += len(matched)
    return tps / tars
ths = [0.05 + i * 0.05 for i in range(10)]
ar_mssd = sum(recall("mssd_mm", th, lambda v, o: v / models[o]["diameter"]) for th in ths) / 10
ar_mspd = sum(recall("mspd_px", 5 + 5 * i, lambda v, o: v * 640.0 / width) for i in range(10)) / 10
ar_vsd = sum(recall("vsd_tau%.2f" % (0.05 + 0.05 * k), th, lambda v, o: v) for k in range(10) for th in ths) / 100
print(repr(ar_vsd), repr(ar_mssd), repr(ar_mspd))
)PY";
  const std::string cmd = "/usr/bin/python3 " + Q(t / "score.py") + " " + Q(Dataset()) + " " + Q(t / "out");
  FILE* pipe = popen(cmd.c_str(), "r");
  ASSERT_NE(pipe, nullptr);
  double vsd = -1, mssd = -1, mspd = -1;
  ASSERT_EQ(fscanf(pipe, "%lf %lf %lf", &vsd, &mssd, &mspd), 3);
  ASSERT_EQ(pclose(pipe), 0);
  EXPECT_NEAR(s["bop19_average_recall_vsd"].get<double>(), vsd, 1e-12);
  EXPECT_NEAR(s["bop19_average_recall_mssd"].get<double>(), mssd, 1e-12);
  EXPECT_NEAR(s["bop19_average_recall_mspd"].get<double>(), mspd, 1e-12);
  EXPECT_GT(s["counts"]["evaluated"].get<int>(), 5);
}

TEST_F(EvalPoseCli, BadInputsNameTheLineAndWriteNothing) {
  testing::TempDir t;
  std::vector<BopPoseResult> rows = GtAsEstimates();
  ASSERT_GE(rows.size(), 3u);
  WriteBopResults(t / "ok.csv", rows);
  std::ifstream in(t / "ok.csv");
  std::vector<std::string> lines;
  for (std::string l; std::getline(in, l);) lines.push_back(l);
  auto variant = [&](const std::string& name, size_t line, const std::string& text, const std::string& expect) {
    std::vector<std::string> v = lines;
    if (line < v.size()) v[line] = text; else v.push_back(text);
    std::ofstream f(t / name);
    for (size_t i = 0; i < v.size(); ++i) f << v[i] << (i + 1 < v.size() ? "\n" : "");
    f.close();
    const testing::CommandResult r = Eval(t / name, t / ("out_" + name));
    EXPECT_EQ(r.exit_code, 1) << name << ": " << r.output;
    EXPECT_NE(r.output.find(expect), std::string::npos) << name << ": " << r.output;
    EXPECT_FALSE(fs::exists(t / ("out_" + name))) << name;
  };
  const std::string id = "0," + std::to_string(rows[0].im_id) + ",";
  variant("short.csv", 2, id + "1,0.5,1 0 0 0 1 0 0 0 1,0 0 500", "short.csv:3: expected 7 comma-separated fields");
  variant("nan.csv", 2, id + "1,nan,1 0 0 0 1 0 0 0 1,0 0 500,-1", "nan.csv:3: score");
  variant("obj.csv", 1, id + "77,0.5,1 0 0 0 1 0 0 0 1,0 0 500,-1", "obj.csv:2: obj_id 77 is not in models_info.json");
  variant("rot.csv", 1, id + "1,0.5,1 0 0 0 1.1 0 0 0 1,0 0 500,-1", "rot.csv:2: R is not a rotation");
  variant("dup.csv", lines.size(), lines[1], "dup.csv:" + std::to_string(lines.size() + 1) + ": repeats line 2");
  lines.push_back(id + "1,0.5,1 0 0 0 1 0 0 0 1,0 0 500,1.0");  // a timed row; then one at another time
  variant("time.csv", lines.size(), id + "1,0.4,1 0 0 0 1 0 0 0 1,0 0 501,2.5", "differs from line");
  // Rows for an image the split does not have: counted, reported and skipped.
  std::vector<BopPoseResult> extra = rows;
  extra.push_back(rows[0]);
  extra.back().im_id = 999;
  WriteBopResults(t / "noimage.csv", extra);
  const testing::CommandResult r = Eval(t / "noimage.csv", t / "out_noimage");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  EXPECT_NE(r.output.find("1 for images not in the split (skipped)"), std::string::npos) << r.output;
  EXPECT_EQ(Scores(t / "out_noimage")["counts"]["image_not_in_dataset"].get<int>(), 1);
}

}  // namespace
}  // namespace gtforge
