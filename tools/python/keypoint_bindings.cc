// The keypoint part of the Python module (issue 17): targets of one instance and the two voting
// decoders on a network's dense maps. Called from gtforge_module.cc's PYBIND11_MODULE.
#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>

#include <cstring>
#include <string>
#include <vector>

#include "libdata/keypoint_targets.h"
#include "libdata/keypoint_voting.h"

namespace py = pybind11;

namespace gtforge {

namespace {

using FloatArray = py::array_t<float, py::array::c_style | py::array::forcecast>;
using DoubleArray = py::array_t<double, py::array::c_style | py::array::forcecast>;

template <typename T>
py::array_t<T> Array(const std::vector<T>& v, std::vector<py::ssize_t> shape) {
  py::array_t<T> a(shape);
  std::memcpy(a.mutable_data(), v.data(), v.size() * sizeof(T));
  return a;
}

Eigen::Matrix3d Matrix3(const DoubleArray& a, const char* what) {
  if (a.ndim() != 2 || a.shape(0) != 3 || a.shape(1) != 3) throw std::invalid_argument(std::string(what) + ": expected shape (3, 3)");
  Eigen::Matrix3d m;
  for (int i = 0; i < 9; ++i) m(i / 3, i % 3) = a.data()[i];
  return m;
}

py::dict Targets(const DoubleArray& K, const DoubleArray& R, const DoubleArray& t, const DoubleArray& keypoints,
                 py::array_t<uint8_t, py::array::c_style | py::array::forcecast> mask) {
  if (t.size() != 3) throw std::invalid_argument("t: expected 3 values (metres)");
  if (keypoints.ndim() != 2 || keypoints.shape(1) != 3) throw std::invalid_argument("keypoints: expected shape (N, 3)");
  if (mask.ndim() != 2) throw std::invalid_argument("mask: expected shape (H, W)");
  const Rigid3 pose(Matrix3(R, "R"), Eigen::Vector3d(t.data()[0], t.data()[1], t.data()[2]));
  std::vector<Eigen::Vector3d> kp;
  for (py::ssize_t i = 0; i < keypoints.shape(0); ++i)
    kp.emplace_back(keypoints.data()[3 * i], keypoints.data()[3 * i + 1], keypoints.data()[3 * i + 2]);
  Image8 m(static_cast<int>(mask.shape(1)), static_cast<int>(mask.shape(0)));
  std::memcpy(m.data.data(), mask.data(), m.data.size());
  const KeypointTargets tg = ComputeKeypointTargets(Matrix3(K, "K"), pose, kp, m);
  const py::ssize_t n = static_cast<py::ssize_t>(kp.size()), p = tg.maps.pixel_count();
  std::vector<double> k2;
  for (const Eigen::Vector2d& q : tg.keypoints_2d) k2.push_back(q.x()), k2.push_back(q.y());
  std::vector<float> px;
  for (const Eigen::Vector2f& q : tg.maps.pixels) px.push_back(q.x()), px.push_back(q.y());
  py::dict d;
  d["keypoints_2d"] = Array(k2, {n, 2});
  d["pixels"] = Array(px, {p, 2});
  d["distances"] = Array(tg.maps.distances, {p, n});
  d["vectors"] = Array(tg.maps.vectors, {p, n, 2});
  d["distance_scale"] = tg.distance_scale;
  return d;
}

py::dict Vote(const FloatArray& maps, const std::string& decoder, uint64_t seed, int pairs, int score_pixels) {
  if (decoder != "distance" && decoder != "vector") throw std::invalid_argument("decoder: 'distance' or 'vector'");
  if (maps.ndim() != 3) throw std::invalid_argument("maps: expected shape (H, W, 1 + N) or (H, W, 1 + 2N)");
  const bool distances = decoder == "distance";
  const int c = static_cast<int>(maps.shape(2)), n = distances ? c - 1 : (c - 1) / 2;
  const KeypointMaps m = KeypointMapsFromDense(maps.data(), static_cast<int>(maps.shape(0)),
                                               static_cast<int>(maps.shape(1)), c, n, distances);
  VotingOptions o;
  o.seed = seed;
  o.pairs = pairs;
  o.score_pixels = score_pixels;
  const std::vector<VotedKeypoint> kp = distances ? VoteKeypointsByDistance(m, o) : VoteKeypointsByVector(m, o);
  std::vector<double> pts, cov, conf;
  std::vector<int32_t> inliers;
  for (const VotedKeypoint& k : kp) {
    pts.push_back(k.point.x()), pts.push_back(k.point.y());
    for (int i = 0; i < 4; ++i) cov.push_back(k.covariance(i / 2, i % 2));
    conf.push_back(k.confidence);
    inliers.push_back(k.inliers);
  }
  const py::ssize_t nk = static_cast<py::ssize_t>(kp.size());
  py::dict d;
  d["points"] = Array(pts, {nk, 2});
  d["covariances"] = Array(cov, {nk, 2, 2});
  d["confidence"] = Array(conf, {nk});
  d["inliers"] = Array(inliers, {nk});
  return d;
}

}  // namespace

void AddKeypointBindings(py::module_& m) {
  m.def("keypoint_targets", &Targets, py::arg("K"), py::arg("R"), py::arg("t"), py::arg("keypoints"), py::arg("mask"),
        "Targets of one instance (libdata/keypoint_targets.h): keypoints_2d (N, 2) float64, and over the mask's "
        "pixels (row-major) pixels (P, 2) float32 (u, v), distances (P, N) px, vectors (P, N, 2) unit, "
        "distance_scale. t in metres, keypoints (N, 3) in the model frame (metres).");
  m.def("vote_keypoints", &Vote, py::arg("maps"), py::arg("decoder") = "distance", py::arg("seed") = 0,
        py::arg("pairs") = 256, py::arg("score_pixels") = 4096,
        "Distance (seed 002) or vector (PVNet) voting on dense maps (H, W, 1 + N) / (H, W, 1 + 2N) float32, "
        "channel 0 the mask (> 0.5): points (N, 2), covariances (N, 2, 2), confidence (N), inliers (N).");
}

}  // namespace gtforge
