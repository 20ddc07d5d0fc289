#include "render/sampling.h"

#include <numeric>

namespace gtforge {

Distribution1D::Distribution1D(std::vector<float> weights) : func_(std::move(weights)) {
  if (func_.empty()) func_.push_back(1.0f);
  const int n = size();
  double sum = 0;
  for (float& w : func_) {
    if (!(w > 0) || !std::isfinite(w)) w = 0;
    sum += w;
  }
  if (sum == 0) std::fill(func_.begin(), func_.end(), 1.0f), sum = n;
  integral_ = static_cast<float>(sum / n);
  cdf_.resize(n + 1);
  double acc = 0;
  cdf_[0] = 0;
  for (int i = 0; i < n; ++i) {
    acc += func_[i];
    cdf_[i + 1] = static_cast<float>(acc / sum);
  }
  cdf_[n] = 1;
}

float Distribution1D::Sample(float u, float* pdf, int* bin) const {
  const int n = size();
  // Last i with cdf_[i] <= u, among pieces of non-zero weight.
  int i = static_cast<int>(std::upper_bound(cdf_.begin(), cdf_.end(), u) - cdf_.begin()) - 1;
  i = std::clamp(i, 0, n - 1);
  while (i > 0 && func_[i] == 0) --i;
  const float width = cdf_[i + 1] - cdf_[i];
  const float du = width > 0 ? (u - cdf_[i]) / width : 0.5f;
  if (bin) *bin = i;
  if (pdf) *pdf = func_[i] / integral_;
  return std::min((i + std::clamp(du, 0.0f, 1.0f)) / n, kOneMinusEpsilon);
}

float Distribution1D::Pdf(float x) const {
  const int i = std::clamp(static_cast<int>(x * size()), 0, size() - 1);
  return func_[i] / integral_;
}

namespace {
std::vector<float> RowIntegrals(const std::vector<Distribution1D>& rows) {
  std::vector<float> v;
  for (const auto& r : rows) v.push_back(r.integral());
  return v;
}
std::vector<Distribution1D> MakeRows(const std::vector<float>& w, int width, int height) {
  std::vector<Distribution1D> rows;
  for (int y = 0; y < height; ++y)
    rows.emplace_back(std::vector<float>(w.begin() + static_cast<size_t>(y) * width,
                                         w.begin() + static_cast<size_t>(y + 1) * width));
  return rows;
}
}  // namespace

Distribution2D::Distribution2D(const std::vector<float>& weights, int width, int height)
    : rows_(MakeRows(weights, width, height)), marginal_(RowIntegrals(rows_)) {}

Eigen::Vector2f Distribution2D::Sample(float u1, float u2, float* pdf) const {
  float pdf_v = 0, pdf_u = 0;
  int row = 0;
  const float v = marginal_.Sample(u2, &pdf_v, &row);
  const float u = rows_[row].Sample(u1, &pdf_u, nullptr);
  *pdf = pdf_u * pdf_v;
  return {u, v};
}

float Distribution2D::Pdf(const Eigen::Vector2f& uv) const {
  const int row = std::clamp(static_cast<int>(uv.y() * rows_.size()), 0, static_cast<int>(rows_.size()) - 1);
  return marginal_.Pdf(uv.y()) * rows_[row].Pdf(uv.x());
}

}  // namespace gtforge
