#include "annotate/placement.h"

#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/Surface_mesh.h>
#include <CGAL/convex_hull_3.h>

#include <Eigen/Geometry>
#include <algorithm>
#include <array>
#include <cmath>
#include <map>
#include <numeric>
#include <sstream>
#include <stdexcept>

namespace gtforge {
namespace {

using Eigen::Vector2d;
using Eigen::Vector3d;
using Kernel = CGAL::Exact_predicates_inexact_constructions_kernel;
using HullMesh = CGAL::Surface_mesh<Kernel::Point_3>;
using Polygon = std::vector<Vector2d>;  // convex, counter-clockwise

double Cross(const Vector2d& a, const Vector2d& b) { return a.x() * b.y() - a.y() * b.x(); }

// Andrew's monotone chain; drops collinear points. Counter-clockwise.
Polygon ConvexHull2(std::vector<Vector2d> p) {
  std::sort(p.begin(), p.end(), [](const Vector2d& a, const Vector2d& b) {
    return a.x() < b.x() || (a.x() == b.x() && a.y() < b.y());
  });
  p.erase(std::unique(p.begin(), p.end()), p.end());
  if (p.size() < 3) return p;
  Polygon h(2 * p.size());
  size_t k = 0;
  for (size_t i = 0; i < p.size(); ++i) {
    while (k >= 2 && Cross(h[k - 1] - h[k - 2], p[i] - h[k - 2]) <= 0) --k;
    h[k++] = p[i];
  }
  for (size_t i = p.size() - 1, lower = k + 1; i-- > 0;) {
    while (k >= lower && Cross(h[k - 1] - h[k - 2], p[i] - h[k - 2]) <= 0) --k;
    h[k++] = p[i];
  }
  h.resize(k - 1);
  return h;
}

std::vector<Vector3d> UniquePoints(const TriangleMesh& mesh) {
  std::vector<std::array<float, 3>> p;
  p.reserve(mesh.vertices.size());
  for (const auto& v : mesh.vertices) p.push_back({v.x(), v.y(), v.z()});
  std::sort(p.begin(), p.end());
  p.erase(std::unique(p.begin(), p.end()), p.end());
  std::vector<Vector3d> out;
  out.reserve(p.size());
  for (const auto& a : p) out.emplace_back(a[0], a[1], a[2]);
  return out;
}

double Extent(const std::vector<Vector3d>& p) {
  Vector3d lo = p[0], hi = p[0];
  for (const auto& q : p) lo = lo.cwiseMin(q), hi = hi.cwiseMax(q);
  return (hi - lo).norm();
}

// Throws unless the points span 3D (relative tolerance 1e-9 of their extent).
void CheckSolid(const std::vector<Vector3d>& p, const std::string& name) {
  const double eps = 1e-9 * (p.empty() ? 0 : Extent(p));
  auto farthest = [&](auto dist) {
    size_t best = 0;
    for (size_t i = 1; i < p.size(); ++i)
      if (dist(p[i]) > dist(p[best])) best = i;
    return p[best];
  };
  bool ok = p.size() >= 4 && eps > 0;
  if (ok) {
    const Vector3d a = p[0];
    const Vector3d b = farthest([&](const Vector3d& q) { return (q - a).norm(); });
    const Vector3d ab = (b - a).normalized();
    const Vector3d c = farthest([&](const Vector3d& q) { return ((q - a) - ab * ab.dot(q - a)).norm(); });
    const Vector3d n = ab.cross(c - a);
    ok = n.norm() > eps;
    if (ok) {
      const Vector3d un = n.normalized();
      const Vector3d d = farthest([&](const Vector3d& q) { return std::abs(un.dot(q - a)); });
      ok = std::abs(un.dot(d - a)) > eps;
    }
  }
  if (!ok) throw std::invalid_argument("StablePoses: " + name + ": mesh is flat or empty, it has no resting poses");
}

std::vector<Vector3d> HullPoints(const TriangleMesh& mesh, HullMesh* hull_out = nullptr) {
  const std::vector<Vector3d> pts = UniquePoints(mesh);
  CheckSolid(pts, mesh.name);
  std::vector<Kernel::Point_3> cp;
  cp.reserve(pts.size());
  for (const auto& q : pts) cp.emplace_back(q.x(), q.y(), q.z());
  HullMesh hull;
  CGAL::convex_hull_3(cp.begin(), cp.end(), hull);
  std::vector<Vector3d> out;
  for (auto v : hull.vertices()) {
    const auto& q = hull.point(v);
    out.emplace_back(q.x(), q.y(), q.z());
  }
  if (hull_out) *hull_out = std::move(hull);
  return out;
}

// Solid angle of triangle (a, b, c) seen from the origin (Van Oosterom and Strackee).
double SolidAngle(const Vector3d& a, const Vector3d& b, const Vector3d& c) {
  const double la = a.norm(), lb = b.norm(), lc = c.norm();
  const double num = std::abs(a.dot(b.cross(c)));
  const double den = la * lb * lc + a.dot(b) * lc + a.dot(c) * lb + b.dot(c) * la;
  return 2.0 * std::atan2(num, den);
}

struct Facet {
  Vector3d normal_sum = Vector3d::Zero();  // area-weighted
  std::vector<Vector3d> points;            // corners of its triangles
};

}  // namespace

Eigen::Vector3d CenterOfMass(const TriangleMesh& mesh) {
  if (mesh.vertices.empty()) throw std::invalid_argument("CenterOfMass: " + mesh.name + ": no vertices");
  // Weld by exact position, then check every directed edge has exactly one reverse partner.
  std::map<std::array<float, 3>, int> weld;
  std::vector<int> id(mesh.vertices.size());
  for (size_t i = 0; i < mesh.vertices.size(); ++i) {
    const auto& v = mesh.vertices[i];
    id[i] = weld.emplace(std::array<float, 3>{v.x(), v.y(), v.z()}, static_cast<int>(weld.size())).first->second;
  }
  std::map<std::pair<int, int>, int> edges;
  double volume = 0;
  Vector3d moment = Vector3d::Zero();
  for (const auto& f : mesh.faces) {
    const Vector3d a = mesh.vertices[f[0]].cast<double>(), b = mesh.vertices[f[1]].cast<double>(),
                   c = mesh.vertices[f[2]].cast<double>();
    const double v6 = a.dot(b.cross(c));
    volume += v6;
    moment += v6 * (a + b + c);
    for (int k = 0; k < 3; ++k) ++edges[{id[f[k]], id[f[(k + 1) % 3]]}];
  }
  bool closed = !mesh.faces.empty();
  for (const auto& [e, n] : edges) {
    const auto rev = edges.find({e.second, e.first});
    if (n != 1 || rev == edges.end() || rev->second != 1) closed = false;
  }
  const double scale = (mesh.Max() - mesh.Min()).cast<double>().norm();
  if (closed && std::abs(volume) > 1e-12 * scale * scale * scale) return moment / (4.0 * volume);
  Vector3d sum = Vector3d::Zero();
  for (const auto& v : mesh.vertices) sum += v.cast<double>();
  return sum / static_cast<double>(mesh.vertices.size());
}

std::vector<StablePose> StablePoses(const TriangleMesh& mesh, double min_probability) {
  HullMesh hull;
  const std::vector<Vector3d> hull_pts = HullPoints(mesh, &hull);
  const Vector3d com = CenterOfMass(mesh);
  const double scale = Extent(hull_pts);
  Vector3d inside = Vector3d::Zero();
  for (const auto& p : hull_pts) inside += p;
  inside /= static_cast<double>(hull_pts.size());

  // Merge coplanar neighbouring hull triangles (union-find over the hull's adjacency). CGAL's
  // face order varies from run to run, so each facet's triangles (rotated to start at their
  // smallest corner) and the facets are sorted: summation order and ties are reproducible.
  using Tri = std::array<std::array<double, 3>, 3>;
  const size_t nf = hull.number_of_faces();
  std::vector<Tri> tris(nf);
  std::vector<Vector3d> normals(nf, Vector3d::Zero());
  std::vector<bool> valid(nf, false);
  std::vector<size_t> parent(nf);
  std::iota(parent.begin(), parent.end(), 0);
  auto find = [&parent](size_t i) {
    while (parent[i] != i) i = parent[i] = parent[parent[i]];
    return i;
  };
  for (auto f : hull.faces()) {
    const size_t i = f.idx();
    int k = 0;
    for (auto v : CGAL::vertices_around_face(hull.halfedge(f), hull)) {
      const auto& q = hull.point(v);
      if (k < 3) tris[i][k] = {q.x(), q.y(), q.z()};
      ++k;
    }
    if (k != 3) continue;
    std::rotate(tris[i].begin(), std::min_element(tris[i].begin(), tris[i].end()), tris[i].end());
    const Vector3d a(tris[i][0].data()), b(tris[i][1].data()), c(tris[i][2].data());
    Vector3d n = (b - a).cross(c - a);
    if (!(n.norm() > 0)) continue;
    if (n.dot(a - inside) < 0) n = -n;
    normals[i] = n;
    valid[i] = true;
  }
  for (auto f : hull.faces()) {
    const size_t i = f.idx();
    if (!valid[i]) continue;
    const Vector3d ni = normals[i].normalized(), pi(tris[i][0].data());
    for (auto h : CGAL::halfedges_around_face(hull.halfedge(f), hull)) {
      const auto g = hull.face(hull.opposite(h));
      if (g == HullMesh::null_face() || !valid[g.idx()]) continue;
      const size_t j = g.idx();
      const Vector3d nj = normals[j].normalized(), pj(tris[j][0].data());
      if (ni.dot(nj) > 1 - 1e-8 && std::abs(ni.dot(pj - pi)) < 1e-7 * scale) parent[find(i)] = find(j);
    }
  }
  std::map<size_t, std::vector<size_t>> members;
  for (size_t i = 0; i < nf; ++i)
    if (valid[i]) members[find(i)].push_back(i);
  std::vector<std::vector<size_t>> groups;
  for (auto& [root, list] : members) {
    std::sort(list.begin(), list.end(), [&tris](size_t a, size_t b) { return tris[a] < tris[b]; });
    groups.push_back(std::move(list));
  }
  std::sort(groups.begin(), groups.end(), [&tris](const auto& a, const auto& b) { return tris[a[0]] < tris[b[0]]; });
  std::vector<Facet> facets;
  for (const auto& list : groups) {
    Facet g;
    for (size_t i : list) {
      g.normal_sum += normals[i];
      for (const auto& q : tris[i]) g.points.emplace_back(q[0], q[1], q[2]);
    }
    facets.push_back(std::move(g));
  }

  struct Candidate { StablePose pose; double plane_distance; bool stable; };
  std::vector<Candidate> cands;
  for (const auto& g : facets) {
    const Vector3d n = g.normal_sum.normalized();
    const Vector3d u = n.unitOrthogonal(), v = n.cross(u);
    std::vector<Vector2d> uv;
    double offset = -1e300;
    for (const auto& p : g.points) uv.emplace_back(u.dot(p), v.dot(p)), offset = std::max(offset, n.dot(p));
    const Polygon poly = ConvexHull2(uv);
    if (poly.size() < 3) continue;
    // Strictly inside: at least 1e-9 of the model extent from every edge.
    const Vector2d c2(u.dot(com), v.dot(com));
    bool stable = true;
    double omega = 0;
    const Vector3d base = u * poly[0].x() + v * poly[0].y() + n * offset - com;
    for (size_t i = 0; i < poly.size(); ++i) {
      const Vector2d a = poly[i], b = poly[(i + 1) % poly.size()];
      if (Cross(b - a, c2 - a) / (b - a).norm() <= 1e-9 * scale) stable = false;
      if (i >= 1 && i + 1 < poly.size()) {
        const Vector3d pa = u * a.x() + v * a.y() + n * offset - com;
        const Vector3d pb = u * b.x() + v * b.y() + n * offset - com;
        omega += SolidAngle(base, pa, pb);
      }
    }
    const Eigen::Matrix3d r = Eigen::Quaterniond::FromTwoVectors(n, -Vector3d::UnitZ()).toRotationMatrix();
    // (r p).z = -n.p and the facet's plane is a supporting plane: lift by its offset.
    const Vector3d rc = r * com;
    cands.push_back({{Rigid3(r, Vector3d(-rc.x(), -rc.y(), offset)), omega}, offset - n.dot(com), stable});
  }

  std::vector<StablePose> out;
  for (const auto& c : cands)
    if (c.stable) out.push_back(c.pose);
  if (out.empty() && !cands.empty()) {  // numerically borderline: the facet nearest the centre
    const auto it = std::min_element(cands.begin(), cands.end(), [](const Candidate& a, const Candidate& b) {
      return a.plane_distance < b.plane_distance;
    });
    out.push_back(it->pose);
  }
  std::stable_sort(out.begin(), out.end(), [](const StablePose& a, const StablePose& b) {
    return a.probability > b.probability;
  });
  auto normalise = [&out] {
    double total = 0;
    for (const auto& p : out) total += p.probability;
    for (auto& p : out) p.probability = total > 0 ? p.probability / total : 1.0 / out.size();
  };
  normalise();
  size_t keep = 1;
  while (keep < out.size() && out[keep].probability >= min_probability) ++keep;
  out.resize(std::min(out.size(), keep));
  normalise();
  return out;
}

namespace {

// Footprints separated by at least `gap` along some edge normal of either polygon.
bool Separated(const Polygon& a, const Polygon& b, double gap) {
  auto by_axes_of = [gap](const Polygon& p, const Polygon& q) {
    for (size_t i = 0; i < p.size() && p.size() >= 2; ++i) {
      const Vector2d e = p[(i + 1) % p.size()] - p[i];
      if (e.norm() == 0) continue;
      const Vector2d n = Vector2d(e.y(), -e.x()).normalized();  // outward for CCW
      double max_p = -1e300, min_q = 1e300;
      for (const auto& x : p) max_p = std::max(max_p, n.dot(x));
      for (const auto& x : q) min_q = std::min(min_q, n.dot(x));
      if (min_q - max_p >= gap) return true;
    }
    return false;
  };
  return by_axes_of(a, b) || by_axes_of(b, a);
}

struct Footprint {
  Polygon polygon;
  Vector2d centre;
  double radius = 0;
};

Footprint MakeFootprint(Polygon polygon) {
  Footprint f;
  f.centre = Vector2d::Zero();
  for (const auto& p : polygon) f.centre += p;
  if (!polygon.empty()) f.centre /= static_cast<double>(polygon.size());
  for (const auto& p : polygon) f.radius = std::max(f.radius, (p - f.centre).norm());
  f.polygon = std::move(polygon);
  return f;
}

bool Compatible(const Footprint& a, const Footprint& b, double gap) {
  if ((a.centre - b.centre).norm() >= a.radius + b.radius + gap) return true;
  return Separated(a.polygon, b.polygon, gap);
}

struct Shape {
  std::vector<StablePose> poses;
  std::vector<double> cumulative;
  std::vector<Vector3d> hull;       // model frame
  std::vector<Polygon> footprints;  // per pose, support frame; computed when first drawn

