#include "libdata/keypoint_targets.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

#include "libdata/random.h"

namespace gtforge {

std::vector<Eigen::Vector2f> MaskPixels(const Image8& mask) {
  std::vector<Eigen::Vector2f> pixels;
  for (int y = 0; y < mask.height; ++y)
    for (int x = 0; x < mask.width; ++x)
      if (mask.at(x, y)) pixels.emplace_back(static_cast<float>(x), static_cast<float>(y));
  return pixels;
}

std::vector<Eigen::Vector2d> ProjectPoints(const Eigen::Matrix3d& K, const Rigid3& cam_from_model,
                                           const std::vector<Eigen::Vector3d>& model_points) {
  std::vector<Eigen::Vector2d> out;
  out.reserve(model_points.size());
  for (size_t i = 0; i < model_points.size(); ++i) {
    const Eigen::Vector3d p = K * (cam_from_model * model_points[i]);
    if (!(p.z() > 0))
      throw std::invalid_argument("keypoint " + std::to_string(i) + " is not in front of the camera (z <= 0)");
    out.emplace_back(p.x() / p.z(), p.y() / p.z());
  }
  return out;
}

KeypointMaps KeypointMapsFromDense(const float* data, int height, int width, int channels, int keypoints,
                                   bool distances) {
  const int per = (distances ? 1 : 2) * keypoints;
  if (keypoints < 1 || channels != 1 + per)
    throw std::invalid_argument("dense maps: " + std::to_string(channels) + " channels, expected 1 + " +
                                (distances ? "N" : "2N") + " = " + std::to_string(1 + per) + " for " +
                                std::to_string(keypoints) + " keypoints");
  KeypointMaps m;
  m.keypoints = keypoints;
  std::vector<float>& values = distances ? m.distances : m.vectors;
  for (int y = 0; y < height; ++y)
    for (int x = 0; x < width; ++x) {
      const float* px = data + (static_cast<size_t>(y) * width + x) * channels;
      if (!(px[0] > 0.5f)) continue;
      m.pixels.emplace_back(static_cast<float>(x), static_cast<float>(y));
      values.insert(values.end(), px + 1, px + 1 + per);
    }
  return m;
}

KeypointMaps KeypointMapsFor(const std::vector<Eigen::Vector2f>& pixels,
                             const std::vector<Eigen::Vector2d>& keypoints_2d, bool distances, bool vectors) {
  KeypointMaps m;
  m.keypoints = static_cast<int>(keypoints_2d.size());
  m.pixels = pixels;
  const size_t n = pixels.size() * keypoints_2d.size();
  if (distances) m.distances.resize(n);
  if (vectors) m.vectors.resize(2 * n);
  for (size_t p = 0; p < pixels.size(); ++p)
    for (size_t k = 0; k < keypoints_2d.size(); ++k) {
      const Eigen::Vector2d d = keypoints_2d[k] - pixels[p].cast<double>();
      const double len = d.norm();
      const size_t i = p * keypoints_2d.size() + k;
      if (distances) m.distances[i] = static_cast<float>(len);
      if (vectors) {
        m.vectors[2 * i] = len > 0 ? static_cast<float>(d.x() / len) : 0.f;
        m.vectors[2 * i + 1] = len > 0 ? static_cast<float>(d.y() / len) : 0.f;
      }
    }
  return m;
}

KeypointTargets ComputeKeypointTargets(const Eigen::Matrix3d& K, const Rigid3& cam_from_model,
                                       const std::vector<Eigen::Vector3d>& model_keypoints, const Image8& mask,
                                       bool distances, bool vectors) {
  KeypointTargets t;
  t.keypoints_2d = ProjectPoints(K, cam_from_model, model_keypoints);
  for (const Eigen::Vector3d& x : model_keypoints) t.keypoint_depths.push_back((cam_from_model * x).z());
  const std::vector<Eigen::Vector2f> pixels = MaskPixels(mask);
  t.maps = KeypointMapsFor(pixels, t.keypoints_2d, distances, vectors);
  if (!pixels.empty()) {
    Eigen::Vector2f lo = pixels[0], hi = pixels[0];
    for (const Eigen::Vector2f& p : pixels) {
      lo = lo.cwiseMin(p);
      hi = hi.cwiseMax(p);
    }
    t.distance_scale = (hi - lo + Eigen::Vector2f::Ones()).cast<double>().norm();
  }
  return t;
}

CropFrame CropKeypointFrame(const Eigen::Matrix3d& K, const Image8& mask, int x0, int y0, int width, int height) {
  if (width <= 0 || height <= 0) throw std::invalid_argument("crop: width and height must be > 0");
  CropFrame c;
  c.K = K;
  c.K(0, 2) -= x0 * K(2, 2);
  c.K(1, 2) -= y0 * K(2, 2);
  c.mask = Image8(width, height, 1, 0);
  for (int y = 0; y < height; ++y)
    for (int x = 0; x < width; ++x) {
      const int sx = x + x0, sy = y + y0;
      if (sx >= 0 && sy >= 0 && sx < mask.width && sy < mask.height) c.mask.at(x, y) = mask.at(sx, sy, 0);
    }
  return c;
}

void AddMapNoise(KeypointMaps& maps, const std::vector<Eigen::Vector2d>& keypoints_2d, const MapNoise& noise) {
  if (!(noise.sigma_px >= 0) || !(noise.outlier_fraction >= 0 && noise.outlier_fraction <= 1))
    throw std::invalid_argument("map noise: sigma_px must be >= 0 and outlier_fraction in [0, 1]");
  if (static_cast<int>(keypoints_2d.size()) != maps.keypoints)
    throw std::invalid_argument("map noise: the maps have " + std::to_string(maps.keypoints) + " keypoints, " +
                                "not " + std::to_string(keypoints_2d.size()));
  const int n = maps.keypoints;
  std::vector<float> max_distance(n, 0.f);
  for (int p = 0; p < maps.pixel_count(); ++p)
    for (int k = 0; k < n; ++k)
      max_distance[k] = std::max(max_distance[k], static_cast<float>((keypoints_2d[k] - maps.pixels[p].cast<double>()).norm()));
  Random rng(noise.seed);
  for (int p = 0; p < maps.pixel_count(); ++p)
    for (int k = 0; k < n; ++k) {
      const size_t i = static_cast<size_t>(p) * n + k;
      const bool outlier = rng.Uniform() < noise.outlier_fraction;
      const double nd = noise.sigma_px * rng.Normal();
      const Eigen::Vector2d shifted(keypoints_2d[k].x() + noise.sigma_px * rng.Normal(),
                                    keypoints_2d[k].y() + noise.sigma_px * rng.Normal());
      const double angle = rng.Uniform(0, 2 * M_PI), length = rng.Uniform(0, 2 * max_distance[k]);
      const Eigen::Vector2d d = shifted - maps.pixels[p].cast<double>();
      const double len = d.norm(), true_len = (keypoints_2d[k] - maps.pixels[p].cast<double>()).norm();
      if (!maps.distances.empty()) maps.distances[i] = static_cast<float>(outlier ? length : std::max(0.0, true_len + nd));
      if (!maps.vectors.empty()) {
        const Eigen::Vector2d v = outlier ? Eigen::Vector2d(std::cos(angle), std::sin(angle))
                                          : len > 0 ? Eigen::Vector2d(d / len) : Eigen::Vector2d::Zero();
        maps.vectors[2 * i] = static_cast<float>(v.x());
        maps.vectors[2 * i + 1] = static_cast<float>(v.y());
      }
    }
}

}  // namespace gtforge
