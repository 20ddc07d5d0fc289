// FPS keypoints as PVNet computes them (DESIGN.md §4.1; clean-pvnet lib/csrc/fps, the
// `init_center` variant), area-weighted surface samples, and the 3D bounding-box corners.
//
// FarthestPointSampling, step by step (float32 arithmetic, as PVNet):
//   c = (max + min) / 2 over the input points (PVNet's per-axis bbox centre);
//   d[i] = |p_i - c|^2 (the centre acts as an already chosen point, so it never leaves the set);
//   repeat K times: pick the unchosen i with the largest d[i] (ties: the lowest index), then
//   d[j] = min(d[j], |p_j - p_i|^2) for every unchosen j.
// The one deviation from PVNet is degenerate input: when every unchosen point has d = 0 (K
// exceeds the distinct points), PVNet returns index 0 again; gtforge returns the lowest unchosen
// index. O(N*K), parallel over fixed point chunks; the result is independent of the thread count.
#pragma once

#include <Eigen/Core>
#include <array>
#include <cstdint>
#include <string>
#include <vector>

#include "libdata/keypoints.h"
#include "libdata/mesh.h"

namespace gtforge {

// Indices of `k` FPS keypoints of `points` (init-centre variant, see above). Throws
// std::invalid_argument if k < 1 or k > points.size().
std::vector<int> FarthestPointSampling(const std::vector<Eigen::Vector3f>& points, int k, int threads = 1);

// `n` points on the surface of `mesh`, uniform by area: triangle by area-proportional draw,
// then uniform barycentric coordinates; deterministic from `seed` (libdata/random.h).
std::vector<Eigen::Vector3f> SampleSurface(const TriangleMesh& mesh, int n, uint64_t seed);

// The 8 corners of the box [min, max] in clean-pvnet's get_model_corners order: corner
// i = 4*bx + 2*by + bz takes max on an axis whose bit is set, min otherwise, i.e.
// (x0,y0,z0) (x0,y0,z1) (x0,y1,z0) (x0,y1,z1) (x1,y0,z0) (x1,y0,z1) (x1,y1,z0) (x1,y1,z1).
std::array<Eigen::Vector3f, 8> BoxCorners(const Eigen::Vector3f& min, const Eigen::Vector3f& max);

struct KeypointOptions {
  int k = 8;                                  // FPS keypoints (the centre comes on top)
  KeypointSource source = KeypointSource::kAuto;
  int surface_samples = 10000;                // N for kSurface (and kAuto on a coarse mesh)
  int coarse_vertex_count = 1000;             // kAuto samples the surface below this many vertices
  uint64_t seed = 0;                          // surface sampling stream
  int threads = 1;
};

// FPS keypoints, centre and corners of `mesh` (the centre and corners always from its vertices,
// as clean-pvnet's custom_to_coco does; the FPS start centre from the points FPS runs on).
ModelKeypoints ComputeKeypoints(const TriangleMesh& mesh, const KeypointOptions& options);

}  // namespace gtforge
