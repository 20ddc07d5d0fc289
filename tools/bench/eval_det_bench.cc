#include "tools/bench/benches.h"

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <functional>
#include <memory>
#include <random>
#include <vector>
#include <unistd.h>

#include "formats/atomic_file.h"
#include "formats/detection_io.h"
#include "libdata/parallel.h"
#include "libdata/scannet_det_classes.h"
#include "tools/bench/bench_timing.h"

namespace gtforge {

namespace {

// ScanNet-val-like random scenes: `gt_per_scene` boxes, `preds` predictions of which a third
// are jittered copies of GT boxes, the rest random; distinct scores.
std::vector<DetEvalScene> RandomScenes(int scenes, int gt_per_scene, int preds, unsigned seed) {
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> pos(0, 8), size(0.2, 2), jitter(-0.15, 0.15), u(0, 1);
  std::uniform_int_distribution<int> cls(0, kScanNetDetClassCount - 1);
  auto random_box = [&] {
    AxisBox3 b;
    for (int k = 0; k < 3; ++k) b.centre[k] = pos(rng), b.size[k] = size(rng);
    return b;
  };
  std::vector<DetEvalScene> out(scenes);
  for (int s = 0; s < scenes; ++s) {
    out[s].name = "scene" + std::to_string(s);
    for (int g = 0; g < gt_per_scene; ++g) out[s].gt.push_back({random_box(), cls(rng)});
    for (int p = 0; p < preds; ++p) {
      ScoredBox3 d;
      if (p % 3 == 0) {
        const LabeledBox3& g = out[s].gt[rng() % out[s].gt.size()];
        d.box = g.box;
        for (int k = 0; k < 3; ++k) d.box.centre[k] += jitter(rng), d.box.size[k] *= 1 + jitter(rng);
        d.label = g.label;
        d.score = 0.5 + 0.5 * u(rng);
      } else {
        d.box = random_box();
        d.label = cls(rng);
        d.score = 0.5 * u(rng);
      }
      out[s].pred.push_back(d);
    }
  }
  return out;
}

int BenchEvalDet(int scenes, int preds, int gt_per_scene, int threads, int repeats) {
  const std::vector<DetEvalScene> data = RandomScenes(scenes, gt_per_scene, preds, 20240601);
  std::printf("eval det: %d scenes x %d predictions (%d GT boxes each), 18 classes, IoU 0.25 and 0.5, median of %d\n",
              scenes, preds, gt_per_scene, repeats);
  DetEvalOptions o;
  double map25 = 0;
  for (int t : {1, threads}) {
    o.threads = t;
    const double s = MedianSeconds(repeats, [&] { map25 = EvaluateDetections(data, o)[0].map; });
    std::printf("EvaluateDetections, %2d thread(s): %8.4f s  (mAP@0.25 %.4f)\n", t, s, map25);
    if (threads == 1) break;
  }
  // End to end: the same predictions through the JSON reader.
  nlohmann::json pj = nlohmann::json::object(), gj = nlohmann::json::object();
  for (const DetEvalScene& s : data) {
    auto& pl = pj[s.name] = nlohmann::json::array();
    for (const ScoredBox3& p : s.pred)
      pl.push_back({{"bbox", {p.box.centre[0], p.box.centre[1], p.box.centre[2], p.box.size[0], p.box.size[1], p.box.size[2]}},
                    {"label", p.label}, {"score", p.score}});
    auto& gl = gj[s.name] = nlohmann::json::array();
    for (const LabeledBox3& g : s.gt)
      gl.push_back({{"bbox", {g.box.centre[0], g.box.centre[1], g.box.centre[2], g.box.size[0], g.box.size[1], g.box.size[2]}},
                    {"label", g.label}});
  }
  const std::filesystem::path dir =
      std::filesystem::temp_directory_path() / ("gtforge_bench_evaldet_" + std::to_string(::getpid()));
  const std::string ptext = pj.dump();
  WriteFileAtomic(dir / "pred.json", ptext);
  WriteFileAtomic(dir / "gt.json", gj.dump());
  o.threads = threads;
  const double e2e = MedianSeconds(repeats, [&] {
    const DetGroundTruth gt = ReadDetGroundTruth(dir / "gt.json", DetIntLabels::kClassIndex);
    const auto pred = ReadDetPredictions(dir / "pred.json", DetIntLabels::kClassIndex);
    map25 = EvaluateDetections(JoinDetScenes(gt, pred), o)[0].map;
  });
  std::filesystem::remove_all(dir);
  std::printf("read GT + predictions JSON (%.1f MB) and evaluate, %d thread(s): %.4f s  (mAP@0.25 %.4f)\n",
              ptext.size() / 1e6, threads, e2e, map25);
  return 0;
}

}  // namespace

void AddEvalDetBench(CLI::App& bench, int& exit_code) {
  auto* cmd = bench.add_subcommand("eval-det", "eval det speed: 312 scenes x 1000 random predictions (median of repeats)");
  struct Args {
    int scenes = 312, preds = 1000, gt = 20, threads = DefaultThreadCount(), repeats = 5;
  };
  auto a = std::make_shared<Args>();
  cmd->add_option("--scenes", a->scenes, "scenes")->check(CLI::PositiveNumber);
  cmd->add_option("--preds", a->preds, "predictions per scene")->check(CLI::PositiveNumber);
  cmd->add_option("--gt", a->gt, "GT boxes per scene")->check(CLI::PositiveNumber);
  cmd->add_option("-j,--threads", a->threads, "threads for the all-threads figure")->check(CLI::PositiveNumber);
  cmd->add_option("--repeats", a->repeats, "timed repetitions (the median is reported)")->check(CLI::PositiveNumber);
  cmd->callback([a, &exit_code] { exit_code = BenchEvalDet(a->scenes, a->preds, a->gt, a->threads, a->repeats); });
}

}  // namespace gtforge
