// Per-instance boxes (libdata/upright_box.h, annotate/instance_boxes.h, `gtforge boxes`) against
// independent computations: rotated cuboids with known boxes, a brute-force yaw sweep for the
// minimum-area rectangle, containment and volume order of the oriented box, hand-made PLY clouds
// (ascii and binary), and the ScanNet sample scan against `gtforge scannet export`.
#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <cmath>
#include <cstring>
#include <nlohmann/json.hpp>
#include <sstream>

#include "annotate/instance_boxes.h"
#include "formats/atomic_file.h"
#include "formats/npy.h"
#include "libdata/random.h"
#include "libdata/scannet_det_classes.h"
#include "libdata/upright_box.h"
#include "tests/test_util.h"

namespace gtforge {
namespace {

namespace fs = std::filesystem;
using testing::RunGtforge;
using testing::TempDir;

using testing::Q;

// The 8 corners and `extra` random interior/surface samples of a cuboid.
std::vector<Eigen::Vector3d> Cuboid(const Eigen::Vector3d& centre, const Eigen::Vector3d& size,
                                    const Eigen::Matrix3d& rotation, int extra, Random& rng) {
  std::vector<Eigen::Vector3d> pts;
  for (int c = 0; c < 8; ++c) {
    const Eigen::Vector3d q((c & 1 ? 0.5 : -0.5) * size.x(), (c & 2 ? 0.5 : -0.5) * size.y(),
                            (c & 4 ? 0.5 : -0.5) * size.z());
    pts.push_back(centre + rotation * q);
  }
  for (int i = 0; i < extra; ++i) {
    const Eigen::Vector3d q(rng.Uniform(-0.5, 0.5) * size.x(), rng.Uniform(-0.5, 0.5) * size.y(),
                            rng.Uniform(-0.5, 0.5) * size.z());
    pts.push_back(centre + rotation * q);
  }
  return pts;
}

Eigen::Matrix3d Yaw(double a) { return Eigen::AngleAxisd(a, Eigen::Vector3d::UnitZ()).toRotationMatrix(); }

TEST(UprightBox, RotatedCuboidRecoversYawAndSizeInTheDocumentedConvention) {
  Random rng(1);
  const Eigen::Vector3d centre(1.0, -2.0, 0.25), size(0.8, 0.3, 0.5);
  struct Case {
    double yaw, want_yaw;
    bool swapped;
  };
  // yaw is reported in [-pi/4, pi/4); a quarter turn swaps dx and dy.
  for (const Case& c : {Case{0.5, 0.5, false}, Case{0.0, 0.0, false}, Case{1.2, 1.2 - M_PI / 2, true},
                        Case{-0.9, -0.9 + M_PI / 2, true}, Case{2.9, 2.9 - M_PI, false},
                        Case{-0.7, -0.7, false}}) {
    const std::vector<Eigen::Vector3d> pts = Cuboid(centre, size, Yaw(c.yaw), 50, rng);
    const UprightBox b = MinAreaUprightBox(pts);
    EXPECT_NEAR(b.yaw, c.want_yaw, 1e-9) << c.yaw;
    EXPECT_NEAR(b.size.x(), c.swapped ? 0.3 : 0.8, 1e-9) << c.yaw;
    EXPECT_NEAR(b.size.y(), c.swapped ? 0.8 : 0.3, 1e-9) << c.yaw;
    EXPECT_NEAR(b.size.z(), 0.5, 1e-12) << c.yaw;
    EXPECT_LT((b.centre - centre).norm(), 1e-9) << c.yaw;
    EXPECT_GE(b.yaw, -M_PI / 4);
    EXPECT_LT(b.yaw, M_PI / 4);
  }
}

TEST(UprightBox, DegenerateInputs) {
  const UprightBox one = MinAreaUprightBox({{1, 2, 3}, {1, 2, 3}});
  EXPECT_EQ(one.size, Eigen::Vector3d::Zero());
  EXPECT_EQ(one.centre, Eigen::Vector3d(1, 2, 3));
  // Collinear in xy: a zero-width rectangle along the line (at 60 degrees: yaw -30, dx = 0).
  const Eigen::Vector2d d(std::cos(M_PI / 3), std::sin(M_PI / 3));
  std::vector<Eigen::Vector3d> line;
  for (int i = 0; i <= 4; ++i) line.push_back({d.x() * i, d.y() * i, 0.1 * i});
  const UprightBox l = MinAreaUprightBox(line);
  EXPECT_NEAR(l.yaw, M_PI / 3 - M_PI / 2, 1e-12);
  EXPECT_NEAR(l.size.x(), 0, 1e-12);
  EXPECT_NEAR(l.size.y(), 4, 1e-12);
  EXPECT_NEAR(l.size.z(), 0.4, 1e-12);
  EXPECT_THROW(MinAreaUprightBox({}), std::invalid_argument);
}

// Rectangle area of `pts` in the frame rotated by `a`, and that frame's extents.
double AreaAt(const std::vector<Eigen::Vector2d>& pts, double a) {
  const Eigen::Vector2d u(std::cos(a), std::sin(a)), v(-std::sin(a), std::cos(a));
  double u0 = 1e300, u1 = -1e300, v0 = 1e300, v1 = -1e300;
  for (const auto& p : pts) {
    u0 = std::min(u0, p.dot(u));
    u1 = std::max(u1, p.dot(u));
    v0 = std::min(v0, p.dot(v));
    v1 = std::max(v1, p.dot(v));
  }
  return (u1 - u0) * (v1 - v0);
}

TEST(UprightBox, MinAreaRectangleAgreesWithABruteForceYawSweep) {
  for (int trial = 0; trial < 30; ++trial) {
    Random rng = Random::For({7, static_cast<uint64_t>(trial)});
    std::vector<Eigen::Vector2d> pts;
    const int n = 3 + static_cast<int>(rng.Below(60));
    const double sx = rng.Uniform(0.2, 3), sy = rng.Uniform(0.2, 3);
    for (int i = 0; i < n; ++i) pts.push_back({rng.Normal() * sx + 5, rng.Normal() * sy - 1});
    const Rectangle2 r = MinAreaRectangle(pts);
    // Brute force: every yaw in [-pi/4, pi/4) in steps of 1e-5 rad (a rectangle repeats every quarter turn).
    double best = 1e300;
    for (double a = -M_PI / 4; a < M_PI / 4; a += 1e-5) {
      const double area = AreaAt(pts, a);
      best = std::min(best, area);
    }
    EXPECT_LE(r.Area(), best * (1 + 1e-12)) << trial;  // exact optimum: never worse than the sweep
    EXPECT_GT(r.Area(), best * (1 - 1e-4)) << trial;    // and the sweep gets within its step of it
    EXPECT_NEAR(r.Area(), AreaAt(pts, r.yaw), 1e-9 * r.Area()) << trial;
    // (The yaws themselves are not compared: clouds can have two rectangles of nearly equal area.)
    // Every point inside.
    const Eigen::Matrix2d to_local = Eigen::Rotation2Dd(-r.yaw).toRotationMatrix();
    for (const auto& p : pts) {
      const Eigen::Vector2d q = to_local * (p - r.centre);
      EXPECT_LE(std::abs(q.x()), r.size.x() / 2 + 1e-9);
      EXPECT_LE(std::abs(q.y()), r.size.y() / 2 + 1e-9);
    }
  }
}

bool Inside(const OrientedBox& b, const Eigen::Vector3d& p, double tol) {
  const Eigen::Vector3d q = b.rotation.transpose() * (p - b.centre);
  for (int k = 0; k < 3; ++k)
    if (std::abs(q[k]) > b.size[k] / 2 + tol) return false;
  return true;
}

TEST(OrientedBox, HoldsEveryPointAndIsNoLargerThanTheUprightAndAxisAlignedBoxes) {
  for (int trial = 0; trial < 12; ++trial) {
    Random rng = Random::For({11, static_cast<uint64_t>(trial)});
    const Eigen::Quaterniond q(rng.Normal(), rng.Normal(), rng.Normal(), rng.Normal());
    const Eigen::Matrix3d rot = q.normalized().toRotationMatrix();
    const Eigen::Vector3d size(rng.Uniform(0.2, 2), rng.Uniform(0.2, 2), rng.Uniform(0.2, 2));
    const std::vector<Eigen::Vector3d> pts = Cuboid({rng.Normal(), rng.Normal(), rng.Normal()}, size, rot, 200, rng);
    const AxisBox3 aabb = MinMaxBox(pts);
    const UprightBox up = MinAreaUprightBox(pts);
    const OrientedBox obb = MinVolumeOrientedBox(pts, up);
    EXPECT_LE(obb.Volume(), up.Volume() * (1 + 1e-12)) << trial;
    EXPECT_LE(up.Volume(), aabb.Volume() * (1 + 1e-12)) << trial;
    EXPECT_GE(obb.Volume(), size.prod() * (1 - 1e-9)) << trial;  // no box holding the cuboid is smaller
    EXPECT_LE(obb.Volume(), size.prod() * 1.05) << trial;        // CGAL finds (nearly) the cuboid
    for (const auto& p : pts) EXPECT_TRUE(Inside(obb, p, 1e-9)) << trial;
    // Convention: sizes descending, a rotation, the first two columns' largest component positive.
    EXPECT_GE(obb.size[0], obb.size[1]);
    EXPECT_GE(obb.size[1], obb.size[2]);
    EXPECT_LT((obb.rotation.transpose() * obb.rotation - Eigen::Matrix3d::Identity()).cwiseAbs().maxCoeff(), 1e-9);
    EXPECT_NEAR(obb.rotation.determinant(), 1, 1e-9);
    for (int k = 0; k < 2; ++k) {
      Eigen::Index big;
      obb.rotation.col(k).cwiseAbs().maxCoeff(&big);
      EXPECT_GT(obb.rotation(big, k), 0);
    }
  }
  // An upright cuboid: all three boxes agree in volume.
  Random rng(3);
  const std::vector<Eigen::Vector3d> pts = Cuboid({0, 0, 1}, {1, 0.5, 2}, Yaw(0.3), 100, rng);
  const UprightBox up = MinAreaUprightBox(pts);
  EXPECT_NEAR(MinVolumeOrientedBox(pts, up).Volume(), 1.0, 1e-9);
  // Degenerate clouds (a flat picture, a line, one repeated point): a box holding them all.
  const Eigen::Matrix3d tilt = Eigen::AngleAxisd(0.7, Eigen::Vector3d(1, 2, 3).normalized()).toRotationMatrix();
  std::vector<std::vector<Eigen::Vector3d>> degenerate(3);
  for (int i = 0; i < 40; ++i) {
    degenerate[0].push_back(tilt * Eigen::Vector3d(rng.Uniform(-1, 1), rng.Uniform(-0.5, 0.5), 0));
    degenerate[1].push_back(tilt * Eigen::Vector3d(rng.Uniform(-1, 1), 0, 0));
    degenerate[2].push_back({0.5, -0.25, 2});
  }
  for (const auto& d : degenerate) {
    const UprightBox u = MinAreaUprightBox(d);
    const OrientedBox o = MinVolumeOrientedBox(d, u);
    EXPECT_LE(o.Volume(), u.Volume() + 1e-12);
    for (const auto& p : d) EXPECT_TRUE(Inside(o, p, 1e-9));
  }
  EXPECT_NEAR(MinVolumeOrientedBox(degenerate[0], MinAreaUprightBox(degenerate[0])).size[2], 0, 1e-6);
  // Fewer than 4 points: the upright box, refitted.
  const std::vector<Eigen::Vector3d> three = {{0, 0, 0}, {1, 0, 0}, {0, 2, 1}};
  const OrientedBox small = MinVolumeOrientedBox(three, MinAreaUprightBox(three));
  for (const auto& p : three) EXPECT_TRUE(Inside(small, p, 1e-12));
}

TEST(InstanceBoxes, GroupsLabelsFiltersAndIsThreadIndependent) {
  Random rng(5);
  std::vector<Eigen::Vector3d> pts;
  std::vector<long long> ins, lab;
  auto add = [&](const std::vector<Eigen::Vector3d>& p, long long i, long long l) {
    for (const auto& x : p) pts.push_back(x), ins.push_back(i), lab.push_back(l);
  };
  add(Cuboid({0, 0, 0}, {1, 1, 1}, Yaw(0.2), 20, rng), 7, 3);   // 28 points, label 3
  add(Cuboid({5, 0, 0}, {2, 1, 1}, Yaw(-0.4), 12, rng), 2, 4);  // 20 points, label 4 ...
  add({{5.1, 0, 0}, {5.2, 0, 0}}, 2, 9);                          // ... and 2 with label 9
  add(Cuboid({9, 9, 9}, {1, 1, 1}, Yaw(0), 0, rng), 0, 5);      // unannotated instance 0
  add(Cuboid({-5, 0, 0}, {1, 1, 1}, Yaw(0), 0, rng), 4, 0);     // label 0
  add({{3, 3, 3}, {3, 3, 4}}, 5, 6);                              // 2 points
  InstanceBoxOptions o;
  o.min_points = 3;
  const InstanceBoxSet s = ComputeInstanceBoxes(pts, ins, lab, o);
  ASSERT_EQ(s.boxes.size(), 2u);
  EXPECT_EQ(s.boxes[0].instance, 2);
  EXPECT_EQ(s.boxes[0].label, 4);
  EXPECT_EQ(s.boxes[0].points, 22u);
  EXPECT_EQ(s.boxes[0].label_points, 20u);
  EXPECT_EQ(s.boxes[1].instance, 7);
  EXPECT_EQ(s.boxes[1].label, 3);
  EXPECT_NEAR(s.boxes[1].upright.yaw, 0.2, 1e-9);
  EXPECT_NEAR(s.boxes[0].upright.yaw, -0.4, 1e-9);
  EXPECT_EQ(s.ignored_points, 8u);
  EXPECT_EQ(s.ignored_label_instances, 1u);
  EXPECT_EQ(s.small_instances, 1u);
  EXPECT_EQ(s.mixed_label_instances, 1u);
  o.threads = 4;
  o.ignore_instance.reset();
  o.ignore_label.reset();
  o.min_points = 1;
  const InstanceBoxSet all4 = ComputeInstanceBoxes(pts, ins, lab, o);
  o.threads = 1;
  const InstanceBoxSet all1 = ComputeInstanceBoxes(pts, ins, lab, o);
  ASSERT_EQ(all4.boxes.size(), 5u);
  for (size_t i = 0; i < 5; ++i) {
    EXPECT_EQ(all4.boxes[i].instance, all1.boxes[i].instance);
    EXPECT_EQ(all4.boxes[i].obb.rotation, all1.boxes[i].obb.rotation);
    EXPECT_EQ(all4.boxes[i].obb.centre, all1.boxes[i].obb.centre);
  }
  // Ties in the label vote go to the smallest label.
  const InstanceBoxSet tie = ComputeInstanceBoxes({{0, 0, 0}, {1, 1, 1}}, {1, 1}, {8, 6}, InstanceBoxOptions{});
  ASSERT_EQ(tie.boxes.size(), 1u);
  EXPECT_EQ(tie.boxes[0].label, 6);
}

// --- CLI ------------------------------------------------------------------------------------

std::vector<double> F8(const fs::path& path, std::vector<size_t> shape) {
  const NpyArray a = ReadNpy(path);
  EXPECT_EQ(a.dtype, NpyDtype::kF8) << path;
  EXPECT_EQ(a.shape, shape) << path;
  return testing::NpyValues<double>(path);
}

// Two yawed cuboids (instances 3 and 1), an unannotated point; ascii with float properties.
void WriteAsciiCloud(const fs::path& path, const std::string& ins_name, const std::string& lab_name) {
  Random rng(9);
  std::ostringstream body;
  body.precision(17);
  int n = 0;
  auto add = [&](const std::vector<Eigen::Vector3d>& p, int ins, int lab) {
    for (const auto& x : p) body << x.x() << " " << x.y() << " " << x.z() << " " << ins << ".0 " << lab << "\n", ++n;
  };
  add(Cuboid({1, 1, 0.5}, {0.6, 0.2, 1.0}, Yaw(0.3), 30, rng), 3, 5);
  add(Cuboid({-1, 0, 0.25}, {0.4, 0.4, 0.5}, Yaw(0), 30, rng), 1, 7);
  add({{10, 10, 10}}, 0, 0);
  WriteFileAtomic(path, "ply\nformat ascii 1.0\nelement vertex " + std::to_string(n) +
                            "\nproperty float64 x\nproperty float64 y\nproperty float64 z\nproperty float " +
                            ins_name + "\nproperty float " + lab_name + "\nend_header\n" + body.str());
}

TEST(BoxesCli, AsciiPlyWritesJsonAndNpyWithTheKnownBoxes) {
  TempDir dir;
  WriteAsciiCloud(dir / "room.ply", "instance", "label");
  const auto r = RunGtforge("boxes " + Q(dir / "room.ply") + " -o " + Q(dir / "out") + " -q -j 2");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  EXPECT_NE(r.output.find("2 instance box(es); skipped 1 point(s)"), std::string::npos) << r.output;
  EXPECT_EQ(testing::CountFiles(dir / "out"), 5);  // 4 box files and the manifest
  const std::vector<double> aabb = F8(dir / "out" / "room_aabb.npy", {2, 7});
  const std::vector<double> up = F8(dir / "out" / "room_upright.npy", {2, 8});
  const std::vector<double> obb = F8(dir / "out" / "room_obb.npy", {2, 15});
  // Row 0: instance 1, an axis-aligned cube 0.4 x 0.4 x 0.5 at (-1, 0, 0.25), label 7.
  const std::vector<double> want0 = {-1, 0, 0.25, 0.4, 0.4, 0.5, 7};
  for (int k = 0; k < 7; ++k) EXPECT_NEAR(aabb[k], want0[k], 1e-12) << k;
  // Row 1: instance 3, yaw 0.3, 0.6 x 0.2 x 1.0 at (1, 1, 0.5), label 5.
  const std::vector<double> want_up = {1, 1, 0.5, 0.6, 0.2, 1.0, 0.3, 5};
  for (int k = 0; k < 8; ++k) EXPECT_NEAR(up[8 + k], want_up[k], 1e-9) << k;
  EXPECT_NEAR(aabb[7 + 3], 0.6 * std::cos(0.3) + 0.2 * std::sin(0.3), 1e-12);
  EXPECT_EQ(aabb[7 + 6], 5);
  // Oriented box of instance 3: sizes sorted (1.0, 0.6, 0.2), first axis +z.
  for (int k = 0; k < 3; ++k) EXPECT_NEAR(obb[15 + 3 + k], (std::vector<double>{1.0, 0.6, 0.2})[k], 1e-6);
  EXPECT_NEAR(std::abs(obb[15 + 6 + 6]), 1.0, 1e-6);  // R(2,0)
  const nlohmann::json j = nlohmann::json::parse(ReadFileBytes(dir / "out" / "room_boxes.json"));
  ASSERT_EQ(j.at("instances").size(), 2u);
  EXPECT_EQ(j["instances"][1]["instance"], 3);
  EXPECT_EQ(j["instances"][1]["label"], 5);
  EXPECT_EQ(j["instances"][1]["points"], 38);
  EXPECT_NEAR(j["instances"][1]["upright"]["yaw"].get<double>(), 0.3, 1e-9);
  EXPECT_EQ(j["instances"][1]["obb"]["rotation"].size(), 9u);
  EXPECT_EQ(j["instances"][0]["aabb"]["size"][2].get<double>(), 0.5);

  // numpy reads the npy files with these shapes and the rows agree with the JSON.
  const std::string py =
      "import numpy as np,json,sys\n"
      "d=sys.argv[1]; j=json.load(open(d+'/room_boxes.json'))['instances']\n"
      "a=np.load(d+'/room_aabb.npy'); u=np.load(d+'/room_upright.npy'); o=np.load(d+'/room_obb.npy')\n"
      "assert a.dtype==np.float64 and a.shape==(2,7) and u.shape==(2,8) and o.shape==(2,15)\n"
      "for i,r in enumerate(j):\n"
      "  assert np.allclose(a[i,:3],r['aabb']['centre']) and a[i,6]==r['label']\n"
      "  assert np.isclose(u[i,6],r['upright']['yaw'])\n"
      "  R=o[i,6:].reshape(3,3); assert np.allclose(R.T@R,np.eye(3)) and np.isclose(np.linalg.det(R),1)\n";
  WriteFileAtomic(dir / "check.py", py);
  EXPECT_EQ(std::system(("/usr/bin/python3 " + Q(dir / "check.py") + " " + Q(dir / "out")).c_str()), 0);

  // Existing output needs --overwrite.
  auto again = RunGtforge("boxes " + Q(dir / "room.ply") + " -o " + Q(dir / "out") + " -q");
  EXPECT_EQ(again.exit_code, 1) << again.output;
  EXPECT_NE(again.output.find("--overwrite"), std::string::npos) << again.output;
  again = RunGtforge("boxes " + Q(dir / "room.ply") + " -o " + Q(dir / "out") + " -q --overwrite --keep-all");
  EXPECT_EQ(again.exit_code, 0) << again.output;
  EXPECT_EQ(F8(dir / "out" / "room_aabb.npy", {3, 7})[7 * 0 + 6], 0);  // instance 0 kept, label 0
}

TEST(BoxesCli, BinaryPlyWithIntegerPropertiesOfOtherNames) {
  TempDir dir;
  // Binary little endian: float x y z, int32 inst, ushort cls; one cube of 8 corners, instance 4.
  std::string body;
  for (int c = 0; c < 8; ++c) {
    const float p[3] = {c & 1 ? 2.f : 1.f, c & 2 ? 1.5f : 0.5f, c & 4 ? 3.f : 0.f};
    const int32_t ins = 4;
    const uint16_t cls = 12;
    body.append(reinterpret_cast<const char*>(p), 12);
    body.append(reinterpret_cast<const char*>(&ins), 4);
    body.append(reinterpret_cast<const char*>(&cls), 2);
  }
  WriteFileAtomic(dir / "c.ply", "ply\nformat binary_little_endian 1.0\nelement vertex 8\nproperty float x\n"
                                 "property float y\nproperty float z\nproperty int inst\nproperty ushort cls\n"
                                 "end_header\n" + body);
  const auto r = RunGtforge("boxes " + Q(dir / "c.ply") + " --instance-property inst --label-property cls -o " +
                            Q(dir / "o") + " -q");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  EXPECT_EQ(F8(dir / "o" / "c_aabb.npy", {1, 7}), (std::vector<double>{1.5, 1, 1.5, 1, 1, 3, 12}));
  EXPECT_EQ(F8(dir / "o" / "c_upright.npy", {1, 8}), (std::vector<double>{1.5, 1, 1.5, 1, 1, 3, 0, 12}));
}

TEST(BoxesCli, BadInputGivesOneLineAndWritesNothing) {
  TempDir dir;
  WriteAsciiCloud(dir / "a.ply", "instance_id", "class");
  // Missing property: the message names it and lists the properties there are.
  auto r = RunGtforge("boxes " + Q(dir / "a.ply") + " -o " + Q(dir / "o") + " -q");
  EXPECT_EQ(r.exit_code, 1) << r.output;
  EXPECT_NE(r.output.find("no instance property 'instance' (vertex properties: class, instance_id, x, y, z)"),
            std::string::npos) << r.output;
  EXPECT_FALSE(fs::exists(dir / "o"));
  // A good input followed by a bad one: nothing written for either.
  WriteAsciiCloud(dir / "b.ply", "instance", "label");
  WriteFileAtomic(dir / "frac.ply", "ply\nformat ascii 1.0\nelement vertex 2\nproperty float x\nproperty float y\n"
                                    "property float z\nproperty float instance\nproperty int label\nend_header\n"
                                    "0 0 0 1 1\n1 1 1 1.5 1\n");
  r = RunGtforge("boxes " + Q(dir / "b.ply") + " " + Q(dir / "frac.ply") + " -o " + Q(dir / "o") + " -q");
  EXPECT_EQ(r.exit_code, 1) << r.output;
  EXPECT_NE(r.output.find("frac.ply: vertex 1: property 'instance' = 1.5 is not an integer"), std::string::npos)
      << r.output;
  EXPECT_FALSE(fs::exists(dir / "o"));
  // Nothing to box: every point unannotated, or too few points.
  WriteFileAtomic(dir / "none.ply", "ply\nformat ascii 1.0\nelement vertex 2\nproperty float x\nproperty float y\n"
                                    "property float z\nproperty int instance\nproperty int label\nend_header\n"
                                    "0 0 0 0 1\n1 1 1 0 1\n");
  r = RunGtforge("boxes " + Q(dir / "none.ply") + " -o " + Q(dir / "o") + " -q");
  EXPECT_EQ(r.exit_code, 1) << r.output;
  EXPECT_NE(r.output.find("none.ply: no instance left to box (2 points, 2 of them of the ignored instance id"),
            std::string::npos) << r.output;
  r = RunGtforge("boxes " + Q(dir / "b.ply") + " -o " + Q(dir / "o") + " -q --min-points 100");
  EXPECT_EQ(r.exit_code, 1) << r.output;
  EXPECT_NE(r.output.find("2 with fewer than 100 points"), std::string::npos) << r.output;
  WriteFileAtomic(dir / "empty.ply", "ply\nformat ascii 1.0\nelement vertex 0\nproperty float x\nend_header\n");
  r = RunGtforge("boxes " + Q(dir / "empty.ply") + " -o " + Q(dir / "o") + " -q");
  EXPECT_EQ(r.exit_code, 1) << r.output;
  EXPECT_NE(r.output.find("empty.ply: the vertex element is empty"), std::string::npos) << r.output;
  r = RunGtforge("boxes " + Q(dir / "missing.ply") + " -o " + Q(dir / "o") + " -q");
  EXPECT_EQ(r.exit_code, 1) << r.output;
  EXPECT_NE(r.output.find("missing.ply: no such file or folder"), std::string::npos) << r.output;
  // The same name twice.
  fs::create_directories(dir / "sub");
  fs::copy_file(dir / "b.ply", dir / "sub" / "b.ply");
  r = RunGtforge("boxes " + Q(dir / "b.ply") + " " + Q(dir / "sub" / "b.ply") + " -o " + Q(dir / "o") + " -q");
  EXPECT_EQ(r.exit_code, 1) << r.output;
  EXPECT_FALSE(fs::exists(dir / "o"));
  // Usage errors exit 2.
  EXPECT_EQ(RunGtforge("boxes " + Q(dir / "b.ply") + " -q").exit_code, 2);
  EXPECT_EQ(RunGtforge("boxes " + Q(dir / "b.ply") + " -o x --scannet-frame up").exit_code, 2);
}

TEST(BoxesCli, ScannetSampleGivesTheAxisAlignedBoxesOfScannetExport) {
  TempDir dir;
  const fs::path scan = testing::SourceDir() / "samples" / "scannet" / "scene0000_00";
  auto r = RunGtforge("scannet export " + Q(scan) + " -o " + Q(dir / "exp") + " --layout mmdet3d -q");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  for (const std::string frame : {"aligned", "raw"}) {
    r = RunGtforge("boxes " + Q(scan) + " -o " + Q(dir / frame) + " -q --scannet-frame " + frame);
    ASSERT_EQ(r.exit_code, 0) << r.output;
    const std::vector<double> want =
        F8(dir / "exp" / (frame == "aligned" ? "scene0000_00_aligned_bbox.npy" : "scene0000_00_unaligned_bbox.npy"), {3, 7});
    // All four objects are boxed (the wall too); export keeps the 18 detection classes only.
    const std::vector<double> got = F8(dir / frame / "scene0000_00_aabb.npy", {4, 7});
    std::vector<double> det;
    for (size_t row = 0; row < 4; ++row)
      if (ScanNetDetClassFromNyu40(static_cast<int>(got[row * 7 + 6])) >= 0)
        det.insert(det.end(), got.begin() + row * 7, got.begin() + row * 7 + 7);
    ASSERT_EQ(det.size(), want.size()) << frame;
    for (size_t k = 0; k < want.size(); ++k) EXPECT_NEAR(det[k], want[k], 1e-6) << frame << " " << k;
    const nlohmann::json j = nlohmann::json::parse(ReadFileBytes(dir / frame / "scene0000_00_boxes.json"));
    ASSERT_EQ(j["instances"].size(), 4u);
    EXPECT_EQ(j["instances"][0]["instance"], 1);
    EXPECT_EQ(j["instances"][0]["raw_label"], "chair");
    EXPECT_EQ(j["instances"][2]["raw_label"], "wall");
    EXPECT_EQ(j["instances"][2]["label"], 1);
  }
}

}  // namespace
}  // namespace gtforge
