#include "libdata/keypoint_voting.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

#include "libdata/keypoint_voting_internal.h"

namespace gtforge {

void VotingOptions::Check() const {
  auto bad = [](const std::string& what) { throw std::invalid_argument("voting options: " + what); };
  if (pairs < 1) bad("pairs must be >= 1");
  if (score_pixels < 0) bad("score_pixels must be >= 0");
  if (!(tolerance > 0)) bad("tolerance must be > 0");
  if (!(neighbourhood >= 0)) bad("neighbourhood must be >= 0");
  if (!(window_px >= 0)) bad("window_px must be >= 0");
  if (candidates < 1) bad("candidates must be >= 1");
  if (!(inlier_cos > -1 && inlier_cos < 1)) bad("inlier_cos must be in (-1, 1)");
  if (max_rounds < 1) bad("max_rounds must be >= 1");
  if (!(confidence > 0 && confidence < 1)) bad("confidence must be in (0, 1)");
}

void CheckKeypointMaps(const KeypointMaps& maps, bool distances, bool vectors) {
  if (maps.keypoints < 1) throw std::invalid_argument("keypoint maps: no keypoints");
  if (maps.pixel_count() < 2)
    throw std::invalid_argument("keypoint maps: the mask has " + std::to_string(maps.pixel_count()) +
                                " pixels (at least 2 are needed)");
  const size_t n = maps.pixels.size() * maps.keypoints;
  auto check = [&](const std::vector<float>& v, size_t per, const char* what) {
    if (v.size() != n * per)
      throw std::invalid_argument(std::string("keypoint maps: ") + what + " holds " + std::to_string(v.size()) +
                                  " values, expected " + std::to_string(n * per));
    for (size_t i = 0; i < v.size(); ++i)
      if (!std::isfinite(v[i])) {
        const size_t p = i / per / maps.keypoints, k = i / per % maps.keypoints;
        throw std::invalid_argument(std::string("keypoint maps: ") + what + " of pixel (" +
                                    std::to_string(static_cast<int>(maps.pixels[p].x())) + ", " +
                                    std::to_string(static_cast<int>(maps.pixels[p].y())) + "), keypoint " +
                                    std::to_string(k) + " is not finite");
      }
  };
  if (distances) check(maps.distances, 1, "distances");
  if (vectors) check(maps.vectors, 2, "vectors");
}

namespace voting_internal {

PixelBox BoxOf(const std::vector<Eigen::Vector2f>& pixels) {
  PixelBox b{pixels[0], pixels[0]};
  for (const Eigen::Vector2f& p : pixels) {
    b.lo = b.lo.cwiseMin(p);
    b.hi = b.hi.cwiseMax(p);
  }
  return b;
}

std::vector<int> ScoringPixels(int pixel_count, const VotingOptions& options) {
  const int score_pixels = options.score_pixels;
  Random rng = Random::For({options.seed, 0x5C0E, 0});  // three keys: apart from the keypoints' {seed, k}
  std::vector<int> idx;
  if (score_pixels == 0 || pixel_count <= score_pixels) {
    idx.resize(pixel_count);
    for (int i = 0; i < pixel_count; ++i) idx[i] = i;
    return idx;
  }
  std::vector<char> chosen(pixel_count, 0);
  for (uint32_t i : RandomSubset(pixel_count, score_pixels, rng)) chosen[i] = 1;
  for (int i = 0; i < pixel_count; ++i)
    if (chosen[i]) idx.push_back(i);
  return idx;
}

void DrawPair(const std::vector<Eigen::Vector2f>& pixels, float min_px, Random& rng, int& a, int& b) {
  const uint64_t n = pixels.size();
  for (int attempt = 0; attempt < 4; ++attempt) {
    a = static_cast<int>(rng.Below(n));
    b = static_cast<int>(rng.Below(n - 1));
    if (b >= a) ++b;
    if ((pixels[a] - pixels[b]).squaredNorm() >= min_px * min_px) return;
  }
}

void WeightedSpread(const std::vector<Eigen::Vector2d>& points, const std::vector<double>& w,
                    Eigen::Vector2d& mean, Eigen::Matrix2d& covariance) {
  double sum = 0;
  mean.setZero();
  for (size_t i = 0; i < points.size(); ++i) {
    mean += w[i] * points[i];
    sum += w[i];
  }
  covariance.setZero();
  if (!(sum > 0)) return;
  mean /= sum;
  for (size_t i = 0; i < points.size(); ++i) {
    const Eigen::Vector2d d = points[i] - mean;
    covariance += w[i] * d * d.transpose();
  }
  covariance /= sum;
}

}  // namespace voting_internal
}  // namespace gtforge
