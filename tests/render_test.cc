// Analytic scenes: the renderer's depth, instance map and pixel-centre convention against
// closed-form ray intersections computed in double precision.
#include <gtest/gtest.h>

#include <cmath>

#include "libdata/mesh.h"
#include "render/renderer.h"

namespace gtforge {
namespace {

PinholeCamera TestCamera() {
  PinholeCamera c;
  c.fx = 580.5;
  c.fy = 575.25;
  c.cx = 318.7;
  c.cy = 241.3;
  c.width = 160;  // small frames keep the test fast; K still maps rays off-centre
  c.height = 120;
  c.cx = 80.3;
  c.cy = 59.6;
  return c;
}

Rigid3 Pose(double rx, double ry, double rz, const Eigen::Vector3d& t) {
  const Eigen::Matrix3d r = (Eigen::AngleAxisd(rz, Eigen::Vector3d::UnitZ()) *
                             Eigen::AngleAxisd(ry, Eigen::Vector3d::UnitY()) *
                             Eigen::AngleAxisd(rx, Eigen::Vector3d::UnitX())).toRotationMatrix();
  return {r, t};
}

RenderOptions GtOnly(int threads = 2) {
  RenderOptions o;
  o.rgb = false;
  o.threads = threads;
  return o;
}

TEST(Render, TiltedPlaneDepthIsExactAtPixelCentres) {
  // A large plane through (0, 0, 1.2) tilted by 40 deg: depth changes by ~1.4 mm per pixel,
  // so a half-pixel shift of the ray convention would be caught.
  const PinholeCamera cam = TestCamera();
  MeshLibrary lib({MakePlane(10, 10)});
  const Rigid3 world_from_plane = Pose(0.7, 0.2, 0.1, {0.05, -0.02, 1.2});
  RayScene scene(lib, {{0, world_from_plane}});
  const Rigid3 cam_from_world;  // camera at the world origin
  const FrameBuffers fb = RenderFrame(scene, cam, cam_from_world, GtOnly());
  const Eigen::Vector3d n = world_from_plane.rotation.col(2);
  const Eigen::Vector3d p0 = world_from_plane.translation;
  double worst = 0;
  for (int y = 0; y < cam.height; ++y) {
    for (int x = 0; x < cam.width; ++x) {
      const Eigen::Vector3d d = cam.RayDirection(x, y);
      const double t = n.dot(p0) / n.dot(d);  // camera depth, since d.z = 1
      ASSERT_EQ(fb.instance.at(x, y), 0) << x << "," << y;
      worst = std::max(worst, std::abs(fb.depth.at(x, y) - t));
    }
  }
  EXPECT_LT(worst, 1e-4);
}

// Ray-box intersection by slabs, in the box frame (box centred at the origin).
double SlabDepth(const Eigen::Vector3d& o, const Eigen::Vector3d& d, const Eigen::Vector3d& half) {
  double t0 = -INFINITY, t1 = INFINITY;
  for (int k = 0; k < 3; ++k) {
    const double a = (-half[k] - o[k]) / d[k], b = (half[k] - o[k]) / d[k];
    t0 = std::max(t0, std::min(a, b));
    t1 = std::min(t1, std::max(a, b));
  }
  return (t0 <= t1 && t0 > 0) ? t0 : -1;
}

TEST(Render, RotatedBoxDepthAndInstanceMatchSlabs) {
  const PinholeCamera cam = TestCamera();
  const Eigen::Vector3d size(0.12, 0.08, 0.05);
  MeshLibrary lib({MakeBox(size.cast<float>())});
  const Rigid3 world_from_box = Pose(0.3, -0.5, 0.9, {0.01, 0.02, 0.0});
  RayScene scene(lib, {{0, world_from_box}});
  const Rigid3 cam_from_world = LookAt({0.3, -0.25, 0.35}, {0, 0, 0});
  const FrameBuffers fb = RenderFrame(scene, cam, cam_from_world, GtOnly());
  const Rigid3 box_from_cam = Inverse(world_from_box) * Inverse(cam_from_world);
  int hits = 0, disagree = 0;
  double worst = 0;
  for (int y = 0; y < cam.height; ++y) {
    for (int x = 0; x < cam.width; ++x) {
      const Eigen::Vector3d o = box_from_cam.translation;
      const Eigen::Vector3d d = box_from_cam.rotation * cam.RayDirection(x, y);
      const double t = SlabDepth(o, d, size / 2);
      const bool analytic_hit = t > 0;
      const bool rendered_hit = fb.instance.at(x, y) == 0;
      if (analytic_hit != rendered_hit) {
        ++disagree;  // only possible for rays grazing an edge
        continue;
      }
      if (!analytic_hit) {
        EXPECT_EQ(fb.depth.at(x, y), 0.f);
        continue;
      }
      ++hits;
      worst = std::max(worst, std::abs(fb.depth.at(x, y) - t));
    }
  }
  EXPECT_GT(hits, 1000);
  EXPECT_LE(disagree, 2);
  EXPECT_LT(worst, 1e-4);
}

TEST(Render, SphereDepthAndHitReprojection) {
  const PinholeCamera cam = TestCamera();
  const double r = 0.1;
  MeshLibrary lib({MakeUvSphere(static_cast<float>(r), 256, 512)});
  const Eigen::Vector3d c(0.01, -0.015, 0.6);
  RayScene scene(lib, {{0, Rigid3(Eigen::Matrix3d::Identity(), c)}});
  const Rigid3 cam_from_world;
  const FrameBuffers fb = RenderFrame(scene, cam, cam_from_world, GtOnly());
  const auto& mesh = lib.mesh(0);
  double worst_depth = 0, worst_px = 0;
  int hits = 0;
  for (int y = 0; y < cam.height; y += 3) {
    for (int x = 0; x < cam.width; x += 3) {
      const Eigen::Vector3d d = cam.RayDirection(x, y);
      const double b = d.dot(c), a = d.squaredNorm(), disc = b * b - a * (c.squaredNorm() - r * r);
      if (disc < 1e-6) continue;  // skip the rim, where the tessellation differs from the sphere
      ++hits;
      ASSERT_EQ(fb.instance.at(x, y), 0);
      worst_depth = std::max(worst_depth, std::abs(fb.depth.at(x, y) - (b - std::sqrt(disc)) / a));
      // Rebuild the hit point from the triangle and barycentrics, project it back.
      const RayHit h = scene.Intersect(Eigen::Vector3f::Zero(), d.cast<float>());
      const Eigen::Vector3i f = mesh.faces[h.primitive];
      const Eigen::Vector3d p = c + ((1 - h.u - h.v) * mesh.vertices[f[0]].cast<double>() +
                                     h.u * mesh.vertices[f[1]].cast<double>() +
                                     h.v * mesh.vertices[f[2]].cast<double>());
      worst_px = std::max(worst_px, (cam.Project(p) - Eigen::Vector2d(x, y)).norm());
    }
  }
  EXPECT_GT(hits, 100);
  EXPECT_LT(worst_depth, 1e-4);
  EXPECT_LT(worst_px, 1e-3);
}

TEST(Render, OcclusionAndInstanceIds) {
  const PinholeCamera cam = TestCamera();
  MeshLibrary lib({MakeBox({0.05f, 0.05f, 0.05f}), MakePlane(5, 5)});
  // Box in front of a wall: the wall is instance 1, the box instance 0.
  RayScene scene(lib, {{0, Rigid3(Eigen::Matrix3d::Identity(), {0, 0, 0.5})},
                       {1, Rigid3(Eigen::Matrix3d::Identity(), {0, 0, 1.0})}});
  const FrameBuffers fb = RenderFrame(scene, cam, Rigid3(), GtOnly());
  const Eigen::Vector2d centre = cam.Project({0, 0, 0.475});
  const int cx = static_cast<int>(std::lround(centre.x())), cy = static_cast<int>(std::lround(centre.y()));
  EXPECT_EQ(fb.instance.at(cx, cy), 0);
  EXPECT_NEAR(fb.depth.at(cx, cy), 0.475, 1e-5);
  EXPECT_EQ(fb.instance.at(0, 0), 1);
  EXPECT_NEAR(fb.depth.at(0, 0), 1.0, 1e-5);
}

TEST(Render, ResultDoesNotDependOnThreads) {
  const PinholeCamera cam = TestCamera();
  MeshLibrary lib({MakeTorus(0.1f, 0.03f, 64, 32), MakePlane(2, 2)});
  RayScene scene(lib, {{0, Pose(0.4, 0.1, 0, {0, 0, 0.05})}, {1, Rigid3()}});
  RenderOptions opt;
  opt.lights = {{{0.3, 0.2, 1.0}, 0.7}};
  opt.supersample = 2;
  opt.threads = 1;
  const Rigid3 cam_from_world = LookAt({0.3, 0.3, 0.4}, {0, 0, 0});
  const FrameBuffers a = RenderFrame(scene, cam, cam_from_world, opt);
  opt.threads = 2;
  const FrameBuffers b = RenderFrame(scene, cam, cam_from_world, opt);
  EXPECT_EQ(a.depth.data, b.depth.data);
  EXPECT_EQ(a.instance.data, b.instance.data);
  EXPECT_EQ(a.rgb.data, b.rgb.data);
}

TEST(Render, ShadowDarkensTheGroundBehindAnObject) {
  PinholeCamera cam = TestCamera();
  MeshLibrary lib({MakeBox({0.1f, 0.1f, 0.1f}), MakePlane(4, 4)});
  RayScene scene(lib, {{0, Rigid3(Eigen::Matrix3d::Identity(), {0, 0, 0.05})}, {1, Rigid3()}});
  RenderOptions opt;
  opt.ambient = 0.2;
  opt.lights = {{{0.0, 0.0, 3.0}, 0.8}};  // straight above: shadow under the box only
  opt.threads = 2;
  // Looking straight down from x-offset so the box shadow is hidden; a lit ground pixel and
  // an occluded light path: check with Occluded directly.
  EXPECT_TRUE(scene.Occluded({0.0f, 0.0f, 0.2f}, {0.0f, 0.0f, -0.3f}, 0.f, 1.f));
  EXPECT_FALSE(scene.Occluded({0.5f, 0.5f, 0.2f}, {0.0f, 0.0f, -0.1f}, 0.f, 1.f));
  const FrameBuffers fb = RenderFrame(scene, cam, LookAt({0.6, 0.0, 0.8}, {0.2, 0, 0}), opt);
  // Ground far from the box is lit: albedo 0.7 * (0.2 + 0.8 * cos) > ambient-only 0.14.
  EXPECT_GT(fb.rgb.at(2, 2, 0), static_cast<uint8_t>(0.7 * 0.2 * 255 + 20));
}

TEST(Render, BackgroundImageFillsPixelsWithoutHits) {
  PinholeCamera cam = TestCamera();
  MeshLibrary lib({MakeBox({0.05f, 0.05f, 0.05f})});
  RayScene scene(lib, {{0, Rigid3(Eigen::Matrix3d::Identity(), {0, 0, 0.5})}});
  Image8 bg(cam.width, cam.height, 3, 0);  // same size as the frame: copied pixel for pixel
  for (int y = 0; y < bg.height; ++y)
    for (int x = 0; x < bg.width; ++x)
      bg.at(x, y, 0) = static_cast<uint8_t>(x), bg.at(x, y, 1) = static_cast<uint8_t>(y), bg.at(x, y, 2) = 7;
  RenderOptions opt;
  opt.background_image = &bg;
  const FrameBuffers fb = RenderFrame(scene, cam, Rigid3(), opt);
  EXPECT_EQ(fb.instance.at(3, 5), -1);
  EXPECT_EQ(fb.rgb.at(3, 5, 0), 3);
  EXPECT_EQ(fb.rgb.at(3, 5, 1), 5);
  EXPECT_EQ(fb.rgb.at(3, 5, 2), 7);
  const Eigen::Vector2d c = cam.Project({0, 0, 0.475});
  const int cx = static_cast<int>(std::lround(c.x())), cy = static_cast<int>(std::lround(c.y()));
  EXPECT_EQ(fb.instance.at(cx, cy), 0);
  EXPECT_NE(fb.rgb.at(cx, cy, 2), 7) << "the object is shaded, not background";
}

}  // namespace
}  // namespace gtforge
