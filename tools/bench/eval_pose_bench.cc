// gtforge bench eval-pose: the BOP19 pose errors of N perturbed estimates over a rendered BOP
// dataset, errors per second per type (one thread), VSD against the two renders it needs alone,
// and the whole error pass on 1 and N threads.
#include <Eigen/Geometry>
#include <cstdio>
#include <filesystem>
#include <functional>
#include <memory>
#include <random>
#include <unistd.h>

#include "formats/bop_io.h"
#include "formats/image_io.h"
#include "libdata/parallel.h"
#include "tools/bench/bench_timing.h"
#include "tools/bench/benches.h"
#include "tools/pipelines/eval_pose_errors.h"

namespace gtforge {

namespace {

namespace fs = std::filesystem;

struct EvalPoseBenchArgs {
  std::string dataset = "out/demo", split = "train_pbr";
  int estimates = 10000;
  int threads = DefaultThreadCount();
};

// The dataset's targets with `n` estimates spread over its GT instances: each a GT pose turned
// by N(0, 5 deg) about a random axis and moved by N(0, 10 mm) per axis (seeded).
PoseEvalInputs BenchInputs(const EvalPoseBenchArgs& a) {
  const fs::path csv = fs::temp_directory_path() / ("gtforge-bench-eval-pose-" + std::to_string(getpid()) + ".csv");
  std::vector<BopPoseResult> none;
  WriteBopResults(csv, none);
  PoseEvalInputs in = ReadPoseEvalInputs(a.dataset, a.split, csv, "");
  fs::remove(csv);
  std::mt19937_64 rng(7);
  std::normal_distribution<double> angle(0, 5 * M_PI / 180), shift(0, 0.01), axis(0, 1);
  std::vector<std::pair<size_t, size_t>> instances;  // image, gt
  for (size_t i = 0; i < in.images.size(); ++i)
    for (size_t g = 0; g < in.images[i].gt.size(); ++g)
      if (in.images[i].inst_count.count(in.images[i].gt[g].obj_id)) instances.push_back({i, g});
  if (instances.empty()) throw std::runtime_error(a.dataset + ": no target instances to perturb");
  for (int k = 0; k < a.estimates; ++k) {
    const auto [i, g] = instances[k % instances.size()];
    const Rigid3& gt = in.images[i].gt[g].cam_from_model;
    const Eigen::Vector3d ax = Eigen::Vector3d(axis(rng), axis(rng), axis(rng)).normalized();
    PoseEvalEstimate e;
    e.line = k + 2;
    e.obj_id = in.images[i].gt[g].obj_id;
    e.score = 1.0 / (1 + k);
    e.cam_from_model = Rigid3(Eigen::AngleAxisd(angle(rng), ax).toRotationMatrix() * gt.rotation,
                              gt.translation + Eigen::Vector3d(shift(rng), shift(rng), shift(rng)));
    in.images[i].estimates.push_back(e);
  }
  in.counts.evaluated = a.estimates;
  return in;
}

int BenchEvalPose(const EvalPoseBenchArgs& a) {
  const PoseEvalInputs in = BenchInputs(a);
  const PoseEvalModels models = LoadPoseEvalModels(in, true);
  struct Pair {
    const PoseEvalImage* im;
    const PoseEvalEstimate* est;
    const Rigid3* gt;
  };
  std::vector<Pair> pairs;
  std::map<const PoseEvalImage*, RectDistance> test;
  for (const PoseEvalImage& im : in.images) {
    for (const PoseEvalEstimate& e : im.estimates)
      for (const GtPose& g : im.gt)
        if (g.obj_id == e.obj_id) pairs.push_back({&im, &e, &g.cam_from_model});
    const Image16 raw = ReadPng16(im.depth_path);
    test[&im] = {PixelRect{0, 0, raw.width, raw.height}, TestDistance(raw, im.camera.depth_scale, im.camera.K)};
  }
  std::printf("eval pose: %s/%s, %d estimates on %zu images, %zu estimate-GT pairs, %dx%d, %d threads\n",
              a.dataset.c_str(), a.split.c_str(), a.estimates, in.images.size(), pairs.size(), in.width, in.height,
              a.threads);
  std::printf("(each error on every pair, without bop_toolkit's sphere shortcuts; one thread)\n");
  double sink = 0;
  auto per_pair = [&](const char* name, const std::function<double(const Pair&)>& fn) {
    const double s = SecondsOf([&] {
      for (const Pair& p : pairs) sink += fn(p);
    });
    std::printf("  %-22s %10.0f pairs/s  (%.3f s)\n", name, pairs.size() / s, s);
    return s;
  };
  auto pts = [&](const Pair& p) -> const PosePoints& { return *models.points.at(p.est->obj_id); };
  auto syms = [&](const Pair& p) -> const std::vector<ModelSymmetry>& { return models.symmetries.at(p.est->obj_id); };
  per_pair("MSSD", [&](const Pair& p) { return MssdError(p.est->cam_from_model, *p.gt, pts(p), syms(p)); });
  per_pair("MSPD", [&](const Pair& p) { return MspdError(p.est->cam_from_model, *p.gt, p.im->camera.K, pts(p), syms(p)); });
  per_pair("ADD", [&](const Pair& p) { return AddError(p.est->cam_from_model, *p.gt, pts(p)); });
  per_pair("ADD-S (k-d tree)", [&](const Pair& p) { return AdiError(p.est->cam_from_model, *p.gt, pts(p)); });
  per_pair("proj", [&](const Pair& p) { return ProjError(p.est->cam_from_model, *p.gt, p.im->camera.K, pts(p)); });
  per_pair("re, te", [&](const Pair& p) {
    return RotationErrorDeg(p.est->cam_from_model.rotation, p.gt->rotation) +
           TranslationError(p.est->cam_from_model.translation, p.gt->translation);
  });
  auto cam = [&](const Pair& p) { return PinholeCamera::FromK(p.im->camera.K, in.width, in.height); };
  const double renders = per_pair("renders alone (2/pair)", [&](const Pair& p) {
    return RenderModelDistance(models, p.est->obj_id, p.est->cam_from_model, cam(p)).dist.data.size() +
           RenderModelDistance(models, p.est->obj_id, *p.gt, cam(p)).dist.data.size();
  });
  const std::vector<double> taus = Bop19VsdTaus();
  const double vsd = per_pair("VSD (renders + counts)", [&](const Pair& p) {
    const RectDistance e = RenderModelDistance(models, p.est->obj_id, p.est->cam_from_model, cam(p));
    const RectDistance g = RenderModelDistance(models, p.est->obj_id, *p.gt, cam(p));
    return VsdOfRenders(test.at(p.im), e, g, VsdParams{0.015, taus, in.models_info.at(p.est->obj_id).diameter})[0];
  });
  std::printf("  VSD / its renders alone: %.2fx the time\n", vsd / renders);
  std::printf("whole error pass (all types, bop_toolkit's shortcuts, GT renders shared per image):\n");
  double t1 = 0;
  for (int threads : {1, a.threads}) {
    if (threads == 1 && t1 > 0) continue;
    PoseErrorOptions o;
    o.threads = threads;
    const double s = SecondsOf([&] { sink += ComputePoseErrors(in, models, o, SilentProgress()).size(); });
    if (threads == 1) t1 = s;
    std::printf("  %2d thread(s): %8.0f estimates/s  (%.3f s, %.2fx of 1 thread)\n", threads, a.estimates / s, s, t1 / s);
  }
  std::printf("reference: bop_toolkit's published T-LESS time, 2238 s on one worker (its own table; not run here)\n");
  return sink == 12345.678 ? 1 : 0;  // keeps the work observable
}

}  // namespace

void AddEvalPoseBench(CLI::App& bench, int& exit_code) {
  auto* cmd = bench.add_subcommand(
      "eval-pose", "BOP19 pose errors per second per type over a rendered BOP dataset; VSD against its renders alone; threads.");
  cmd->footer("Example:\n  gtforge render samples/scene.json -o out/demo && gtforge bench eval-pose --dataset out/demo");
  auto a = std::make_shared<EvalPoseBenchArgs>();
  cmd->add_option("--dataset", a->dataset, "rendered BOP dataset (default out/demo)");
  cmd->add_option("--split", a->split, "split folder (default train_pbr)");
  cmd->add_option("-n,--estimates", a->estimates, "perturbed estimates (default 10000)")->check(CLI::PositiveNumber);
  cmd->add_option("-j,--threads", a->threads, "threads of the last run (default: all cores)")->check(CLI::PositiveNumber);
  cmd->callback([a, &exit_code] { exit_code = BenchEvalPose(*a); });
}

}  // namespace gtforge