  const Polygon& Footprint(size_t k) {
    if (footprints[k].empty()) {
      std::vector<Vector2d> xy;
      for (const auto& q : hull) xy.push_back((poses[k].support_from_model * q).head<2>());
      footprints[k] = ConvexHull2(xy);
    }
    return footprints[k];
  }
};

Shape MakeShape(const TriangleMesh& mesh) {
  Shape s;
  s.poses = StablePoses(mesh);
  s.hull = HullPoints(mesh);
  double acc = 0;
  for (const auto& p : s.poses) s.cumulative.push_back(acc += p.probability);
  s.footprints.resize(s.poses.size());
  return s;
}

}  // namespace

std::vector<Rigid3> PlaceObjects(const std::vector<PlacementObject>& objects, const PlacementSpec& spec,
                                 Random& rng, const std::vector<PlacementObstacle>& obstacles) {
  std::vector<Footprint> taken;
  for (const auto& o : obstacles) {
    if (!o.mesh) throw std::invalid_argument("PlaceObjects: obstacle without a mesh");
    std::vector<Vector2d> xy;
    for (const auto& q : HullPoints(*o.mesh)) xy.push_back((o.world_from_model * q).head<2>());
    taken.push_back(MakeFootprint(ConvexHull2(xy)));
  }
  std::map<const TriangleMesh*, Shape> shapes;
  std::vector<Rigid3> out;
  const Vector2d half = 0.5 * spec.area;
  for (size_t i = 0; i < objects.size(); ++i) {
    const TriangleMesh* mesh = objects[i].mesh;
    if (!mesh) throw std::invalid_argument("PlaceObjects: object without a mesh");
    auto it = shapes.find(mesh);
    if (it == shapes.end()) it = shapes.emplace(mesh, MakeShape(*mesh)).first;
    Shape& shape = it->second;
    bool placed = false;
    for (int t = 0; t < std::max(1, spec.max_tries) && !placed; ++t) {
      const double pick = rng.Uniform() * shape.cumulative.back();
      const size_t k = std::min<size_t>(
          std::upper_bound(shape.cumulative.begin(), shape.cumulative.end(), pick) - shape.cumulative.begin(),
          shape.poses.size() - 1);
      const double yaw = rng.Uniform(0, 2 * M_PI);
      const double ux = rng.Uniform(), uy = rng.Uniform();
      const Eigen::Matrix3d rz = Eigen::AngleAxisd(yaw, Vector3d::UnitZ()).toRotationMatrix();
      Polygon poly;
      Vector2d lo(1e300, 1e300), hi(-1e300, -1e300);
      for (const auto& p : shape.Footprint(k)) {
        poly.push_back(rz.topLeftCorner<2, 2>() * p);
        lo = lo.cwiseMin(poly.back()), hi = hi.cwiseMax(poly.back());
      }
      // Centre range that keeps the footprint inside the area; centred where it does not fit.
      Vector2d xy;
      const double u[2] = {ux, uy};
      for (int a = 0; a < 2; ++a) {
        const double from = -half[a] - lo[a], to = half[a] - hi[a];
        xy[a] = from <= to ? from + (to - from) * u[a] : 0.5 * (from + to);
      }
      for (auto& p : poly) p += xy;
      Footprint fp = MakeFootprint(std::move(poly));
      bool free = true;
      for (const auto& other : taken)
        if (!Compatible(fp, other, spec.min_gap)) { free = false; break; }
      if (!free) continue;
      Rigid3 pose = Rigid3(rz, Vector3d(xy.x(), xy.y(), 0)) * shape.poses[k].support_from_model;
      double min_z = 1e300;
      for (const auto& v : mesh->vertices) min_z = std::min(min_z, (pose * v.cast<double>()).z());
      pose.translation.z() -= min_z;
      out.push_back(pose);
      taken.push_back(std::move(fp));
      placed = true;
    }
    if (!placed) {
      std::ostringstream os;
      os << "placement: could not place object " << i + 1 << " of " << objects.size() << " ("
         << (objects[i].obj_id > 0 ? "obj_id " + std::to_string(objects[i].obj_id) : std::string("distractor"))
         << ", " << mesh->name << ") after " << spec.max_tries << " tries: the " << spec.area.x() << " x "
         << spec.area.y() << " m area is too crowded (enlarge placement.area or lower count, "
         << "num_distractors or min_gap)";
      throw std::runtime_error(os.str());
    }
  }
  return out;
}

std::vector<SceneObject> PlaceScene(const SceneSpec& spec, const std::vector<const TriangleMesh*>& models,
                                    const std::vector<const TriangleMesh*>& distractors, Random& rng) {
  if (models.size() != spec.models.size() || distractors.size() != spec.distractors.size())
    throw std::invalid_argument("PlaceScene: one mesh per spec model and distractor expected");
  std::map<int, const TriangleMesh*> by_id;
  for (size_t i = 0; i < models.size(); ++i) by_id[spec.models[i].obj_id] = models[i];
  std::vector<SceneObject> out;
  std::vector<PlacementObstacle> obstacles;
  for (const auto& o : spec.objects) {
    if (!by_id.count(o.obj_id)) throw std::invalid_argument("PlaceScene: no model for obj_id " + std::to_string(o.obj_id));
    out.push_back({o.obj_id, -1, o.world_from_model});
    obstacles.push_back({by_id[o.obj_id], o.world_from_model});
  }
  std::vector<int> ids = spec.placement.obj_ids;
  if (ids.empty())
    for (const auto& m : spec.models) ids.push_back(m.obj_id);
  std::vector<PlacementObject> todo;
  std::vector<SceneObject> drawn;
  for (int c = 0; c < spec.placement.count && !ids.empty(); ++c) {
    const int id = ids[rng.Below(ids.size())];
    if (!by_id.count(id)) throw std::invalid_argument("PlaceScene: no model for obj_id " + std::to_string(id));
    todo.push_back({by_id[id], id});
    drawn.push_back({id, -1, {}});
  }
  for (int d = 0; d < spec.placement.num_distractors && !distractors.empty(); ++d) {
    const int k = static_cast<int>(rng.Below(distractors.size()));
    todo.push_back({distractors[k], 0});
    drawn.push_back({0, k, {}});
  }
  const std::vector<Rigid3> poses = PlaceObjects(todo, spec.placement, rng, obstacles);
  for (size_t i = 0; i < drawn.size(); ++i) {
    drawn[i].world_from_model = poses[i];
    out.push_back(drawn[i]);
  }
  return out;
}

}  // namespace gtforge
