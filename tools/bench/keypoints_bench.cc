#include "tools/bench/benches.h"

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <functional>
#include <limits>
#include <vector>

#include "annotate/keypoints.h"
#include "libdata/mesh.h"
#include "libdata/parallel.h"
#include "tools/bench/bench_timing.h"

namespace gtforge {

namespace {

// The textbook O(N*K^2) form: every step recomputes each point's distance to the centre and to
// every chosen point. Same float arithmetic as annotate/keypoints.cc.
std::vector<int> BruteForceFps(const std::vector<Eigen::Vector3f>& p, int k) {
  Eigen::Vector3f lo = p[0], hi = p[0];
  for (const auto& q : p) lo = lo.cwiseMin(q), hi = hi.cwiseMax(q);
  const Eigen::Vector3f c = (hi + lo) / 2.f;
  auto d2 = [](const Eigen::Vector3f& a, const Eigen::Vector3f& b) {
    const float x = a.x() - b.x(), y = a.y() - b.y(), z = a.z() - b.z();
    return x * x + y * y + z * z;
  };
  std::vector<int> chosen;
  std::vector<char> taken(p.size(), 0);
  for (int s = 0; s < k; ++s) {
    float best = -1.f;
    int arg = -1;
    for (size_t i = 0; i < p.size(); ++i) {
      if (taken[i]) continue;
      float m = d2(p[i], c);
      for (int j : chosen) m = std::min(m, d2(p[i], p[j]));
      if (m > best) best = m, arg = static_cast<int>(i);
    }
    chosen.push_back(arg);
    taken[arg] = 1;
  }
  return chosen;
}

int BenchKeypoints(int k, int rings, int threads, int repeats) {
  const TriangleMesh sphere = MakeUvSphere(0.1f, rings, 2 * rings);
  const std::vector<Eigen::Vector3f>& pts = sphere.vertices;
  std::printf("mesh: UV sphere, %zu vertices; K = %d; median of %d\n", pts.size(), k, repeats);
  std::vector<int> fast1, fastn, brute;
  const double t1 = MedianSeconds(repeats, [&] { fast1 = FarthestPointSampling(pts, k, 1); }, 0);
  const double tn = MedianSeconds(repeats, [&] { fastn = FarthestPointSampling(pts, k, threads); }, 0);
  const double tb = MedianSeconds(1, [&] { brute = BruteForceFps(pts, k); });
  std::printf("gtforge FPS O(N*K), 1 thread:     %9.2f ms\n", t1 * 1e3);
  std::printf("gtforge FPS O(N*K), %2d threads:   %9.2f ms\n", threads, tn * 1e3);
  std::printf("brute force O(N*K^2), 1 thread:  %9.2f ms (one run)\n", tb * 1e3);
  std::printf("speed-up over brute force:       %9.1fx (1 thread), %.1fx (%d threads)\n", tb / t1, tb / tn, threads);
  const bool same = fast1 == brute && fastn == brute;
  std::printf("keypoints identical to brute force and across threads: %s\n", same ? "yes" : "NO");
  return same ? 0 : 1;
}

}  // namespace

void AddKeypointsBench(CLI::App& bench, int& exit_code) {
  auto* cmd = bench.add_subcommand("keypoints",
                                   "FPS keypoints on a 1M-vertex mesh vs a brute-force O(N*K^2) reference");
  struct Args {
    int k = 8, rings = 708, threads = DefaultThreadCount(), repeats = 5;
  };
  auto args = std::make_shared<Args>();
  cmd->add_option("-k,--keypoints", args->k, "FPS keypoints K")->check(CLI::PositiveNumber);
  cmd->add_option("--rings", args->rings, "UV sphere rings (segments = 2 * rings; 708 gives 1.0M vertices)")
      ->check(CLI::Range(3, 100000));
  cmd->add_option("-j,--threads", args->threads, "threads for the all-threads figure")->check(CLI::PositiveNumber);
  cmd->add_option("--repeats", args->repeats, "timed repetitions (the median is reported)")->check(CLI::PositiveNumber);
  cmd->callback([args, &exit_code] { exit_code = BenchKeypoints(args->k, args->rings, args->threads, args->repeats); });
}

}  // namespace gtforge
