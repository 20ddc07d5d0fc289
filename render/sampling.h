// Internal to render/: Monte Carlo building blocks of the path tracer (after pbrt-v4's
// util/sampling.h): uniform floats from the portable Random stream, an orthonormal frame,
// cosine-weighted hemisphere sampling, the power heuristic and piecewise-constant 1D/2D
// distributions for importance sampling an environment map.
#pragma once

#include <Eigen/Core>
#include <algorithm>
#include <cmath>
#include <vector>

#include "libdata/random.h"

namespace gtforge {

constexpr float kPi = 3.14159265358979323846f;
constexpr float kOneMinusEpsilon = 0x1.fffffep-1f;

// A float in [0, 1) (the double draw rounded down below 1).
inline float Uniform01(Random& rng) { return std::min(static_cast<float>(rng.Uniform()), kOneMinusEpsilon); }

// Orthonormal frame around unit n (Duff et al. 2017, "Building an orthonormal basis, revisited").
struct Frame {
  Eigen::Vector3f t, b, n;
  explicit Frame(const Eigen::Vector3f& normal) : n(normal) {
    const float sign = std::copysign(1.0f, n.z());
    const float a = -1.0f / (sign + n.z()), bb = n.x() * n.y() * a;
    t = Eigen::Vector3f(1 + sign * n.x() * n.x() * a, sign * bb, -sign * n.x());
    b = Eigen::Vector3f(bb, sign + n.y() * n.y() * a, -n.y());
  }
  Eigen::Vector3f ToLocal(const Eigen::Vector3f& v) const { return {v.dot(t), v.dot(b), v.dot(n)}; }
  Eigen::Vector3f FromLocal(const Eigen::Vector3f& v) const { return v.x() * t + v.y() * b + v.z() * n; }
};

// Uniform point on the unit disk (Shirley-Chiu concentric mapping of [0, 1)^2).
inline Eigen::Vector2f SampleConcentricDisk(float u1, float u2) {
  const float a = 2 * u1 - 1, b = 2 * u2 - 1;
  float r = 0, phi = 0;
  if (a != 0 || b != 0) {
    if (std::abs(a) > std::abs(b)) {
      r = a;
      phi = kPi / 4 * (b / a);
    } else {
      r = b;
      phi = kPi / 2 - kPi / 4 * (a / b);
    }
  }
  return {r * std::cos(phi), r * std::sin(phi)};
}

// Cosine-weighted direction on the +z hemisphere (Malley: concentric disk lifted), pdf cos/pi.
inline Eigen::Vector3f SampleCosineHemisphere(float u1, float u2) {
  const Eigen::Vector2f p = SampleConcentricDisk(u1, u2);
  const float x = p.x(), y = p.y();
  return {x, y, std::sqrt(std::max(0.0f, 1 - x * x - y * y))};
}

// MIS weight of a sample from the strategy with density pdf_a against pdf_b (beta = 2).
inline float PowerHeuristic(float pdf_a, float pdf_b) {
  const float a = pdf_a * pdf_a, b = pdf_b * pdf_b;
  return a + b > 0 ? a / (a + b) : 0.0f;
}

inline float Luminance(const Eigen::Vector3f& c) { return 0.2126f * c[0] + 0.7152f * c[1] + 0.0722f * c[2]; }

// Piecewise-constant density on [0, 1) proportional to non-negative `weights` (all zero: uniform).
class Distribution1D {
 public:
  explicit Distribution1D(std::vector<float> weights);
  // A continuous sample in [0, 1); *pdf its density, *bin the piece it fell in.
  float Sample(float u, float* pdf, int* bin) const;
  float Pdf(float x) const;  // density at x in [0, 1)
  float integral() const { return integral_; }
  int size() const { return static_cast<int>(func_.size()); }

 private:
  std::vector<float> func_, cdf_;
  float integral_ = 0;
};

// Piecewise-constant density on [0, 1)^2 over a width x height grid (rows = v, columns = u):
// v from the marginal of the row sums, then u from that row.
class Distribution2D {
 public:
  Distribution2D(const std::vector<float>& weights, int width, int height);
  Eigen::Vector2f Sample(float u1, float u2, float* pdf) const;
  float Pdf(const Eigen::Vector2f& uv) const;

 private:
  std::vector<Distribution1D> rows_;
  Distribution1D marginal_;
};

}  // namespace gtforge
