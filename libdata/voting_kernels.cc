// The voting decoders' hot loops over mask pixels (libdata/keypoint_voting_internal.h).
//
// Each is compiled twice on x86-64, for AVX2 and for the baseline ISA, and picked at run time
// (target_clones). Both clones compute the same IEEE operations in the same order (no FMA: the
// clone targets AVX2 only, and ISO C++ mode keeps -ffp-contract off; sums go to kLanes fixed
// partial sums), so the results do not depend on the machine. This file is compiled with
// -fno-math-errno so that the square roots vectorise.
#include <algorithm>
#include <cmath>
#include <cstring>

#include "libdata/keypoint_voting_internal.h"

#if defined(__x86_64__) && defined(__GNUC__) && !defined(__SANITIZE_ADDRESS__)
#define GTFORGE_SIMD_CLONES __attribute__((target_clones("avx2", "default")))
#else
#define GTFORGE_SIMD_CLONES
#endif

namespace gtforge::voting_internal {

DistanceBand::DistanceBand(size_t reserve) {
  for (std::vector<float>* a : {&u, &v, &d, &lo2, &hi2}) a->reserve(reserve);
}

void DistanceBand::Add(const Eigen::Vector2f& p, float dist, float tolerance) {
  const float l = tolerance * std::max(dist, 1.f);
  u.push_back(p.x()), v.push_back(p.y()), d.push_back(dist);
  lo2.push_back(dist > l ? (dist - l) * (dist - l) : -1.f);
  hi2.push_back((dist + l) * (dist + l));
}

GTFORGE_SIMD_CLONES int CountInBand(const DistanceBand& b, float hx, float hy) {
  const float *u = b.u.data(), *v = b.v.data(), *lo2 = b.lo2.data(), *hi2 = b.hi2.data();
  const int n = b.size();
  int count = 0;
  for (int i = 0; i < n; ++i) {
    const float dx = hx - u[i], dy = hy - v[i], r2 = dx * dx + dy * dy;
    count += (r2 > lo2[i]) & (r2 < hi2[i]);
  }
  return count;
}

// GCC/clang vector extensions (8 floats; the baseline clone lowers them to SSE pairs): the
// auto-vectoriser does not take this loop's reductions.
typedef float V8f __attribute__((vector_size(32)));
typedef int V8i __attribute__((vector_size(32)));
#pragma GCC diagnostic ignored "-Wpsabi"  // V8f passes only between inlined helpers of one clone

namespace {
inline V8f Load8(const float* p) {
  V8f x;
  std::memcpy(&x, p, sizeof x);
  return x;
}
}  // namespace

GTFORGE_SIMD_CLONES void BandNormalEquations(const DistanceBand& b, float hx, float hy, double sums[5]) {
  const float *u = b.u.data(), *v = b.v.data(), *d = b.d.data(), *lo2 = b.lo2.data(), *hi2 = b.hi2.data();
  const int n = b.size();
  V8f acc[5] = {};
  const V8f zero = {}, one = zero + 1.f, eps = zero + 1e-6f, tiny = zero + 1e-12f;
  auto block = [&](const float* pu, const float* pv, const float* pd, const float* plo, const float* phi) {
    const V8f dx = hx - Load8(pu), dy = hy - Load8(pv), r2 = dx * dx + dy * dy;
    const V8i in = (r2 > Load8(plo)) & (r2 < Load8(phi)) & (r2 > tiny);  // w: 1 for an agreeing pixel, else 0
    V8f r;
    for (int j = 0; j < 8; ++j) r[j] = std::sqrt(r2[j]);
    const V8f w = in ? one : zero, inv = w / (r > eps ? r : eps);
    const V8f jx = dx * inv, jy = dy * inv, res = w * (r - Load8(pd));
    acc[0] += jx * jx, acc[1] += jx * jy, acc[2] += jy * jy, acc[3] += jx * res, acc[4] += jy * res;
  };
  int i = 0;
  for (; i + 8 <= n; i += 8) block(u + i, v + i, d + i, lo2 + i, hi2 + i);
  if (i < n) {  // the tail, padded with pixels that never agree
    float tail[5][8];
    for (int j = 0; j < 8; ++j) {
      const bool real = i + j < n;
      tail[0][j] = real ? u[i + j] : hx, tail[1][j] = real ? v[i + j] : hy, tail[2][j] = real ? d[i + j] : 0;
      tail[3][j] = real ? lo2[i + j] : 1.f, tail[4][j] = real ? hi2[i + j] : 0.f;
    }
    block(tail[0], tail[1], tail[2], tail[3], tail[4]);
  }
  for (int s = 0; s < 5; ++s) {
    sums[s] = 0;
    for (int lane = 0; lane < 8; ++lane) sums[s] += acc[s][lane];
  }
}

VectorPixels::VectorPixels(size_t reserve) {
  for (std::vector<float>* a : {&u, &v, &vx, &vy}) a->reserve(reserve);
}

GTFORGE_SIMD_CLONES int CountWithin(const double* x, const double* y, int n, double hx, double hy, double r2) {
  int count = 0;
  for (int i = 0; i < n; ++i) {
    const double dx = x[i] - hx, dy = y[i] - hy;
    count += dx * dx + dy * dy <= r2;
  }
  return count;
}

void VectorPixels::Add(const Eigen::Vector2f& p, float dx, float dy) {
  u.push_back(p.x()), v.push_back(p.y()), vx.push_back(dx), vy.push_back(dy);
}

// dot > cos * r without the square root: dot > 0 and dot^2 > cos^2 r^2 (cos >= 0), else
// dot >= 0 or dot^2 < cos^2 r^2.
GTFORGE_SIMD_CLONES int CountPointingAt(const VectorPixels& p, float hx, float hy, float cos_threshold) {
  const float *u = p.u.data(), *v = p.v.data(), *vx = p.vx.data(), *vy = p.vy.data();
  const int n = p.size();
  const float c2 = cos_threshold * cos_threshold;
  int count = 0;
  if (cos_threshold >= 0) {
    for (int i = 0; i < n; ++i) {
      const float dx = hx - u[i], dy = hy - v[i], dot = dx * vx[i] + dy * vy[i], r2 = dx * dx + dy * dy;
      count += (dot > 0) & (dot * dot > c2 * r2);
    }
  } else {
    for (int i = 0; i < n; ++i) {
      const float dx = hx - u[i], dy = hy - v[i], dot = dx * vx[i] + dy * vy[i], r2 = dx * dx + dy * dy;
      count += (dot >= 0) | (dot * dot < c2 * r2);
    }
  }
  return count;
}

GTFORGE_SIMD_CLONES int PointingLineSums(const VectorPixels& p, float hx, float hy, float cos_threshold,
                                          double sums[5]) {
  const float *u = p.u.data(), *v = p.v.data(), *vx = p.vx.data(), *vy = p.vy.data();
  const int n = p.size();
  const V8f zero = {}, one = zero + 1.f, c2 = zero + cos_threshold * cos_threshold;
  const bool positive = cos_threshold >= 0;
  V8f acc[5] = {};
  V8i count = {};
  // Sums about h (the offset n.(p - h) = -n.(h - p) stays small), so float sums keep their digits.
  auto block = [&](const float* pu, const float* pv, const float* pvx, const float* pvy, const V8i& real) {
    const V8f ex = Load8(pvx), ey = Load8(pvy), dx = hx - Load8(pu), dy = hy - Load8(pv);
    const V8f dot = dx * ex + dy * ey, r2 = dx * dx + dy * dy;
    const V8i in = real & (positive ? (dot > zero) & (dot * dot > c2 * r2) : (dot >= zero) | (dot * dot < c2 * r2));
    const V8f w = in ? one : zero, nx = -ey * w, ny = ex * w, off = -(nx * dx + ny * dy);
    acc[0] += nx * nx, acc[1] += nx * ny, acc[2] += ny * ny, acc[3] += nx * off, acc[4] += ny * off;
    count -= in;
  };
  const V8i none = {}, all = none - 1;
  int i = 0;
  for (; i + 8 <= n; i += 8) block(u + i, v + i, vx + i, vy + i, all);
  if (i < n) {
    float tail[4][8];
    V8i real = none;
    for (int j = 0; j < 8; ++j) {
      const bool r = i + j < n;
      tail[0][j] = r ? u[i + j] : 0, tail[1][j] = r ? v[i + j] : 0, tail[2][j] = r ? vx[i + j] : 0;
      tail[3][j] = r ? vy[i + j] : 0, real[j] = r ? -1 : 0;
    }
    block(tail[0], tail[1], tail[2], tail[3], real);
  }
  for (int s = 0; s < 5; ++s) {
    sums[s] = 0;
    for (int lane = 0; lane < 8; ++lane) sums[s] += acc[s][lane];
  }
  int total = 0;
  for (int lane = 0; lane < 8; ++lane) total += count[lane];
  return total;
}

}  // namespace gtforge::voting_internal
