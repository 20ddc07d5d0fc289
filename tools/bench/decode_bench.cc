// gtforge bench decode: instances/s of the two voting decoders (libdata/keypoint_voting.h) on
// 640x480 frames with 8 keypoints, against the same voting written in numpy (Debian's
// /usr/bin/python3), both on the same noisy maps in the same run.
#include <unistd.h>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <memory>
#include <string>
#include <vector>

#include "formats/npy.h"
#include "libdata/keypoint_voting.h"
#include "libdata/parallel.h"
#include "libdata/random.h"
#include "tools/bench/bench_timing.h"
#include "tools/bench/benches.h"

namespace gtforge {

namespace {

namespace fs = std::filesystem;

// The steps of libdata/keypoint_voting.h, vectorised over pairs, candidates and pixels.
constexpr char kNumpyVoting[] = R"PY(
import json, sys, time
import numpy as np
cfg = json.load(open(sys.argv[1])); d = sys.argv[2]
P, TOL, GROW, CAND, SP, COS, ROUNDS, CONF = (cfg[k] for k in
    ("pairs", "tolerance", "neighbourhood", "candidates", "score_pixels", "inlier_cos", "max_rounds", "confidence"))
rng = np.random.default_rng(0)
def subset(n):
    return np.arange(n) if SP == 0 or n <= SP else np.sort(rng.choice(n, SP, replace=False))
def pairs(px):
    a = rng.integers(0, len(px), P); b = rng.integers(0, len(px) - 1, P); b[b >= a] += 1
    return a, b
def distance_vote(px, dist):
    lo, hi = px.min(0), px.max(0); side = (hi - lo + 1).max(); diag = np.linalg.norm(hi - lo + 1)
    win2 = max(3.0, 0.05 * diag) ** 2; out = []; s = subset(len(px))
    for k in range(dist.shape[1]):
        dk = dist[:, k]; a, b = pairs(px)
        pa, pb, ra, rb = px[a], px[b], dk[a], dk[b]
        ab = pb - pa; D = np.linalg.norm(ab, axis=1); ok = D > 0
        pa, pb, ra, rb, ab, D = pa[ok], pb[ok], ra[ok], rb[ok], ab[ok], D[ok]
        A = (ra * ra - rb * rb + D * D) / (2 * D); h2 = ra * ra - A * A; ok = h2 >= 0
        dirv = ab[ok] / D[ok, None]; mid = pa[ok] + A[ok, None] * dirv; perp = np.stack([-dirv[:, 1], dirv[:, 0]], 1)
        h = np.sqrt(h2[ok])[:, None]; H = np.concatenate([mid + h * perp, mid - h * perp])
        H = H[np.all((H >= lo - GROW * side) & (H <= hi + GROW * side), axis=1)]
        dens = ((H[:, None, :] - H[None, :, :]) ** 2).sum(-1) <= win2
        c = H[dens[np.argmax(dens.sum(1))]]
        c = c[(np.arange(min(len(c), CAND)) * len(c)) // min(len(c), CAND)]
        sp, sd = px[s], dk[s]
        r = np.linalg.norm(c[:, None, :] - sp[None, :, :], axis=2)
        w = (np.abs(r - sd[None, :]) < TOL * np.maximum(sd, 1)[None, :]).sum(1)
        x = c[np.argmax(w)].astype(np.float64)
        for _ in range(5):
            diff = x - px; rr = np.linalg.norm(diff, axis=1)
            m = (np.abs(dk - rr) < TOL * np.maximum(dk, 1)) & (rr > 1e-6)
            J = diff[m] / rr[m, None]; res = rr[m] - dk[m]
            JtJ = J.T @ J
            if np.linalg.det(JtJ) <= 1e-9 * (1 + np.trace(JtJ) ** 2): break
            delta = np.linalg.solve(JtJ, J.T @ res); x = x - delta
            if delta @ delta < 1e-8: break
        out.append(x)
    return np.array(out)
def count(h, p, v):
    dx = h[:, None, :] - p[None, :, :]
    return ((dx * v[None, :, :]).sum(-1) > COS * np.linalg.norm(dx, axis=2))
def vector_vote(px, vec):
    out = []; s = subset(len(px))
    for k in range(vec.shape[1]):
        vk = vec[:, k, :]; sp, sv = px[s], vk[s]
        best, best_n, total = None, -1, 0
        for _ in range(ROUNDS):
            a, b = pairs(px); va, vb = vk[a], vk[b]
            det = va[:, 1] * vb[:, 0] - va[:, 0] * vb[:, 1]; ok = np.abs(det) >= 1e-6
            ab = px[b] - px[a]; t = (ab[:, 1] * vb[:, 0] - ab[:, 0] * vb[:, 1])[ok] / det[ok]
            H = px[a][ok] + t[:, None] * va[ok]; total += len(H)
            n = count(H, sp, sv).sum(1)
            if len(n) and n.max() > best_n: best_n, best = n.max(), H[np.argmax(n)]
            r = best_n / len(sp)
            if 1 - (1 - r * r) ** total > CONF: break
        x = best.astype(np.float64)
        for _ in range(2):
            m = count(x[None], px, vk)[0]; nrm = np.stack([-vk[m, 1], vk[m, 0]], 1)
            A = nrm.T @ nrm; bb = (nrm * (nrm * px[m]).sum(1, keepdims=True)).sum(0)
            if np.linalg.det(A) <= 1e-9 * (1 + np.trace(A) ** 2): break
            x = np.linalg.solve(A, bb)
        out.append(x)
    return np.array(out)
for name, fn, kind in (("distance", distance_vote, "dist"), ("vector", vector_vote, "vec")):
    errs, secs = [], []
    for i in range(cfg["instances"]):
        px = np.load(f"{d}/px_{i}.npy").astype(np.float64); m = np.load(f"{d}/{kind}_{i}.npy").astype(np.float64)
        kp = np.load(f"{d}/kp_{i}.npy")
        t0 = time.perf_counter(); x = fn(px, m); secs.append(time.perf_counter() - t0)
        errs.append(np.linalg.norm(x - kp, axis=1).mean())
    print(name, len(secs) / sum(secs), float(np.mean(errs)))
)PY";

struct BenchInstance {
  KeypointMaps distance, vector;
  std::vector<Eigen::Vector2d> keypoints;
};

std::vector<BenchInstance> MakeInstances(int n, int keypoints, double sigma, double outliers) {
  std::vector<BenchInstance> out;
  for (int i = 0; i < n; ++i) {
    Random rng(1000 + i);
    const double cx = rng.Uniform(160, 480), cy = rng.Uniform(130, 350), a = rng.Uniform(40, 70), b = rng.Uniform(35, 60);
    std::vector<Eigen::Vector2f> pixels;
    for (int y = 0; y < 480; ++y)
      for (int x = 0; x < 640; ++x)
        if (std::pow((x - cx) / a, 2) + std::pow((y - cy) / b, 2) < 1) pixels.emplace_back(x, y);
    BenchInstance in;
    for (int k = 0; k < keypoints; ++k) {
      const double r = rng.Uniform(0, 1.2), t = rng.Uniform(0, 2 * M_PI);
      in.keypoints.emplace_back(cx + r * a * std::cos(t), cy + r * b * std::sin(t));
    }
    in.distance = KeypointMapsFor(pixels, in.keypoints, true, false);
    in.vector = KeypointMapsFor(pixels, in.keypoints, false, true);
    AddMapNoise(in.distance, in.keypoints, {sigma, outliers, 7u + i});
    AddMapNoise(in.vector, in.keypoints, {sigma, outliers, 7u + i});
    out.push_back(std::move(in));
  }
  return out;
}

// Runs the numpy voting; returns {distance inst/s, distance error, vector inst/s, vector error}
// or an empty vector when python3 / numpy is unavailable.
std::vector<double> RunNumpy(const std::vector<BenchInstance>& inst, const VotingOptions& o) {
  const fs::path dir = fs::temp_directory_path() / ("gtforge_bench_decode_" + std::to_string(::getpid()));
  fs::create_directories(dir);
  for (size_t i = 0; i < inst.size(); ++i) {
    const size_t p = inst[i].distance.pixels.size(), k = inst[i].keypoints.size();
    const std::string s = std::to_string(i);
    WriteNpy(dir / ("px_" + s + ".npy"), NpyDtype::kF4, {p, 2}, inst[i].distance.pixels.data(), p * 8);
    WriteNpy(dir / ("dist_" + s + ".npy"), NpyDtype::kF4, {p, k}, inst[i].distance.distances.data(), p * k * 4);
    WriteNpy(dir / ("vec_" + s + ".npy"), NpyDtype::kF4, {p, k, 2}, inst[i].vector.vectors.data(), p * k * 8);
    std::vector<double> kp;
    for (const Eigen::Vector2d& q : inst[i].keypoints) kp.push_back(q.x()), kp.push_back(q.y());
    WriteNpy(dir / ("kp_" + s + ".npy"), NpyDtype::kF8, {k, 2}, kp.data(), kp.size() * 8);
  }
  std::ofstream(dir / "cfg.json") << "{\"pairs\": " << o.pairs << ", \"tolerance\": " << o.tolerance
                                  << ", \"neighbourhood\": " << o.neighbourhood << ", \"candidates\": " << o.candidates
                                  << ", \"score_pixels\": " << o.score_pixels << ", \"inlier_cos\": " << o.inlier_cos
                                  << ", \"max_rounds\": " << o.max_rounds << ", \"confidence\": " << o.confidence
                                  << ", \"instances\": " << inst.size() << "}";
  std::ofstream(dir / "voting.py") << kNumpyVoting;
  const std::string cmd = "/usr/bin/python3 '" + (dir / "voting.py").string() + "' '" + (dir / "cfg.json").string() +
                          "' '" + dir.string() + "' 2>&1";
  std::unique_ptr<FILE, int (*)(FILE*)> pipe(popen(cmd.c_str(), "r"), pclose);
  std::vector<double> out;
  std::string text;
  char line[512];
  while (pipe && fgets(line, sizeof line, pipe.get())) {
    text += line;
    char name[32];
    double rate = 0, err = 0;
    if (std::sscanf(line, "%31s %lf %lf", name, &rate, &err) == 3) out.push_back(rate), out.push_back(err);
  }
  fs::remove_all(dir);
  if (out.size() != 4) {
    std::printf("numpy reference failed:\n%s", text.c_str());
    return {};
  }
  return out;
}

int BenchDecode(int instances, int keypoints, double sigma, double outliers, int threads, int repeats) {
  const std::vector<BenchInstance> inst = MakeInstances(instances, keypoints, sigma, outliers);
  size_t pixels = 0;
  for (const BenchInstance& i : inst) pixels += i.distance.pixels.size();
  const VotingOptions o;
  std::printf("%d instances on 640x480 frames, %zu mask pixels on average, %d keypoints, noise sigma %.1f px + %.0f %% "
              "outliers; pairs %d, score pixels %d; median of %d\n",
              instances, pixels / inst.size(), keypoints, sigma, 100 * outliers, o.pairs, o.score_pixels, repeats);
  double err[2] = {0, 0}, rate1[2], raten[2];
  for (int d = 0; d < 2; ++d) {
    auto vote = [&](int i) {
      const std::vector<VotedKeypoint> kp =
          d == 0 ? VoteKeypointsByDistance(inst[i].distance, o) : VoteKeypointsByVector(inst[i].vector, o);
      double e = 0;
      for (size_t k = 0; k < kp.size(); ++k) e += (kp[k].point - inst[i].keypoints[k]).norm() / kp.size();
      return e;
    };
    for (int i = 0; i < instances; ++i) err[d] += vote(i) / instances;
    rate1[d] = instances / MedianSeconds(repeats, [&] { for (int i = 0; i < instances; ++i) vote(i); }, 0);
    raten[d] = instances / MedianSeconds(repeats, [&] { ParallelFor(instances, threads, vote); }, 0);
  }
  const std::vector<double> np = RunNumpy(inst, o);
  const char* names[2] = {"distance voting (seed 002)", "vector voting (PVNet)"};
  for (int d = 0; d < 2; ++d) {
    std::printf("%-27s gtforge %8.1f inst/s (1 thread), %8.1f inst/s (%d threads); mean keypoint error %.3f px\n",
                names[d], rate1[d], raten[d], threads, err[d]);
    if (!np.empty())
      std::printf("%-27s numpy   %8.2f inst/s (1 process);  mean keypoint error %.3f px; gtforge / numpy: %.0fx "
                  "(1 thread), %.0fx (%d threads)\n",
                  "", np[2 * d], np[2 * d + 1], rate1[d] / np[2 * d], raten[d] / np[2 * d], threads);
  }
  return np.empty() ? 1 : 0;
}

}  // namespace

void AddDecodeBench(CLI::App& bench, int& exit_code) {
  auto* cmd = bench.add_subcommand(
      "decode", "distance and vector voting, instances/s on 640x480 frames, vs the same voting in numpy");
  struct Args {
    int instances = 24, keypoints = 8, threads = DefaultThreadCount(), repeats = 3;
    double sigma = 2, outliers = 0.2;
  };
  auto a = std::make_shared<Args>();
  cmd->add_option("--instances", a->instances, "synthetic instances (ellipses of ~9000 px)")->check(CLI::PositiveNumber);
  cmd->add_option("-k,--keypoints", a->keypoints, "keypoints per instance")->check(CLI::PositiveNumber);
  cmd->add_option("--noise-px", a->sigma, "Gaussian noise sigma of the maps (px)")->check(CLI::NonNegativeNumber);
  cmd->add_option("--outliers", a->outliers, "outlier share of the maps")->check(CLI::Range(0.0, 1.0));
  cmd->add_option("-j,--threads", a->threads, "threads for the all-threads figure")->check(CLI::PositiveNumber);
  cmd->add_option("--repeats", a->repeats, "timed repetitions (the median is reported)")->check(CLI::PositiveNumber);
  cmd->callback([a, &exit_code] {
    exit_code = BenchDecode(a->instances, a->keypoints, a->sigma, a->outliers, a->threads, a->repeats);
  });
}

}  // namespace gtforge
