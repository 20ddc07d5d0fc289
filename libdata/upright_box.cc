#include "libdata/upright_box.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>

namespace gtforge {

namespace {

double Cross(const Eigen::Vector2d& o, const Eigen::Vector2d& a, const Eigen::Vector2d& b) {
  return (a.x() - o.x()) * (b.y() - o.y()) - (a.y() - o.y()) * (b.x() - o.x());
}

}  // namespace

std::vector<Eigen::Vector2d> ConvexHull2(std::vector<Eigen::Vector2d> p) {
  std::sort(p.begin(), p.end(), [](const Eigen::Vector2d& a, const Eigen::Vector2d& b) {
    return a.x() < b.x() || (a.x() == b.x() && a.y() < b.y());
  });
  p.erase(std::unique(p.begin(), p.end()), p.end());
  if (p.size() < 3) return p;
  std::vector<Eigen::Vector2d> hull(2 * p.size());
  size_t k = 0;
  for (size_t i = 0; i < p.size(); ++i) {  // lower chain
    while (k >= 2 && Cross(hull[k - 2], hull[k - 1], p[i]) <= 0) --k;
    hull[k++] = p[i];
  }
  for (size_t i = p.size() - 1, lower = k + 1; i-- > 0;) {  // upper chain
    while (k >= lower && Cross(hull[k - 2], hull[k - 1], p[i]) <= 0) --k;
    hull[k++] = p[i];
  }
  hull.resize(k - 1);  // the last point repeats the first
  return hull;
}

Rectangle2 CanonicalRectangle(const Eigen::Vector2d& centre, const Eigen::Vector2d& size, double angle) {
  const double quarter = M_PI / 2;
  const double turns = std::floor((angle + M_PI / 4) / quarter);
  double yaw = angle - turns * quarter;
  Eigen::Vector2d s = size;
  bool swap = static_cast<long long>(turns) % 2 != 0;
  if (yaw >= M_PI / 4) {  // rounding at the range end
    yaw -= quarter;
    swap = !swap;
  } else if (yaw < -M_PI / 4) {
    yaw += quarter;
    swap = !swap;
  }
  if (swap) std::swap(s.x(), s.y());
  Rectangle2 r;
  r.centre = centre;
  r.size = s;
  r.yaw = yaw;
  return r;
}

Rectangle2 MinAreaRectangle(const std::vector<Eigen::Vector2d>& points) {
  if (points.empty()) throw std::invalid_argument("MinAreaRectangle: no points");
  const std::vector<Eigen::Vector2d> h = ConvexHull2(points);
  const size_t n = h.size();
  if (n == 1) return CanonicalRectangle(h[0], Eigen::Vector2d::Zero(), 0);
  if (n == 2) {
    const Eigen::Vector2d d = h[1] - h[0];
    return CanonicalRectangle((h[0] + h[1]) / 2, {d.norm(), 0}, std::atan2(d.y(), d.x()));
  }
  // Rotating calipers: for hull edge i (direction u, inward normal v), the hull points with the
  // largest and smallest projection on u and the largest on v move counter-clockwise with i.
  auto next = [n](size_t i) { return i + 1 == n ? 0 : i + 1; };
  size_t j = 0, l = 0, k = 0;  // max u, min u, max v
  double best_area = std::numeric_limits<double>::infinity();
  Rectangle2 best;
  for (size_t i = 0; i < n; ++i) {
    const Eigen::Vector2d u = (h[next(i)] - h[i]).normalized();
    const Eigen::Vector2d v(-u.y(), u.x());
    if (i == 0) {
      for (size_t m = 1; m < n; ++m) {
        if (h[m].dot(u) > h[j].dot(u)) j = m;
        if (h[m].dot(u) < h[l].dot(u)) l = m;
        if (h[m].dot(v) > h[k].dot(v)) k = m;
      }
    } else {
      for (size_t s = 0; s < n && h[next(j)].dot(u) > h[j].dot(u); ++s) j = next(j);
      for (size_t s = 0; s < n && h[next(l)].dot(u) < h[l].dot(u); ++s) l = next(l);
      for (size_t s = 0; s < n && h[next(k)].dot(v) > h[k].dot(v); ++s) k = next(k);
    }
    const double max_u = h[j].dot(u), min_u = h[l].dot(u), min_v = h[i].dot(v), max_v = h[k].dot(v);
    const double area = (max_u - min_u) * (max_v - min_v);
    if (area < best_area) {
      best_area = area;
      best = CanonicalRectangle(u * ((max_u + min_u) / 2) + v * ((max_v + min_v) / 2),
                                {max_u - min_u, max_v - min_v}, std::atan2(u.y(), u.x()));
    }
  }
  return best;
}

UprightBox MinAreaUprightBox(const std::vector<Eigen::Vector3d>& points) {
  if (points.empty()) throw std::invalid_argument("MinAreaUprightBox: no points");
  std::vector<Eigen::Vector2d> xy(points.size());
  double zmin = points[0].z(), zmax = points[0].z();
  for (size_t i = 0; i < points.size(); ++i) {
    xy[i] = points[i].head<2>();
    zmin = std::min(zmin, points[i].z());
    zmax = std::max(zmax, points[i].z());
  }
  const Rectangle2 r = MinAreaRectangle(xy);
  UprightBox b;
  b.centre = {r.centre.x(), r.centre.y(), (zmin + zmax) / 2};
  b.size = {r.size.x(), r.size.y(), zmax - zmin};
  b.yaw = r.yaw;
  return b;
}

}  // namespace gtforge
