#include "annotate/keypoints.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "libdata/parallel.h"
#include "libdata/random.h"

namespace gtforge {

namespace {

constexpr int kChunk = 1 << 15;  // fixed chunking: the result never depends on the thread count

// PVNet's squared distance: float differences, x*x + y*y + z*z in that order.
inline float SquaredDistance(const Eigen::Vector3f& a, const Eigen::Vector3f& b) {
  const float x = a.x() - b.x(), y = a.y() - b.y(), z = a.z() - b.z();
  return x * x + y * y + z * z;
}

struct Best {
  float d = -1.f;
  int index = -1;
};

}  // namespace

std::vector<int> FarthestPointSampling(const std::vector<Eigen::Vector3f>& points, int k, int threads) {
  const int n = static_cast<int>(points.size());
  if (k < 1 || k > n)
    throw std::invalid_argument("farthest point sampling: need 1 <= K <= point count, got K = " +
                                std::to_string(k) + " for " + std::to_string(n) + " point(s)");
  Eigen::Vector3f lo = points[0], hi = points[0];
  for (const auto& p : points) lo = lo.cwiseMin(p), hi = hi.cwiseMax(p);
  const Eigen::Vector3f centre = (hi + lo) / 2.f;

  // min_d[i]: squared distance to the nearest chosen point (the centre included); -1 once chosen.
  std::vector<float> min_d(n);
  const int chunks = (n + kChunk - 1) / kChunk;
  std::vector<Best> best(chunks);
  // Updates min_d against `from` (nullptr: initialise against the centre) and finds each chunk's
  // largest remaining min_d; strict '>' in index order keeps the lowest index on ties.
  auto pass = [&](const Eigen::Vector3f* from) {
    ParallelFor(chunks, threads, [&](int c) {
      const int begin = c * kChunk, end = std::min(n, (c + 1) * kChunk);
      float* d = min_d.data();
      if (from == nullptr) {
        for (int i = begin; i < end; ++i) d[i] = SquaredDistance(points[i], centre);
      } else {
        // Chosen points hold -1, which min() keeps: no branch, so the loop vectorises.
        const Eigen::Vector3f q = *from;
        for (int i = begin; i < end; ++i) d[i] = std::min(d[i], SquaredDistance(points[i], q));
      }
      float top = -1.f;
      for (int i = begin; i < end; ++i) top = d[i] > top ? d[i] : top;
      Best b;
      for (int i = begin; i < end && b.index < 0; ++i)
        if (d[i] == top && top >= 0.f) b = {top, i};  // the lowest index holding the maximum
      best[c] = b;
    });
    Best all;
    for (const Best& b : best)
      if (b.d > all.d) all = b;
    return all.index;
  };

  std::vector<int> chosen;
  chosen.reserve(k);
  int next = pass(nullptr);
  for (int i = 0; i < k; ++i) {
    chosen.push_back(next);
    min_d[next] = -1.f;
    if (i + 1 < k) next = pass(&points[next]);
  }
  return chosen;
}

std::vector<Eigen::Vector3f> SampleSurface(const TriangleMesh& mesh, int n, uint64_t seed) {
  if (n < 1) throw std::invalid_argument("surface sampling: need at least 1 sample, got " + std::to_string(n));
  std::vector<double> cumulative(mesh.faces.size());
  double total = 0;
  for (size_t f = 0; f < mesh.faces.size(); ++f) {
    const Eigen::Vector3d a = mesh.vertices[mesh.faces[f][0]].cast<double>();
    const Eigen::Vector3d b = mesh.vertices[mesh.faces[f][1]].cast<double>();
    const Eigen::Vector3d c = mesh.vertices[mesh.faces[f][2]].cast<double>();
    total += 0.5 * (b - a).cross(c - a).norm();
    cumulative[f] = total;
  }
  if (!(total > 0)) throw std::invalid_argument(mesh.name + ": surface sampling needs a mesh with non-zero area");
  Random rng = Random::For({seed, 0x6b6579706f696e74ull});  // "keypoint" stream
  std::vector<Eigen::Vector3f> out;
  out.reserve(n);
  for (int s = 0; s < n; ++s) {
    const double r = rng.Uniform() * total;
    size_t f = std::upper_bound(cumulative.begin(), cumulative.end(), r) - cumulative.begin();
    f = std::min(f, cumulative.size() - 1);
    const double su = std::sqrt(rng.Uniform()), v = rng.Uniform();
    const Eigen::Vector3d a = mesh.vertices[mesh.faces[f][0]].cast<double>();
    const Eigen::Vector3d b = mesh.vertices[mesh.faces[f][1]].cast<double>();
    const Eigen::Vector3d c = mesh.vertices[mesh.faces[f][2]].cast<double>();
    out.push_back(((1 - su) * a + su * (1 - v) * b + su * v * c).cast<float>());
  }
  return out;
}

std::array<Eigen::Vector3f, 8> BoxCorners(const Eigen::Vector3f& min, const Eigen::Vector3f& max) {
  std::array<Eigen::Vector3f, 8> corners;
  for (int i = 0; i < 8; ++i)
    corners[i] = Eigen::Vector3f((i & 4) ? max.x() : min.x(), (i & 2) ? max.y() : min.y(), (i & 1) ? max.z() : min.z());
  return corners;
}

ModelKeypoints ComputeKeypoints(const TriangleMesh& mesh, const KeypointOptions& o) {
  if (mesh.vertices.empty()) throw std::invalid_argument(mesh.name + ": no vertices for keypoints");
  ModelKeypoints out;
  out.source = o.source;
  if (o.source == KeypointSource::kAuto)
    out.source = static_cast<int>(mesh.vertices.size()) < o.coarse_vertex_count ? KeypointSource::kSurface
                                                                                 : KeypointSource::kVertices;
  const std::vector<Eigen::Vector3f> samples =
      out.source == KeypointSource::kSurface ? SampleSurface(mesh, o.surface_samples, o.seed) : std::vector<Eigen::Vector3f>();
  const std::vector<Eigen::Vector3f>& points = out.source == KeypointSource::kSurface ? samples : mesh.vertices;
  out.point_count = static_cast<int>(points.size());
  if (out.source == KeypointSource::kSurface) out.surface_samples = o.surface_samples, out.seed = o.seed;
  out.fps_indices = FarthestPointSampling(points, o.k, o.threads);
  for (int i : out.fps_indices) out.fps.push_back(points[i]);
  const Eigen::Vector3f lo = mesh.Min(), hi = mesh.Max();
  out.centre = (hi + lo) / 2.f;
  out.corners = BoxCorners(lo, hi);
  return out;
}

}  // namespace gtforge
