// gtforge bench eval-pose: the BOP19 pose errors of N perturbed estimates (or a results CSV's)
// over a rendered BOP dataset: estimates per second per error type on 1 and N threads, VSD with
// its two renders, the renders alone and its counts alone, and the whole error pass.
#include <Eigen/Geometry>
#include <cstdio>
#include <filesystem>
#include <functional>
#include <limits>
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
  std::string pred;  // BOP19 results CSV; empty: perturbed GT poses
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

constexpr double kInf = std::numeric_limits<double>::infinity();

struct Pair {
  const PoseEvalImage* im;
  const PoseEvalEstimate* est;
  const Rigid3* gt;
};

int BenchEvalPose(const EvalPoseBenchArgs& a) {
  PoseEvalInputs in;
  PoseEvalModels models;
  const double load_s = SecondsOf([&] {
    in = a.pred.empty() ? BenchInputs(a) : ReadPoseEvalInputs(a.dataset, a.split, a.pred, "");
    models = LoadPoseEvalModels(in, true);
  });
  const long long estimates = in.counts.evaluated;
  std::vector<Pair> pairs;
  std::map<const PoseEvalImage*, RectDistance> test;
  for (const PoseEvalImage& im : in.images) {
    for (const PoseEvalEstimate& e : im.estimates)
      for (const GtPose& g : im.gt)
        if (g.obj_id == e.obj_id) pairs.push_back({&im, &e, &g.cam_from_model});
    const Image16 raw = ReadPng16(im.depth_path);
    test[&im] = {PixelRect{0, 0, raw.width, raw.height}, TestDistance(raw, im.camera.depth_scale, im.camera.K)};
  }
  std::printf("eval pose: %s/%s, %lld estimates%s on %zu images, %zu estimate-GT pairs, %dx%d\n", a.dataset.c_str(),
              a.split.c_str(), estimates, a.pred.empty() ? " (perturbed GT)" : (" from " + a.pred).c_str(),
              in.images.size(), pairs.size(), in.width, in.height);
  std::printf("start-up (read inputs, load models, symmetries): %.3f s\n", load_s);
  std::printf("each error on every pair with bop_toolkit's shortcuts (ADD, ADD-S, MSSD inf when the centres\n"
              "are a diameter apart; VSD 1 when the sphere projections do not overlap):\n");
  std::printf("  %-26s %14s %14s %8s\n", "error", "1 thread", std::to_string(a.threads).append(" threads").c_str(),
              "scaling");
  double sink = 0;
  auto per_type = [&](const char* name, const std::function<double(const Pair&)>& fn) {
    std::vector<double> out(pairs.size());
    auto run = [&](int threads) {
      return SecondsOf([&] { ParallelFor(static_cast<int>(pairs.size()), threads, [&](int i) { out[i] = fn(pairs[i]); }); });
    };
    const double s1 = run(1), sn = a.threads == 1 ? s1 : run(a.threads);
    for (double v : out) sink += v;
    std::printf("  %-26s %8.0f est/s %8.0f est/s %7.2fx  (%.3f s, %.3f s)\n", name, estimates / s1, estimates / sn,
                s1 / sn, s1, sn);
  };
  auto pts = [&](const Pair& p) -> const PosePoints& { return *models.points.at(p.est->obj_id); };
  auto syms = [&](const Pair& p) -> const std::vector<ModelSymmetry>& { return models.symmetries.at(p.est->obj_id); };
  auto near = [&](const Pair& p) {
    return (p.est->cam_from_model.translation - p.gt->translation).norm() < in.models_info.at(p.est->obj_id).diameter;
  };
  per_type("MSSD", [&](const Pair& p) { return near(p) ? MssdError(p.est->cam_from_model, *p.gt, pts(p), syms(p)) : kInf; });
  per_type("MSPD", [&](const Pair& p) { return MspdError(p.est->cam_from_model, *p.gt, p.im->camera.K, pts(p), syms(p)); });
  per_type("ADD", [&](const Pair& p) { return near(p) ? AddError(p.est->cam_from_model, *p.gt, pts(p)) : kInf; });
  per_type("ADD-S (k-d tree)", [&](const Pair& p) { return near(p) ? AdiError(p.est->cam_from_model, *p.gt, pts(p)) : kInf; });
  per_type("proj", [&](const Pair& p) { return ProjError(p.est->cam_from_model, *p.gt, p.im->camera.K, pts(p)); });
  per_type("re, te", [&](const Pair& p) {
    return RotationErrorDeg(p.est->cam_from_model.rotation, p.gt->rotation) +
           TranslationError(p.est->cam_from_model.translation, p.gt->translation);
  });
  auto cam = [&](const Pair& p) { return PinholeCamera::FromK(p.im->camera.K, in.width, in.height); };
  auto overlap = [&](const Pair& p) {
    return SphereProjectionsOverlap(0.5 * in.models_info.at(p.est->obj_id).diameter, p.est->cam_from_model.translation,
                                    p.gt->translation);
  };
  per_type("VSD renders alone (2/pair)", [&](const Pair& p) {
    if (!overlap(p)) return 0.0;
    return double(RenderModelDistance(models, p.est->obj_id, p.est->cam_from_model, cam(p)).dist.data.size() +
                  RenderModelDistance(models, p.est->obj_id, *p.gt, cam(p)).dist.data.size());
  });
  const std::vector<double> taus = Bop19VsdTaus();
  auto vsd = [&](const Pair& p, double* math_s) {
    if (!overlap(p)) return 1.0;
    const RectDistance e = RenderModelDistance(models, p.est->obj_id, p.est->cam_from_model, cam(p));
    const RectDistance g = RenderModelDistance(models, p.est->obj_id, *p.gt, cam(p));
    const VsdParams params{0.015, taus, in.models_info.at(p.est->obj_id).diameter};
    if (!math_s) return VsdOfRenders(test.at(p.im), e, g, params)[0];
    double v = 0;
    *math_s += SecondsOf([&] { v = VsdOfRenders(test.at(p.im), e, g, params)[0]; });
    return v;
  };
  per_type("VSD (2 renders + counts)", [&](const Pair& p) { return vsd(p, nullptr); });
  double math_s = 0;
  for (const Pair& p : pairs) sink += vsd(p, &math_s);
  std::printf("  %-26s %8.0f est/s %14s %8s  (%.3f s)\n", "VSD counts w/o renders", estimates / math_s, "-", "-", math_s);
  std::printf("whole error pass (all types, shortcuts, each GT rendered once per image):\n");
  double t1 = 0;
  for (int threads : {1, a.threads}) {
    if (threads == 1 && t1 > 0) continue;
    PoseErrorOptions o;
    o.threads = threads;
    const double s = SecondsOf([&] { sink += ComputePoseErrors(in, models, o, SilentProgress()).size(); });
    if (threads == 1) t1 = s;
    std::printf("  %2d thread(s): %8.0f estimates/s  (%.3f s, %.2fx of 1 thread)\n", threads, estimates / s, s, t1 / s);
  }
  std::printf("reference: bop_toolkit's published T-LESS time, 2238 s on one worker for 7000 estimates (its\n"
              "tests/README.md, megapose-CNOS; VSD, MSSD, MSPD and scores): 0.32 s per estimate; not run here,\n"
              "see scripts/bench_bop_toolkit.py for bop_toolkit's error code timed on this machine\n");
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
  cmd->add_option("--pred", a->pred, "BOP19 results CSV to use instead of perturbed GT poses (its evaluated estimates)");
  cmd->add_option("-n,--estimates", a->estimates, "perturbed estimates (default 10000)")->check(CLI::PositiveNumber);
  cmd->add_option("-j,--threads", a->threads, "threads of the last run (default: all cores)")->check(CLI::PositiveNumber);
  cmd->callback([a, &exit_code] { exit_code = BenchEvalPose(*a); });
}

}  // namespace gtforge
