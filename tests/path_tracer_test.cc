// The path tracer against closed forms: white furnaces (a closed diffuse or metal sphere in a
// uniform environment returns the environment's radiance, never more), a Lambert plane under
// point, spot and quad lights against analytic irradiance, a mirror reflecting known
// environment texels, environment importance sampling against the map's integral, the
// 1/sqrt(spp) convergence of the error and byte-identical images for any thread count.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <vector>

#include "libdata/mesh.h"
#include "render/denoise.h"
#include "render/path_tracer.h"
#include "render/sensor_noise.h"
#include "render/renderer.h"

namespace gtforge {
namespace {

constexpr double kPiD = M_PI;

PathTraceOptions Options(int spp, int threads = 2) {
  PathTraceOptions o;
  o.spp = spp;
  o.threads = threads;
  o.clamp = 0;
  o.seed = 7;
  return o;
}

InstanceMaterial Material(const Eigen::Vector3f& color, float roughness, float metallic, float specular) {
  InstanceMaterial m;
  m.base_color = color;
  m.roughness = roughness;
  m.metallic = metallic;
  m.specular = specular;
  return m;
}

struct FurnaceStats {
  double mean = 0, max_pixel = 0, standard_error = 0;
  int pixels = 0;
  std::vector<double> mu;  // cosine between the view ray and the normal, per counted pixel
};

// Directional albedo of single-scattering GGX with F = 1 and height-correlated Smith G2,
// integral of D G2 / (4 mu_o mu_i) mu_i over the hemisphere by midpoint quadrature: an
// independent check of the BSDF's sampling, pdf and MIS (which never see this formula).
double GgxAlbedo(double mu, double alpha) {
  const int n = 256;
  const double a2 = alpha * alpha;
  const auto lambda = [&](double c) { return 0.5 * (-1 + std::sqrt(1 + a2 * (1 - c * c) / (c * c))); };
  const Eigen::Vector3d wo(std::sqrt(1 - mu * mu), 0, mu);
  double sum = 0;
  for (int i = 0; i < n; ++i) {
    const double th = (i + 0.5) / n * kPiD / 2;
    for (int j = 0; j < 2 * n; ++j) {
      const double ph = (j + 0.5) / (2 * n) * 2 * kPiD;
      const Eigen::Vector3d wi(std::sin(th) * std::cos(ph), std::sin(th) * std::sin(ph), std::cos(th));
      const Eigen::Vector3d h = (wi + wo).normalized();
      const double d = h.z() * h.z() * (a2 - 1) + 1, D = a2 / (kPiD * d * d);
      const double g2 = 1 / (1 + lambda(mu) + lambda(wi.z()));
      sum += D * g2 / (4 * mu) * std::sin(th) * (kPiD / 2 / n) * (kPiD / n);
    }
  }
  return sum;
}

// Mean of GgxAlbedo over the furnace's pixels (tabulated in mu, linear interpolation).
double ExpectedMetalFurnace(const FurnaceStats& s, double alpha) {
  const int m = 36;
  std::vector<double> table;
  for (int i = 0; i <= m; ++i) table.push_back(GgxAlbedo(0.28 + 0.72 * i / m, alpha));
  double sum = 0;
  for (double mu : s.mu) {
    const double x = std::clamp((mu - 0.28) / 0.72 * m, 0.0, double(m) - 1e-9);
    const int i = static_cast<int>(x);
    sum += table[i] + (x - i) * (table[i + 1] - table[i]);
  }
  return sum / s.mu.size();
}

// A closed sphere filling the middle of the frame inside a uniform environment of radiance 1;
// statistics over the pixels whose surface faces the camera (cos > 0.3, away from the silhouette).
FurnaceStats Furnace(const InstanceMaterial& material, int spp) {
  const float radius = 0.5f;
  MeshLibrary lib({MakeUvSphere(radius, 96, 192)});
  RayScene scene(lib, {{0, Rigid3()}});
  const PinholeCamera cam = PinholeCamera::FromHorizontalFov(40 * kPiD / 180, 48, 48);
  const Eigen::Vector3d eye(0.3, -1.6, 0.5);
  const Rigid3 pose = LookAt(eye, Eigen::Vector3d::Zero());
  const Environment env(Eigen::Vector3f::Ones());
  PathTraceOptions o = Options(spp);
  o.environment = &env;
  o.max_bounces = 16;
  o.materials = {material};
  const PathTraceResult r = PathTraceFrame(scene, cam, pose, o);
  FurnaceStats s;
  double sum2 = 0;
  const Rigid3 world_from_cam = Inverse(pose);
  for (int y = 0; y < cam.height; ++y) {
    for (int x = 0; x < cam.width; ++x) {
      const Eigen::Vector3d d = (world_from_cam.rotation * cam.RayDirection(x, y)).normalized();
      const double b = eye.dot(d), c = eye.squaredNorm() - radius * radius, disc = b * b - c;
      if (disc <= 0) continue;
      const Eigen::Vector3d n = (eye + (-b - std::sqrt(disc)) * d).normalized();
      if (-n.dot(d) < 0.3) continue;
      s.mu.push_back(std::min(1.0, -n.dot(d)));
      for (int k = 0; k < 3; ++k) {
        const double v = r.radiance.at(x, y, k);
        s.mean += v;
        sum2 += v * v;
        s.max_pixel = std::max(s.max_pixel, v);
        ++s.pixels;
      }
    }
  }
  s.mean /= s.pixels;
  s.standard_error = std::sqrt(std::max(0.0, sum2 / s.pixels - s.mean * s.mean) / s.pixels);
  return s;
}


TEST(PathTracer, WhiteFurnaceLambertSphereReturnsTheEnvironment) {
  const FurnaceStats s = Furnace(Material({1, 1, 1}, 0.5f, 0, 0), 16);
  ASSERT_GT(s.pixels, 1000);
  EXPECT_NEAR(s.mean, 1.0, 4 * s.standard_error + 2e-3) << "standard error " << s.standard_error;
}

TEST(PathTracer, WhiteFurnaceRoughMetalAndDielectricNeverCreateEnergy) {
  // White metal (F = 1): the image is the single-scattering GGX albedo, below 1 (0.84-0.92 at
  // roughness 0.5, 0.3-0.56 at roughness 1), computed here by quadrature.
  for (const float roughness : {0.5f, 1.0f}) {
    const FurnaceStats metal = Furnace(Material({1, 1, 1}, roughness, 1, 0.5f), 16);
    const double expected = ExpectedMetalFurnace(metal, roughness * roughness);
    EXPECT_LT(expected, 0.95);
    EXPECT_NEAR(metal.mean, expected, 4 * metal.standard_error + 0.01) << "roughness " << roughness;
  }
  // Dielectric coat over a white base: never above the environment, little lost.
  for (const float roughness : {0.05f, 0.3f, 0.8f}) {
    const FurnaceStats plastic = Furnace(Material({1, 1, 1}, roughness, 0, 1.0f), 16);
    EXPECT_LT(plastic.mean, 1.0 + 3 * plastic.standard_error) << "roughness " << roughness;
    EXPECT_GT(plastic.mean, 0.8) << "roughness " << roughness;
  }
  const FurnaceStats grey = Furnace(Material({0.5f, 0.5f, 0.5f}, 0.5f, 0, 0), 16);
  // Albedo 0.5 on a convex body: exactly 0.5 of the environment.
  EXPECT_NEAR(grey.mean, 0.5, 4 * grey.standard_error + 2e-3);
}

// A Lambert plane z = 0 (albedo 0.5, no specular) seen from straight above.
struct PlaneView {
  explicit PlaneView(double fov_deg) : cam(PinholeCamera::FromHorizontalFov(fov_deg * kPiD / 180, 40, 30)) {}
  MeshLibrary lib{{MakePlane(6, 6)}};
  RayScene scene{lib, {{0, Rigid3()}}};
  PinholeCamera cam;
  Eigen::Vector3d eye{0.05, -0.03, 1.5};
  Rigid3 pose = LookAt(eye, Eigen::Vector3d(0.05, -0.03, 0), Eigen::Vector3d::UnitY());
  // The world point on the plane seen at the centre of pixel (x, y).
  Eigen::Vector3d PointAt(int x, int y) const {
    const Eigen::Vector3d d = Inverse(pose).rotation * cam.RayDirection(x, y);
    return eye + (-eye.z() / d.z()) * d;
  }
  PathTraceResult Render(std::vector<PathLight> lights, int spp, int bounces = 0) const {
    PathTraceOptions o = Options(spp);
    o.lights = std::move(lights);
    o.max_bounces = bounces;
    o.materials = {Material({0.5f, 0.5f, 0.5f}, 0.5f, 0, 0)};
    return PathTraceFrame(scene, cam, pose, o);
  }
};

TEST(PathTracer, LambertPlaneUnderPointAndSpotLightMatchesAnalyticIrradiance) {
  const PlaneView view(70);
  PathLight point;
  point.position = {0.3f, -0.2f, 1.0f};
  point.radiance = {2.0f, 1.0f, 0.5f};
  PathLight spot;
  spot.type = PathLight::Type::kSpot;
  spot.position = {-0.2f, 0.1f, 0.8f};
  spot.radiance = {1, 1, 1};
  spot.direction = {0, 0, -1};
  spot.cos_cone = spot.cos_falloff_start = static_cast<float>(std::cos(25 * kPiD / 180));
  // 64 jittered samples: the radiance varies ~10% over a 5 cm pixel, its mean hardly.
  const PathTraceResult r = view.Render({point, spot}, 64);
  double worst = 0, mean_err = 0;
  int lit_by_spot = 0, dark_outside = 0, values = 0;
  for (int y = 0; y < view.cam.height; ++y) {
    for (int x = 0; x < view.cam.width; ++x) {
      const Eigen::Vector3d p = view.PointAt(x, y);
      const Eigen::Vector3d to_point = point.position.cast<double>() - p;
      const double e_point = to_point.z() / to_point.norm() / to_point.squaredNorm();  // cos / r^2
      const Eigen::Vector3d to_spot = spot.position.cast<double>() - p;
      const double cos_axis = to_spot.z() / to_spot.norm();
      const bool in_cone = cos_axis > spot.cos_cone;
      if (std::abs(cos_axis - spot.cos_cone) < 0.03) continue;  // the cone's edge crosses the pixel
      const double e_spot = in_cone ? cos_axis / to_spot.squaredNorm() : 0.0;
      lit_by_spot += in_cone;
      dark_outside += !in_cone;
      for (int k = 0; k < 3; ++k) {
        const double expected = 0.5 / kPiD * (point.radiance[k] * e_point + e_spot);
        const double err = std::abs(r.radiance.at(x, y, k) - expected) / expected;
        EXPECT_LT(err, 0.015) << "pixel " << x << ", " << y << " channel " << k;
        worst = std::max(worst, err);
        mean_err += err;
        ++values;
      }
    }
  }
  EXPECT_GT(lit_by_spot, 50);
  EXPECT_GT(dark_outside, 50);
  // Only the jittered average over a pixel's footprint differs from the centre value.
  EXPECT_LT(worst, 0.015);
  EXPECT_LT(mean_err / values, 0.003);
}

// Form factor from a point to a parallel rectangle [0, a] x [0, b] whose corner is right above
// it at height c (Howell's catalogue, B-3); four of them make a centred rectangle.
double CornerFormFactor(double a, double b, double c) {
  const double x = a / c, y = b / c;
  return 1 / (2 * kPiD) * (x / std::sqrt(1 + x * x) * std::atan(y / std::sqrt(1 + x * x)) +
                          y / std::sqrt(1 + y * y) * std::atan(x / std::sqrt(1 + y * y)));
}

TEST(PathTracer, QuadLightAboveLambertPlaneMatchesTheFormFactor) {
  const PlaneView view(10);  // 6.6 mm pixels
  PathLight quad;
  quad.type = PathLight::Type::kQuad;
  quad.position = {0.05f, -0.03f, 0.4f};  // above the image centre
  quad.direction = {0, 0, -1};
  quad.size = {0.5f, 0.5f};
  quad.radiance = {3, 3, 3};
  const PathTraceResult r = view.Render({quad}, 256);
  // Irradiance E = pi L F at the point under the centre; radiance = albedo / pi * E.
  const double f = 4 * CornerFormFactor(0.25, 0.25, 0.4);
  const double expected = 0.5 * 3 * f;
  // Pixels within 2 cm of the axis (irradiance there is within 0.2% of the axis value).
  double sum = 0;
  int n = 0;
  for (int y = 0; y < view.cam.height; ++y) {
    for (int x = 0; x < view.cam.width; ++x) {
      const Eigen::Vector3d p = view.PointAt(x, y);
      if ((p.head<2>() - Eigen::Vector2d(0.05, -0.03)).norm() > 0.02) continue;
      sum += r.radiance.at(x, y, 1);
      ++n;
    }
  }
  ASSERT_GT(n, 0);
  EXPECT_NEAR(sum / n, expected, 0.02 * expected);
}

TEST(PathTracer, MirrorReflectsTheEnvironmentTexel) {
  // A 6 x 3 map of distinct texels; a smooth metal plane (F0 = 1) reflects each camera ray.
  ImageF map(6, 3, 3);
  for (int y = 0; y < 3; ++y)
    for (int x = 0; x < 6; ++x)
      for (int k = 0; k < 3; ++k) map.at(x, y, k) = 0.1f + 0.15f * x + 0.3f * y + 0.05f * k;
  const Environment env(map, 1.0f, 0.0f);
  MeshLibrary lib({MakePlane(40, 40)});
  RayScene scene(lib, {{0, Rigid3()}});
  const PinholeCamera cam = PinholeCamera::FromHorizontalFov(50 * kPiD / 180, 32, 24);
  const Eigen::Vector3d eye(0.1, -1, 0.8);
  const Rigid3 pose = LookAt(eye, Eigen::Vector3d::Zero());
  PathTraceOptions o = Options(4);
  o.environment = &env;
  o.max_bounces = 2;
  o.materials = {Material({1, 1, 1}, 0, 1, 0.5f)};
  const PathTraceResult r = PathTraceFrame(scene, cam, pose, o);
  const Rigid3 world_from_cam = Inverse(pose);
  const auto texel = [](const Eigen::Vector3d& dir) {  // the map's convention: u from +x towards +y
    double u = std::atan2(dir.y(), dir.x()) / (2 * kPiD);
    u -= std::floor(u);
    const double v = std::acos(dir.z()) / kPiD;
    return Eigen::Vector2i(std::min(5, int(u * 6)), std::min(2, int(v * 3)));
  };
  int checked = 0;
  for (int y = 0; y < cam.height; ++y) {
    for (int x = 0; x < cam.width; ++x) {
      // Every reflected direction over the pixel's footprint must fall in one texel.
      Eigen::Vector2i t(-1, -1);
      bool one_texel = true;
      for (const Eigen::Vector2d& uv : {Eigen::Vector2d(x, y), Eigen::Vector2d(x - 0.5, y - 0.5), Eigen::Vector2d(x + 0.5, y - 0.5),
                                        Eigen::Vector2d(x - 0.5, y + 0.5), Eigen::Vector2d(x + 0.5, y + 0.5)}) {
        Eigen::Vector3d d = (world_from_cam.rotation * cam.RayDirection(uv.x(), uv.y())).normalized();
        if (d.z() >= -1e-3) one_texel = false;
        d.z() = -d.z();  // mirror about z = 0
        const Eigen::Vector2i ti = texel(d);
        if (t.x() >= 0 && ti != t) one_texel = false;
        t = ti;
      }
      if (!one_texel) continue;
      for (int k = 0; k < 3; ++k) ASSERT_NEAR(r.radiance.at(x, y, k), map.at(t.x(), t.y(), k), 1e-5) << x << "," << y;
      ++checked;
    }
  }
  EXPECT_GT(checked, 200);
}

TEST(PathTracer, EnvironmentSamplingIntegratesTheMap) {
  // A map with one bright texel: the estimator sum Le / pdf over samples equals the map's
  // integral over the sphere, sum_texels L * solid angle.
  ImageF map(16, 8, 3, 0.05f);
  for (int k = 0; k < 3; ++k) map.at(11, 2, k) = 40.0f;
  const Environment env(map, 2.0f, 0.7f);
  double exact = 0;
  for (int y = 0; y < 8; ++y) {
    const double solid_angle = 2 * kPiD / 16 * (std::cos(kPiD * y / 8) - std::cos(kPiD * (y + 1) / 8));
    for (int x = 0; x < 16; ++x) exact += 2.0 * map.at(x, y, 0) * solid_angle;
  }
  Random rng(3);
  double estimate = 0;
  const int n = 200000;
  int inconsistent = 0;  // a sample on a texel border may look up the neighbour (float rounding)
  for (int i = 0; i < n; ++i) {
    Eigen::Vector3f dir;
    float pdf = 0;
    const Eigen::Vector3f le = env.Sample(Uniform01(rng), Uniform01(rng), &dir, &pdf);
    ASSERT_GT(pdf, 0);
    inconsistent += std::abs(env.Pdf(dir) - pdf) > 1e-3 * pdf || std::abs(env.Le(dir)[0] - le[0]) > 1e-6;
    estimate += le[0] / pdf;
  }
  EXPECT_LT(inconsistent, n / 1000);
  EXPECT_NEAR(estimate / n, exact, 0.01 * exact);
}

// A small lit scene with a glossy sphere on a diffuse plane, area + point light, environment.
const MeshLibrary& SmallLibrary() {
  static const MeshLibrary lib({MakeUvSphere(0.2f, 24, 48), MakePlane(3, 3)});
  return lib;
}
const RayScene& SmallRayScene() {
  static const RayScene scene(SmallLibrary(), {{0, Rigid3(Eigen::Matrix3d::Identity(), {0, 0, 0.2})}, {1, Rigid3()}});
  return scene;
}
const Rigid3 kSmallPose = LookAt({0.2, -1.0, 0.6}, {0, 0, 0.15});

PathTraceResult SmallScene(int spp, uint64_t seed, int threads, uint64_t frame = 0, bool aovs = false) {
  const RayScene& scene = SmallRayScene();
  static const Environment env(Eigen::Vector3f(0.3f, 0.35f, 0.4f));
  const PinholeCamera cam = PinholeCamera::FromHorizontalFov(50 * kPiD / 180, 32, 24);
  PathTraceOptions o = Options(spp, threads);
  o.aovs = aovs;
  o.seed = seed;
  o.frame_id = frame;
  o.environment = &env;
  PathLight quad;
  quad.type = PathLight::Type::kQuad;
  quad.position = {0.4f, 0.3f, 1.0f};
  quad.size = {0.4f, 0.4f};
  quad.radiance = {4, 4, 4};
  PathLight point;
  point.position = {-0.5f, 0.2f, 0.8f};
  o.lights = {quad, point};
  o.materials = {Material({0.8f, 0.3f, 0.2f}, 0.3f, 0, 0.5f), Material({0.6f, 0.6f, 0.6f}, 0.7f, 0, 0.5f)};
  return PathTraceFrame(scene, cam, kSmallPose, o);
}

double Rmse(const ImageF& a, const ImageF& b) {
  double s = 0;
  for (size_t i = 0; i < a.data.size(); ++i) s += (a.data[i] - b.data[i]) * (a.data[i] - b.data[i]);
  return std::sqrt(s / a.data.size());
}

TEST(PathTracer, ErrorHalvesWhenSamplesQuadruple) {
  const PathTraceResult reference = SmallScene(2048, 99, 2);
  const double e4 = Rmse(SmallScene(4, 1, 2).radiance, reference.radiance);
  const double e16 = Rmse(SmallScene(16, 1, 2).radiance, reference.radiance);
  const double e64 = Rmse(SmallScene(64, 1, 2).radiance, reference.radiance);
  // RMSE^2 = var / spp + var / 2048 (the reference's own noise).
  const auto expected = [](double a, double b) { return std::sqrt((1 / a + 1 / 2048.0) / (1 / b + 1 / 2048.0)); };
  EXPECT_NEAR(e4 / e16, expected(4, 16), 0.3) << e4 << " " << e16;
  EXPECT_NEAR(e16 / e64, expected(16, 64), 0.3) << e16 << " " << e64;
  // The per-frame noise estimate (RMS standard error of the pixel means' luminance) predicts
  // the luminance RMSE against the reference.
  const PathTraceResult r16 = SmallScene(16, 1, 2);
  double s2 = 0;
  const int pixels = r16.radiance.width * r16.radiance.height;
  for (int i = 0; i < pixels; ++i) {
    const auto lum = [&](const ImageF& im) {
      return 0.2126 * im.data[3 * i] + 0.7152 * im.data[3 * i + 1] + 0.0722 * im.data[3 * i + 2];
    };
    s2 += std::pow(lum(r16.radiance) - lum(reference.radiance), 2);
  }
  const double true_rmse = std::sqrt(s2 / pixels);
  EXPECT_GT(r16.noise, 0.6 * true_rmse);
  EXPECT_LT(r16.noise, 1.5 * true_rmse);
}

TEST(PathTracer, DenoiserLowersTheErrorAndKeepsTheNoisyImage) {
  const PathTraceResult reference = SmallScene(2048, 99, 2);
  const PathTraceResult noisy = SmallScene(8, 1, 2, 0, /*aovs=*/true);
  RenderOptions gt;
  gt.rgb = false;
  const FrameBuffers fb = RenderFrame(SmallRayScene(), PinholeCamera::FromHorizontalFov(50 * kPiD / 180, 32, 24), kSmallPose, gt);
  const ImageF denoised = DenoiseATrous(noisy.radiance, noisy.albedo, noisy.normal, fb.depth);
  const double before = Rmse(noisy.radiance, reference.radiance), after = Rmse(denoised, reference.radiance);
  EXPECT_LT(after, 0.85 * before) << before << " -> " << after;  // 0.0256 -> 0.0192 here: a modest filter
  EXPECT_NE(denoised.data, noisy.radiance.data);
}

TEST(PathTracer, ImagesAreIdenticalForAnyThreadCount) {
  const PathTraceResult one = SmallScene(8, 5, 1), three = SmallScene(8, 5, 3);
  EXPECT_EQ(one.rgb.data, three.rgb.data);
  EXPECT_EQ(one.radiance.data, three.radiance.data);
  EXPECT_EQ(one.rays, three.rays);
  EXPECT_NE(SmallScene(8, 5, 2, /*frame=*/1).rgb.data, one.rgb.data);  // frames draw their own streams
}

// Thin lens against brute-force geometry: a half-plane x >= 0 (albedo 0.5, uniform white
// environment, black where rays miss) seen from 1 m. Each pixel's expected value is 0.5 times the
// share of (pixel footprint x lens disk) whose thin-lens ray meets the half-plane, integrated on
// a grid here and independent of the tracer's sampling. In focus the edge stays one pixel wide;
// focused at 0.5 m it blurs by fx * r * |1/1 - 1/0.5| = 5.3 px each side.
TEST(PathTracer, ThinLensBlursTheEdgeAsTheGeometrySays) {
  TriangleMesh half = MakePlane(6, 6);
  for (Eigen::Vector3f& v : half.vertices) v.x() += 3;  // x in [0, 6]
  MeshLibrary lib({half});
  RayScene scene(lib, {{0, Rigid3()}});
  const PinholeCamera cam = PinholeCamera::FromHorizontalFov(40 * kPiD / 180, 48, 6);
  const Eigen::Vector3d eye(0, 0, 1);
  const Rigid3 pose = LookAt(eye, Eigen::Vector3d::Zero(), Eigen::Vector3d::UnitY());
  const Rigid3 world_from_cam = Inverse(pose);
  const Environment env(Eigen::Vector3f::Ones());
  for (const double focus : {1.0, 0.5}) {
    PathTraceOptions o = Options(1024);
    o.environment = &env;
    o.max_bounces = 0;
    o.materials = {Material({0.5f, 0.5f, 0.5f}, 1.0f, 0, 0)};
    o.lens_radius = 0.08f;
    o.focus_distance = static_cast<float>(focus);
    const PathTraceResult r = PathTraceFrame(scene, cam, pose, o);
    int partial = 0;
    for (int x = 0; x < cam.width; ++x) {
      constexpr int kJitter = 16, kLens = 24;
      int hits = 0, total = 0;
      for (int j = 0; j < kJitter; ++j) {
        const double u = x - 0.5 + (j + 0.5) / kJitter, v = 2.5;
        const Eigen::Vector3d focal = cam.RayDirection(u, v) * focus;  // camera frame, depth = focus
        for (int a = 0; a < kLens; ++a) {
          for (int b = 0; b < kLens; ++b) {
            const Eigen::Vector3d lens(0.08 * (2 * (a + 0.5) / kLens - 1), 0.08 * (2 * (b + 0.5) / kLens - 1), 0);
            if (lens.head<2>().norm() > 0.08) continue;
            const Eigen::Vector3d o_w = eye + world_from_cam.rotation * lens;
            const Eigen::Vector3d d_w = world_from_cam.rotation * (focal - lens);
            const Eigen::Vector3d hit = o_w + (-o_w.z() / d_w.z()) * d_w;
            hits += hit.x() >= 0 && hit.x() <= 6 && std::abs(hit.y()) <= 3;
            ++total;
          }
        }
      }
      const double expected = 0.5 * hits / total;
      partial += expected > 0.01 && expected < 0.49;
      for (int y = 0; y < cam.height; ++y)
        EXPECT_NEAR(r.radiance.at(x, y, 1), expected, 0.03) << "focus " << focus << " m, pixel " << x << ", " << y;
    }
    if (focus == 1.0) EXPECT_LE(partial, 1) << "in focus: the edge crosses one pixel";
    else EXPECT_GE(partial, 9) << "out of focus: ~2 x 5.3 px of blur";
  }
}

TEST(PathTracer, ZeroApertureIsThePinhole) {
  PathTraceOptions with_lens_field = Options(4);
  with_lens_field.focus_distance = 0.3f;  // ignored without an aperture
  const Environment env(Eigen::Vector3f::Ones());
  with_lens_field.environment = &env;
  PathTraceOptions pinhole = with_lens_field;
  pinhole.focus_distance = 1;
  const PlaneView view(50);
  with_lens_field.materials = pinhole.materials = {Material({0.5f, 0.5f, 0.5f}, 0.5f, 0, 0)};
  EXPECT_EQ(PathTraceFrame(view.scene, view.cam, view.pose, with_lens_field).rgb.data,
            PathTraceFrame(view.scene, view.cam, view.pose, pinhole).rgb.data);
}

// The noise model's moments on a flat grey: mean kept, variance shot * x + read^2 (within the
// sampling error of 64k values), seeded (the same twice, another frame differs), off = no-op.
TEST(SensorNoise, HasTheModelsMomentsAndIsSeeded) {
  const SensorNoise noise{0.02, 0.01};
  ImageF a(256, 256, 1, 0.25f);
  AddSensorNoise(a, noise, 7, 1, 2, 2);
  double sum = 0, sum2 = 0;
  for (float v : a.data) {
    sum += v;
    sum2 += double(v) * v;
  }
  const double n = a.data.size(), mean = sum / n, var = sum2 / n - mean * mean;
  const double expected = 0.01 * 0.25 + 0.02 * 0.02;  // 0.0029
  EXPECT_NEAR(mean, 0.25, 4 * std::sqrt(expected / n));
  EXPECT_NEAR(var, expected, 4 * expected * std::sqrt(2 / n));
  ImageF b(256, 256, 1, 0.25f), c(256, 256, 1, 0.25f), d(256, 256, 1, 0.25f);
  AddSensorNoise(b, noise, 7, 1, 2, 1);
  AddSensorNoise(c, noise, 7, 1, 3, 1);
  AddSensorNoise(d, SensorNoise{}, 7, 1, 2, 1);
  EXPECT_EQ(a.data, b.data) << "the same for any thread count";
  EXPECT_NE(a.data, c.data);
  EXPECT_EQ(d.data, std::vector<float>(d.data.size(), 0.25f));
  EXPECT_THROW(AddSensorNoise(d, SensorNoise{-1, 0}, 0, 0, 0), std::invalid_argument);
}

TEST(PathTracer, SrgbRoundTrips) {
  for (int i = 0; i <= 255; ++i) {
    const float c = i / 255.0f;
    EXPECT_NEAR(LinearToSrgb(SrgbToLinear(c)), c, 1e-5);
  }
  EXPECT_NEAR(LinearToSrgb(0.5f), 0.735357f, 1e-5);  // the IEC 61966-2-1 curve
}

}  // namespace
}  // namespace gtforge
