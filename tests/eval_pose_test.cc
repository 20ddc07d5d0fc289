// Pose errors, VSD and BOP19 matching against hand-computed cases, brute force and an
// independent numpy reimplementation of bop_toolkit's formulas.
#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <random>
#include <sstream>

#include "libdata/pose_error.h"
#include "libdata/pose_matching.h"
#include "libdata/vsd.h"
#include "render/renderer.h"
#include "tests/test_util.h"

namespace gtforge {
namespace {

using Eigen::Matrix3d;
using Eigen::Vector3d;

std::vector<Vector3d> Cube(double a) {
  std::vector<Vector3d> v;
  for (int i = 0; i < 8; ++i) v.emplace_back(i & 1 ? a : -a, i & 2 ? a : -a, i & 4 ? a : -a);
  return v;
}

Matrix3d Rz(double angle) { return Eigen::AngleAxisd(angle, Vector3d::UnitZ()).toRotationMatrix(); }

Matrix3d TestK() {
  Matrix3d k;
  k << 600, 0, 320, 0, 610, 240, 0, 0, 1;
  return k;
}

TEST(PoseError, CubeWithKnownOffset) {
  const double a = 0.05, dx = 0.01, z = 0.5;
  const PosePoints cube(Cube(a));
  const Rigid3 gt(Matrix3d::Identity(), {0, 0, z}), est(Matrix3d::Identity(), {dx, 0, z});
  const std::vector<ModelSymmetry> identity(1);
  EXPECT_NEAR(AddError(est, gt, cube), dx, 1e-15);
  EXPECT_NEAR(AdiError(est, gt, cube), dx, 1e-15);  // every vertex's nearest shifted vertex is its own
  EXPECT_NEAR(MssdError(est, gt, cube, identity), dx, 1e-15);
  EXPECT_NEAR(TranslationError(est.translation, gt.translation), dx, 1e-15);
  EXPECT_NEAR(RotationErrorDeg(est.rotation, gt.rotation), 0, 1e-6);
  // A shift along x moves every projection by fx dx / z_vertex along u: z = 0.45 or 0.55.
  const double fx = 600;
  EXPECT_NEAR(ProjError(est, gt, TestK(), cube), fx * dx * (1 / (z - a) + 1 / (z + a)) / 2, 1e-9);
  EXPECT_NEAR(MspdError(est, gt, TestK(), cube, identity), fx * dx / (z - a), 1e-9);
}

TEST(PoseError, CubeTurnedAQuarterAboutZ) {
  const double a = 0.05;
  const PosePoints cube(Cube(a));
  const Rigid3 gt(Matrix3d::Identity(), {0.02, -0.01, 0.6}), est(Rz(M_PI / 2), {0.02, -0.01, 0.6});
  // Each vertex lands on a neighbouring vertex, 2a away: ADD 2a, ADD-S 0, MSSD 2a; with the
  // quarter turn as a discrete symmetry MSSD and MSPD are 0.
  EXPECT_NEAR(AddError(est, gt, cube), 2 * a, 1e-12);
  EXPECT_NEAR(AdiError(est, gt, cube), 0, 1e-12);
  EXPECT_NEAR(MssdError(est, gt, cube, std::vector<ModelSymmetry>(1)), 2 * a, 1e-12);
  EXPECT_NEAR(RotationErrorDeg(est.rotation, gt.rotation), 90, 1e-9);
  ModelInfo info;
  Eigen::Matrix4d quarter = Eigen::Matrix4d::Identity();
  quarter.topLeftCorner<3, 3>() = Rz(M_PI / 2);
  info.symmetries_discrete = {quarter};
  const std::vector<ModelSymmetry> syms = SymmetryTransformations(info);
  ASSERT_EQ(syms.size(), 2u);
  EXPECT_NEAR(MssdError(est, gt, cube, syms), 0, 1e-12);
  EXPECT_NEAR(MspdError(est, gt, TestK(), cube, syms), 0, 1e-9);
}

TEST(PoseError, CylinderContinuousSymmetry) {
  const double r = 0.03, h = 0.05, turn = 0.4;
  std::vector<Vector3d> pts;
  for (int i = 0; i < 36; ++i)
    for (double z : {-h, h}) pts.emplace_back(r * std::cos(i * M_PI / 18), r * std::sin(i * M_PI / 18), z);
  const PosePoints cyl(pts);
  const Rigid3 gt(Eigen::AngleAxisd(0.3, Vector3d(1, 2, 3).normalized()).toRotationMatrix(), {0.01, 0.02, 0.7});
  const Rigid3 est(gt.rotation * Rz(turn), gt.translation);
  ModelInfo info;
  info.symmetries_continuous = {ContinuousSymmetry{Vector3d::UnitZ(), Vector3d::Zero()}};
  const std::vector<ModelSymmetry> syms = SymmetryTransformations(info, 0.01);
  ASSERT_EQ(syms.size(), 315u);  // ceil(pi / 0.01)
  // The nearest discretised rotation is off by `residual`; every point sits at radius r.
  const double step = 2 * M_PI / 315;
  const double residual = std::abs(turn - std::round(turn / step) * step);
  EXPECT_NEAR(MssdError(est, gt, cyl, syms), 2 * r * std::sin(residual / 2), 1e-12);
  EXPECT_NEAR(AddError(est, gt, cyl), 2 * r * std::sin(turn / 2), 1e-12);
  // ADD-S: the ring is sampled every 10 degrees, so the nearest point is at most 5 degrees away.
  EXPECT_LT(AdiError(est, gt, cyl), 2 * r * std::sin(M_PI / 72) + 1e-12);
  EXPECT_LT(MspdError(est, gt, TestK(), cyl, syms), 0.05);  // px
}

TEST(PoseError, AdiMatchesBruteForce) {
  std::mt19937 rng(5);
  std::normal_distribution<double> n(0, 0.04);
  std::vector<Vector3d> pts;
  for (int i = 0; i < 3000; ++i) pts.emplace_back(n(rng), n(rng), 0.3 * n(rng));
  for (int i = 0; i < 200; ++i) pts.push_back(pts[i] + Vector3d(1e-4, 0, 0));  // near-duplicates
  const PosePoints model(pts);
  for (int k = 0; k < 4; ++k) {
    const Rigid3 gt(Eigen::AngleAxisd(0.7 * k, Vector3d(1, k, 2).normalized()).toRotationMatrix(), {0, 0, 0.6});
    const Rigid3 est(Eigen::AngleAxisd(0.05 * k, Vector3d(k, 1, 0).normalized()).toRotationMatrix() * gt.rotation,
                     gt.translation + Vector3d(0.003 * k, -0.002, 0.01));
    double sum = 0;
    std::vector<Vector3d> est_pts;
    for (const Vector3d& p : pts) est_pts.push_back(est * p);
    for (const Vector3d& p : pts) {
      const Vector3d q = gt * p;
      double best = INFINITY;
      for (const Vector3d& e : est_pts) best = std::min(best, (e - q).squaredNorm());
      sum += std::sqrt(best);
    }
    EXPECT_NEAR(AdiError(est, gt, model), sum / pts.size(), 1e-12) << "pose " << k;
  }
}

// The k-d tree's box pruning and hints never change a distance: every query (near the points,
// far outside their box, on a duplicate) gives exactly the brute-force minimum, from any hint,
// and hands back the index of a point at that distance.
TEST(PointKdTree, ExactFromAnyHint) {
  std::mt19937 rng(9);
  std::normal_distribution<double> n(0, 0.05);
  std::uniform_int_distribution<int> pick(0, 2199);
  std::vector<Vector3d> pts;
  for (int i = 0; i < 2000; ++i) pts.emplace_back(n(rng), n(rng), 0.2 * n(rng));
  for (int i = 0; i < 200; ++i) pts.push_back(pts[i]);  // exact duplicates
  const PointKdTree tree(pts);
  ASSERT_EQ(tree.points().size(), pts.size());
  for (size_t k = 0; k < pts.size(); ++k) ASSERT_EQ(tree.points()[k], pts[tree.input_index()[k]]);
  for (int k = 0; k < 600; ++k) {
    const double scale = k < 200 ? 0.01 : k < 400 ? 0.3 : 3.0;  // near, beside, far away
    const Vector3d q = pts[pick(rng)] + scale * Vector3d(n(rng), n(rng), n(rng)) / 0.05;
    double best = INFINITY;
    for (const Vector3d& p : pts) {
      const Vector3d d = p - q;
      best = std::min(best, (d.x() * d.x() + d.y() * d.y()) + d.z() * d.z());
    }
    int hint = k % 3 == 0 ? -1 : pick(rng);
    EXPECT_EQ(tree.NearestDistance(q, &hint), std::sqrt(best)) << "query " << k;
    ASSERT_GE(hint, 0);
    const Vector3d d = tree.points()[hint] - q;
    EXPECT_EQ((d.x() * d.x() + d.y() * d.y()) + d.z() * d.z(), best) << "query " << k;
    EXPECT_EQ(tree.NearestDistance(q), std::sqrt(best)) << "query " << k;
  }
  // The batched queries of moved points: a small, a large and a far-away rigid motion.
  for (int k = 0; k < 3; ++k) {
    const Rigid3 t(Eigen::AngleAxisd(0.05 + 0.7 * k, Vector3d(1, 2, k).normalized()).toRotationMatrix(),
                   Vector3d(0.004, -0.01, 0.002) * (1 + 40 * k * k));
    std::vector<Vector3d> queries;
    for (const Vector3d& p : tree.points()) queries.push_back(t * p);
    const std::vector<double> got = tree.NearestDistancesNearOwnPoints(queries);
    ASSERT_EQ(got.size(), queries.size());
    for (size_t i = 0; i < queries.size(); i += 7) {
      double best = INFINITY;
      for (const Vector3d& p : pts) {
        const Vector3d d = p - queries[i];
        best = std::min(best, (d.x() * d.x() + d.y() * d.y()) + d.z() * d.z());
      }
      ASSERT_EQ(got[i], std::sqrt(best)) << "motion " << k << " query " << i;
    }
  }
}

// bop_toolkit's formulas written again in numpy (get_symmetry_transformations with
// transform.rotation_matrix, mssd, mspd, add, adi by brute force, proj, re, te), run on a model
// with a discrete and a continuous symmetry and compared with the C++ errors.
TEST(PoseError, MatchesNumpyReimplementation) {
  testing::TempDir dir;
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> u(-0.05, 0.05);
  std::vector<Vector3d> pts;
  for (int i = 0; i < 300; ++i) pts.emplace_back(u(rng), u(rng), u(rng));
  ModelInfo info;
  Eigen::Matrix4d flip = Eigen::Matrix4d::Identity();
  flip.topLeftCorner<3, 3>() = Eigen::AngleAxisd(M_PI, Vector3d::UnitX()).toRotationMatrix();
  flip(1, 3) = 0.004;
  info.symmetries_discrete = {flip};
  info.symmetries_continuous = {ContinuousSymmetry{Vector3d(0, 0.2, 1), Vector3d(0.001, 0, 0.002)}};
  const std::vector<ModelSymmetry> syms = SymmetryTransformations(info, 0.05);
  const PosePoints model(pts);
  const Matrix3d K = TestK();
  std::ofstream f(dir / "in.txt");
  f.precision(17);
  f << pts.size() << "\n";
  for (const Vector3d& p : pts) f << p.transpose() << "\n";
  f << flip.row(0) << " " << flip.row(1) << " " << flip.row(2) << " " << flip.row(3) << "\n";
  f << "0 0.2 1 0.001 0 0.002\n";
  std::vector<std::vector<double>> expected;
  for (int k = 0; k < 3; ++k) {
    const Rigid3 gt(Eigen::AngleAxisd(0.5 + k, Vector3d(1, -1, k).normalized()).toRotationMatrix(), {0.01 * k, 0, 0.5});
    const Rigid3 est(Eigen::AngleAxisd(0.2, Vector3d(0, 1, 1).normalized()).toRotationMatrix() * gt.rotation,
                     gt.translation + Vector3d(0.002, 0.001 * k, -0.004));
    for (const Rigid3* p : {&gt, &est}) {
      for (int i = 0; i < 9; ++i) f << p->rotation(i / 3, i % 3) << " ";
      f << p->translation.transpose() << "\n";
    }
    expected.push_back({MssdError(est, gt, model, syms), MspdError(est, gt, K, model, syms), AddError(est, gt, model),
                        AdiError(est, gt, model), ProjError(est, gt, K, model),
                        RotationErrorDeg(est.rotation, gt.rotation), TranslationError(est.translation, gt.translation)});
  }
  f.close();
  std::ofstream(dir / "ref.py") << R"PY(
import math, sys
import numpy as np
lines = open(sys.argv[1]).read().split("\n")
n = int(lines[0]); pts = np.array([[float(x) for x in l.split()] for l in lines[1:1 + n]])
sym = np.array([float(x) for x in lines[1 + n].split()]).reshape(4, 4)
c = [float(x) for x in lines[2 + n].split()]; axis = np.array(c[:3]); offset = np.array(c[3:]).reshape(3, 1)
def rotation_matrix(angle, direction):  # transformations.rotation_matrix
    s, co = math.sin(angle), math.cos(angle); d = direction / np.linalg.norm(direction)
    R = np.diag([co, co, co]) + np.outer(d, d) * (1.0 - co)
    d = d * s
    R += np.array([[0.0, -d[2], d[1]], [d[2], 0.0, -d[0]], [-d[1], d[0], 0.0]])
    return R
disc = [(np.eye(3), np.zeros((3, 1))), (sym[:3, :3], sym[:3, 3].reshape(3, 1))]
steps = int(np.ceil(np.pi / 0.05)); step = 2.0 * np.pi / steps
cont = []
for i in range(steps):
    R = rotation_matrix(i * step, axis); cont.append((R, -R.dot(offset) + offset))
syms = [(Rc.dot(Rd), Rc.dot(td) + tc) for (Rd, td) in disc for (Rc, tc) in cont]
K = np.array([[600, 0, 320], [0, 610, 240], [0, 0, 1.0]])
tr = lambda R, t: (R.dot(pts.T) + t).T
def proj(R, t):
    p = K.dot(np.hstack((R, t))).dot(np.hstack((pts, np.ones((n, 1)))).T); p /= p[2, :]; return p[:2, :].T
for k in range(3):
    g = [float(x) for x in lines[3 + n + 2 * k].split()]; e = [float(x) for x in lines[4 + n + 2 * k].split()]
    Rg, tg = np.array(g[:9]).reshape(3, 3), np.array(g[9:]).reshape(3, 1)
    Re, te = np.array(e[:9]).reshape(3, 3), np.array(e[9:]).reshape(3, 1)
    pe = tr(Re, te); pg = tr(Rg, tg)
    mssd = min(np.linalg.norm(pe - tr(Rg.dot(R), Rg.dot(t) + tg), axis=1).max() for R, t in syms)
    mspd = min(np.linalg.norm(proj(Re, te) - proj(Rg.dot(R), Rg.dot(t) + tg), axis=1).max() for R, t in syms)
    add = np.linalg.norm(pe - pg, axis=1).mean()
    adi = np.sqrt(((pg[:, None, :] - pe[None, :, :]) ** 2).sum(-1)).min(1).mean()
    pr = np.linalg.norm(proj(Re, te) - proj(Rg, tg), axis=1).mean()
    c = min(1.0, max(-1.0, 0.5 * (np.trace(Re.dot(np.linalg.inv(Rg))) - 1.0)))
    print(" ".join(repr(float(v)) for v in [mssd, mspd, add, adi, pr, math.degrees(math.acos(c)), np.linalg.norm(tg - te)]))
)PY";
  const std::string cmd = "/usr/bin/python3 " + testing::Q(dir / "ref.py") + " " + testing::Q(dir / "in.txt");
  FILE* pipe = popen(cmd.c_str(), "r");
  ASSERT_NE(pipe, nullptr);
  std::string text;
  char buf[512];
  while (fgets(buf, sizeof buf, pipe)) text += buf;
  ASSERT_EQ(pclose(pipe), 0) << text;
  std::istringstream in(text);
  const char* names[] = {"mssd", "mspd", "add", "adi", "proj", "re", "te"};
  for (int k = 0; k < 3; ++k)
    for (int m = 0; m < 7; ++m) {
      double ref = NAN;
      in >> ref;
      EXPECT_NEAR(expected[k][m], ref, 1e-9 * std::max(1.0, std::abs(ref))) << names[m] << " pose " << k;
    }
}

TEST(Vsd, HandCountedPixels) {
  // Distances per pixel: GT render, estimate render, test image (0 = no depth); diameter 1.
  DistanceImage gt(6, 1), est(6, 1), test(6, 1);
  const double g[] = {1.0, 1.0, 1.0, 0.0, 0.0, 1.2}, e[] = {1.0, 1.1, 0.0, 2.0, 1.5, 1.2},
               t[] = {1.0, 1.0, 1.0, 1.0, 0.0, 1.0};
  for (int i = 0; i < 6; ++i) gt.data[i] = g[i], est.data[i] = e[i], test.data[i] = t[i];
  // 0: both visible, equal. 1: both visible (the estimate through visib_gt), 0.1 apart.
  // 2: GT only. 3: the estimate behind the scene (occluded). 4: estimate where the test has no
  // depth (visible in bop19). 5: both occluded. Union {0,1,2,4}, intersection {0,1}.
  const std::vector<double> errors = VsdErrors(test, est, gt, VsdParams{0.015, {0.05, 0.3}, 1.0});
  ASSERT_EQ(errors.size(), 2u);
  EXPECT_DOUBLE_EQ(errors[0], (1 + 2) / 4.0);
  EXPECT_DOUBLE_EQ(errors[1], (0 + 2) / 4.0);
  const DistanceImage empty(6, 1);
  EXPECT_EQ(VsdErrors(test, empty, empty, VsdParams{0.015, {0.05}, 1.0}), std::vector<double>{1.0});
}

// Distances are kept in double, as bop_toolkit keeps them: GT 0.9002 m and estimate 0.8522000010 m
// are 0.29999999 diameters (0.16 m) apart, below tau 0.3; stored as float they would round to
// 0.30000024 and the pixel would count as misaligned.
TEST(Vsd, DistancesKeepDoublePrecisionAtTheTauBoundary) {
  DistanceImage gt(1, 1), est(1, 1), test(1, 1);
  gt.data[0] = 0.9002;
  est.data[0] = 0.8522000009999999;
  test.data[0] = 0.9002;
  const double tau = 0.05 + 5 * 0.05;  // bop19's 0.3
  ASSERT_LT(std::abs(gt.data[0] - est.data[0]) / 0.16, tau);
  ASSERT_GE((static_cast<double>(static_cast<float>(gt.data[0])) - static_cast<float>(est.data[0])) / 0.16, tau);
  EXPECT_EQ(VsdErrors(test, est, gt, VsdParams{0.015, {tau}, 0.16}), std::vector<double>{0.0});
  // And the distance of a depth pixel is the double computation, not a float rounding of it.
  ImageF depth(3, 1);
  depth.data[2] = 1.0045544f;
  Eigen::Matrix3d K;
  K << 572.4, 0, 0.5, 0, 572.4, 0.25, 0, 0, 1;
  const double z = 1.0045544f, x = 1.5 * z / 572.4, y = -0.25 * z / 572.4;
  EXPECT_EQ(DepthToDistance(depth, K).data[2], std::sqrt(x * x + y * y + z * z));
  // A depth PNG in mm as bop_toolkit holds it (float32 raw * float32 scale), then metres.
  Image16 raw(3, 1);
  raw.data[2] = 10045;
  const double z_mm = static_cast<float>(10045.0f * 0.1f);
  const double zm = z_mm * 1e-3, xm = 1.5 * zm / 572.4, ym = -0.25 * zm / 572.4;
  EXPECT_EQ(TestDistance(raw, 0.1, K).data[2], std::sqrt(xm * xm + ym * ym + zm * zm));
}

// A box facing the camera on its optical axis: its silhouette is the front face's projection
// and the distance along pixel (u, v)'s ray is z_front sqrt(1 + x^2 + y^2); the estimate is the
// same box `dz` further away, so its silhouette lies inside the GT's.
TEST(Vsd, RenderedBoxAgainstAnalyticDistances) {
  const double s = 0.1, z = 0.5, dz = 0.012, f = 300;
  PinholeCamera cam;
  cam.fx = cam.fy = f;
  cam.cx = 39.7;
  cam.cy = 30.2;
  cam.width = 80;
  cam.height = 60;
  const MeshLibrary lib({MakeBox(Eigen::Vector3f(s, s, s))});
  RenderOptions ro;
  ro.rgb = false;
  auto render = [&](double depth) {
    const RayScene scene(lib, {MeshInstance{0, Rigid3(Matrix3d::Identity(), {0, 0, depth})}});
    return DepthToDistance(RenderFrame(scene, cam, Rigid3(), ro).depth, cam.K());
  };
  const DistanceImage d_gt = render(z), d_est = render(z + dz);
  const double diameter = s * std::sqrt(3.0);
  const std::vector<double> taus = Bop19VsdTaus();
  const std::vector<double> errors = VsdErrors(d_gt, d_est, d_gt, VsdParams{0.015, taus, diameter});
  long long n_gt = 0, n_est = 0;
  std::vector<long long> costly(taus.size(), 0);
  for (int v = 0; v < cam.height; ++v)
    for (int u = 0; u < cam.width; ++u) {
      const double x = (u - cam.cx) / f, y = (v - cam.cy) / f;
      auto inside = [&](double zf) { return std::abs(x) * zf < s / 2 && std::abs(y) * zf < s / 2; };
      for (double zf : {z - s / 2, z + dz - s / 2})  // no pixel centre within 1e-4 px of an edge
        for (double c : {x, y}) ASSERT_GT(std::abs(std::abs(c) * zf - s / 2) * f / zf, 1e-4);
      if (!inside(z - s / 2)) continue;
      ++n_gt;
      if (!inside(z + dz - s / 2)) continue;
      ++n_est;
      const double diff = dz * std::sqrt(1 + x * x + y * y) / diameter;
      for (size_t k = 0; k < taus.size(); ++k) costly[k] += diff >= taus[k];
    }
  ASSERT_GT(n_est, 100);
  for (size_t k = 0; k < taus.size(); ++k)
    EXPECT_NEAR(errors[k], static_cast<double>(costly[k] + n_gt - n_est) / n_gt, 1e-12) << "tau " << taus[k];
  EXPECT_GT(errors[0], errors[9]);  // dz / d = 0.069: costly at tau 0.05 only
}

TEST(PoseMatching, ScoreTiesKeepInputOrderAndSeveralInstances) {
  PoseMatchImage im;
  im.gt_obj_ids = {1, 1, 2, 1};
  im.gt_valid = {1, 1, 1, 0};
  im.est_obj_ids = {1, 1, 1, 2};
  im.est_scores = {0.9, 0.9, 0.5, 0.1};
  auto one = [](double e) { return std::vector<double>{e}; };
  im.errors = {{one(0.3), one(0.1), {}, one(0.01)},
               {one(0.2), one(0.05), {}, {}},
               {one(0.15), one(0.12), {}, {}},
               {{}, {}, one(0.4), {}}};
  // e0 first (tie, earlier): g1 (g0 above 0.25, g3 not valid); e1 then takes g0; e2 finds none.
  EXPECT_EQ(MatchPoses(im, {0.25}), (std::vector<int>{1, 0, -1, -1}));
  const PoseRecall r = CountPoseRecall({im}, {0.25});
  EXPECT_EQ(r.all.targets, 3);
  EXPECT_EQ(r.all.matched, 2);
  EXPECT_EQ(r.by_object.at(2).matched, 0);
  // Swapping the tied rows changes the matching (the order is part of the protocol): e0 (now
  // g0 0.2, g1 0.05) takes g1, e1 (g0 0.3) finds none below 0.25, so e2 gets g0.
  std::swap(im.errors[0], im.errors[1]);
  EXPECT_EQ(MatchPoses(im, {0.25}), (std::vector<int>{2, 0, -1, -1}));
  // At 0.5: e0 takes g1, e1 g0 (0.3), e2 nothing is left, e3 g2 (0.4).
  EXPECT_EQ(MatchPoses(im, {0.5}), (std::vector<int>{1, 0, 3, -1}));
}

TEST(PoseMatching, TwoElementErrorsNeedBothBelow) {
  PoseMatchImage im;
  im.gt_obj_ids = {1, 1};
  im.gt_valid = {1, 1};
  im.est_obj_ids = {1};
  im.est_scores = {1};
  im.errors = {{{4.0, 0.01}, {1.0, 0.04}}};  // g1 lower in re, higher in te: not better in both
  EXPECT_EQ(MatchPoses(im, {5.0, 0.05}), (std::vector<int>{0, -1}));
  im.errors = {{{4.0, 0.06}, {1.0, 0.04}}};
  EXPECT_EQ(MatchPoses(im, {5.0, 0.05}), (std::vector<int>{-1, 0}));
}

TEST(PoseMatching, Bop19ValidGtsByVisibility) {
  const std::vector<int> obj = {1, 1, 2, 1};
  const std::vector<double> visib = {0.5, 0.5, 0.9, 0.3};
  EXPECT_EQ(Bop19ValidGts(obj, visib, {{1, 2}}), (std::vector<char>{1, 1, 0, 0}));
  EXPECT_EQ(Bop19ValidGts(obj, visib, {{1, 1}}), (std::vector<char>{1, 0, 0, 0}));  // tie: first
  EXPECT_EQ(Bop19ValidGts(obj, visib, {{1, 5}, {2, 1}}), (std::vector<char>{1, 1, 1, 1}));
}

}  // namespace
}  // namespace gtforge
