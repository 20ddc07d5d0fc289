// glTF 2.0 PBR maps in the path tracer against independent computations: a normal texture that
// tilts a Lambert plane's normal by a known angle changes its radiance under a point light by the
// cosine computed here (for several uv layouts and an instance rotation: the tangent frame), a
// metallic-roughness texture with two halves gives each half its own material (radiance against
// the BSDF evaluated with the texel x factor), Debian's glTF sample files load their maps, and an
// OBJ/MTL bump map (map_Bump) becomes the normal map of its height ramp's slope; norm is read as is.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <fstream>
#include <nlohmann/json.hpp>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>
#include <vector>

#include "formats/image_io.h"
#include "formats/mesh_io.h"
#include "libdata/mesh.h"
#include "render/bsdf.h"
#include "render/path_tracer.h"
#include "render/renderer.h"
#include "test_util.h"

namespace gtforge {
namespace {

constexpr double kPiD = M_PI;

// A 6 m plane at z = 0 seen from 1.5 m above, lit by one point light; direct light only.
struct LitPlane {
  PinholeCamera cam = PinholeCamera::FromHorizontalFov(70 * kPiD / 180, 40, 30);
  Eigen::Vector3d eye{0.05, -0.03, 1.5};
  Rigid3 pose = LookAt(eye, Eigen::Vector3d(0.05, -0.03, 0), Eigen::Vector3d::UnitY());
  PathLight light;
  LitPlane() {
    light.position = {0.3f, -0.2f, 1.0f};
    light.radiance = {1.5f, 1.5f, 1.5f};
  }
  Eigen::Vector3d PointAt(int x, int y) const {
    const Eigen::Vector3d d = Inverse(pose).rotation * cam.RayDirection(x, y);
    return eye + (-eye.z() / d.z()) * d;
  }
  PathTraceResult Render(const TriangleMesh& plane, const Rigid3& world_from_model,
                         std::vector<InstanceMaterial> materials = {}) const {
    MeshLibrary lib({plane});
    RayScene scene(lib, {{0, world_from_model}});
    PathTraceOptions o;
    o.spp = 64;
    o.threads = 2;
    o.clamp = 0;
    o.seed = 11;
    o.max_bounces = 0;
    o.lights = {light};
    o.materials = std::move(materials);
    return PathTraceFrame(scene, cam, pose, o);
  }
};

Image8 Constant(int w, int h, uint8_t r, uint8_t g, uint8_t b) {
  Image8 img(w, h, 3);
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x) img.at(x, y, 0) = r, img.at(x, y, 1) = g, img.at(x, y, 2) = b;
  return img;
}

uint8_t Encode(double c) { return static_cast<uint8_t>(std::lround((c + 1) / 2 * 255)); }
double Decode(uint8_t b) { return b / 255.0 * 2 - 1; }

TEST(PbrMaps, NormalTextureTiltsLambertRadianceByTheComputedCosine) {
  const LitPlane view;
  // Tangent-space normal tilted 35 degrees, azimuth 60 degrees from +u towards the image top.
  const double a = 35 * kPiD / 180, phi = 60 * kPiD / 180;
  const uint8_t rgb[3] = {Encode(std::sin(a) * std::cos(phi)), Encode(std::sin(a) * std::sin(phi)), Encode(std::cos(a))};
  const float scale = 0.8f;
  const Eigen::Vector3d c(scale * Decode(rgb[0]), scale * Decode(rgb[1]), Decode(rgb[2]));
  TriangleMesh plane = MakePlane(6, 6);  // vertices (-x,-y), (x,-y), (-x,y), (x,y)
  plane.roughness = 1;
  plane.specular = 0;  // with metallic 0: exactly Lambert
  plane.base_color = {0.6f, 0.6f, 0.6f};
  plane.normal_texture = Constant(4, 4, rgb[0], rgb[1], rgb[2]);
  plane.normal_scale = scale;
  const Rigid3 turn{Eigen::AngleAxisd(kPiD / 2, Eigen::Vector3d::UnitZ()).toRotationMatrix(), Eigen::Vector3d::Zero()};
  struct Layout {
    const char* name;
    std::vector<Eigen::Vector2f> uvs;
    Rigid3 pose;
    Eigen::Vector3d tangent, image_up;  // world directions of +u and of the image's top
  };
  const std::vector<Layout> layouts = {
      {"standard", {{0, 1}, {1, 1}, {0, 0}, {1, 0}}, Rigid3(), {1, 0, 0}, {0, 1, 0}},
      {"u along +y", {{0, 0}, {0, 1}, {1, 0}, {1, 1}}, Rigid3(), {0, 1, 0}, {-1, 0, 0}},
      {"u mirrored", {{1, 1}, {0, 1}, {1, 0}, {0, 0}}, Rigid3(), {-1, 0, 0}, {0, 1, 0}},
      {"instance turned 90 deg", {{0, 1}, {1, 1}, {0, 0}, {1, 0}}, turn, {0, 1, 0}, {-1, 0, 0}},
  };
  TriangleMesh flat = plane;
  flat.normal_texture = Image8();
  const PathTraceResult unmapped = view.Render(flat, Rigid3());
  for (const Layout& l : layouts) {
    plane.uvs = l.uvs;
    const PathTraceResult r = view.Render(plane, l.pose);
    const Eigen::Vector3d n = (c.x() * l.tangent + c.y() * l.image_up + c.z() * Eigen::Vector3d::UnitZ()).normalized();
    int checked = 0, changed = 0;
    double worst = 0;
    for (int y = 0; y < view.cam.height; ++y) {
      for (int x = 0; x < view.cam.width; ++x) {
        const Eigen::Vector3d to_light = view.light.position.cast<double>() - view.PointAt(x, y);
        const Eigen::Vector3d wi = to_light.normalized();
        const double cos_mapped = n.dot(wi), cos_flat = wi.z();
        if (cos_mapped < 0.15) continue;  // near the terminator the pixel's footprint matters
        const double expected = 0.6 / kPiD * 1.5 * cos_mapped / to_light.squaredNorm();
        const double err = std::abs(r.radiance.at(x, y, 1) - expected) / expected;
        EXPECT_LT(err, 0.02) << l.name << " pixel " << x << ", " << y;
        worst = std::max(worst, err);
        // The unmapped plane follows the flat cosine: the ratio is the cosines' ratio.
        const double ratio = r.radiance.at(x, y, 1) / unmapped.radiance.at(x, y, 1);
        EXPECT_NEAR(ratio, cos_mapped / cos_flat, 0.03 * cos_mapped / cos_flat) << l.name;
        changed += std::abs(cos_mapped / cos_flat - 1) > 0.1;
        ++checked;
      }
    }
    EXPECT_GT(checked, 600) << l.name;
    EXPECT_GT(changed, 300) << l.name;
    EXPECT_LT(worst, 0.02) << l.name;
  }
}

// Radiance of the plane point p (normal +z) under the light with `material`, by the BSDF.
double ExpectedDirect(const LitPlane& view, const Eigen::Vector3d& p, const PbrMaterial& material, int k) {
  const Eigen::Vector3d to_light = view.light.position.cast<double>() - p;
  const Eigen::Vector3f wi = to_light.normalized().cast<float>(), wo = (view.eye - p).normalized().cast<float>();
  const Eigen::Vector3f f = PbrBsdf(material).Eval(wo, wi);
  return f[k] * wi.z() * view.light.radiance[k] / to_light.squaredNorm();
}

TEST(PbrMaps, MetallicRoughnessTextureGivesEachHalfItsMaterial) {
  const LitPlane view;
  TriangleMesh plane = MakePlane(6, 6);
  plane.base_color = {0.9f, 0.6f, 0.3f};
  plane.roughness = 0.9f;  // factors
  plane.metallic = 1.0f;
  plane.specular = 0.5f;
  // Left half (u < 0.5, world x < 0): G 255, B 0 -> rough dielectric; right: G 128, B 255 -> metal.
  plane.metallic_roughness_texture = Image8(16, 4, 3);
  for (int y = 0; y < 4; ++y)
    for (int x = 0; x < 16; ++x) {
      plane.metallic_roughness_texture.at(x, y, 0) = 77;  // R is unused (occlusion)
      plane.metallic_roughness_texture.at(x, y, 1) = x < 8 ? 255 : 128;
      plane.metallic_roughness_texture.at(x, y, 2) = x < 8 ? 0 : 255;
    }
  const auto material = [&](bool right, bool textured) {
    PbrMaterial m;
    m.base_color = plane.base_color;
    m.specular = plane.specular;
    m.roughness = plane.roughness * (textured ? (right ? 128 : 255) / 255.0f : 1.0f);
    m.metallic = plane.metallic * (textured ? (right ? 1.0f : 0.0f) : 1.0f);
    return m;
  };
  InstanceMaterial factors_only;  // what a spec override does: the texture is left out
  factors_only.roughness = plane.roughness;
  factors_only.metallic = plane.metallic;
  factors_only.specular = plane.specular;
  factors_only.roughness_map = factors_only.metallic_map = false;
  const PathTraceResult textured = view.Render(plane, Rigid3());
  const PathTraceResult overridden = view.Render(plane, Rigid3(), {factors_only});
  int left = 0, right = 0, differs = 0;
  double sum_err = 0;
  for (int y = 0; y < view.cam.height; ++y) {
    for (int x = 0; x < view.cam.width; ++x) {
      // Mean over a 4 x 4 grid of the pixel's footprint (the renderer jitters its samples).
      double expect[2][3] = {};
      for (int k = 0; k < 3; ++k)
        for (int sy = 0; sy < 4; ++sy)
          for (int sx = 0; sx < 4; ++sx) {
            const Eigen::Vector3d d = Inverse(view.pose).rotation * view.cam.RayDirection(x + (sx + 0.5) / 4 - 0.5, y + (sy + 0.5) / 4 - 0.5);
            const Eigen::Vector3d p = view.eye + (-view.eye.z() / d.z()) * d;
            for (int t = 0; t < 2; ++t) expect[t][k] += ExpectedDirect(view, p, material(p.x() > 0, t == 0), k) / 16;
          }
      const double px = view.PointAt(x, y).x();
      if (std::abs(px) < 0.3) continue;  // bilinear blend across the texture's middle
      (px > 0 ? right : left) += 1;
      for (int k = 0; k < 3; ++k) {
        const double err = std::abs(textured.radiance.at(x, y, k) - expect[0][k]) / (expect[0][k] + 1e-3);
        EXPECT_LT(err, 0.04) << "pixel " << x << ", " << y << " channel " << k;
        sum_err += err;
        EXPECT_NEAR(overridden.radiance.at(x, y, k), expect[1][k], 0.04 * expect[1][k] + 1e-4);
        differs += std::abs(expect[0][k] - expect[1][k]) > 0.2 * expect[1][k];
      }
    }
  }
  EXPECT_GT(left, 200);
  EXPECT_GT(right, 200);
  EXPECT_LT(sum_err / (3 * (left + right)), 0.01);
  EXPECT_GT(differs, 3 * (left + right) / 2);  // the texture really changes the material
}

Image8 ReadRgb(const std::filesystem::path& file) {
  cv::Mat bgr = cv::imread(file.string(), cv::IMREAD_COLOR), rgb;
  cv::cvtColor(bgr, rgb, cv::COLOR_BGR2RGB);
  Image8 out(rgb.cols, rgb.rows, 3);
  std::copy(rgb.data, rgb.data + rgb.total() * 3, out.data.begin());
  return out;
}

const std::filesystem::path kGltf = "/usr/share/assimp/models/glTF2";

TEST(PbrMaps, DebianClearCoatSampleLoadsItsNormalAndRoughnessMaps) {
  const std::filesystem::path dir = kGltf / "ClearCoat-glTF";
  std::vector<std::string> warnings;
  const TriangleMesh mesh = LoadMesh(dir / "ClearCoatTest.gltf", 1.0, &warnings);
  EXPECT_EQ(mesh.normal_texture.data, ReadRgb(dir / "RibsNormal.png").data);
  EXPECT_EQ(mesh.metallic_roughness_texture.data, ReadRgb(dir / "RoughnessStripes.png").data);
  // Faces of the primitives whose material uses each kept map, counted from the JSON here.
  std::ifstream in(dir / "ClearCoatTest.gltf");
  const nlohmann::json doc = nlohmann::json::parse(in);
  const auto uri_of = [&](const nlohmann::json& info) {
    return doc["images"][doc["textures"][info["index"].get<int>()]["source"].get<int>()]["uri"].get<std::string>();
  };
  std::vector<int> uses(doc["meshes"].size(), 0);
  for (const auto& node : doc["nodes"])
    if (node.contains("mesh")) ++uses[node["mesh"].get<int>()];
  size_t normal_faces = 0, mr_faces = 0;
  for (size_t m = 0; m < uses.size(); ++m) {
    ASSERT_EQ(uses[m], 1) << "the count assumes each mesh is placed once";
    for (const auto& prim : doc["meshes"][m]["primitives"]) {
      const auto& mat = doc["materials"][prim["material"].get<int>()];
      const size_t faces = doc["accessors"][prim["indices"].get<int>()]["count"].get<size_t>() / 3;
      if (mat.contains("normalTexture") && uri_of(mat["normalTexture"]) == "RibsNormal.png") normal_faces += faces;
      if (mat["pbrMetallicRoughness"].contains("metallicRoughnessTexture")) mr_faces += faces;
    }
  }
  ASSERT_EQ(mesh.face_maps.size(), mesh.faces.size());
  size_t got_normal = 0, got_mr = 0;
  for (size_t f = 0; f < mesh.faces.size(); ++f) {
    got_normal += mesh.UsesMap(f, TriangleMesh::kNormalMap);
    got_mr += mesh.UsesMap(f, TriangleMesh::kMetallicRoughnessMap);
  }
  EXPECT_EQ(got_normal, normal_faces);
  EXPECT_EQ(got_mr, mr_faces);
  EXPECT_GT(normal_faces, 0u);
  EXPECT_LT(normal_faces, mesh.faces.size());
  bool warned = false;  // CoatNorm_Coating's other normal map is not kept
  for (const std::string& w : warnings) warned |= w.find("PlasticWrap_normals.jpg") != std::string::npos;
  EXPECT_TRUE(warned);

  // Rendered: the mapped faces shade differently from the same mesh without its maps.
  MeshLibrary lib({mesh});
  TriangleMesh plain = mesh;
  plain.normal_texture = plain.metallic_roughness_texture = Image8();
  MeshLibrary plain_lib({plain});
  const Eigen::Vector3f lo = mesh.Min(), hi = mesh.Max();
  const Eigen::Vector3d centre = ((lo + hi) / 2).cast<double>();
  const double size = (hi - lo).norm();
  const PinholeCamera cam = PinholeCamera::FromHorizontalFov(50 * kPiD / 180, 48, 48);
  const Rigid3 pose = LookAt(centre + Eigen::Vector3d(0, 0, 1.2 * size), centre, Eigen::Vector3d::UnitY());
  PathTraceOptions o;
  o.spp = 4;
  o.max_bounces = 1;
  PathLight light;
  light.position = (centre + Eigen::Vector3d(0.3, 0.2, 1.0) * size).cast<float>();
  light.radiance = Eigen::Vector3f::Constant(static_cast<float>(size * size));
  o.lights = {light};
  const PathTraceResult a = PathTraceFrame(RayScene(lib, {{0, Rigid3()}}), cam, pose, o);
  const PathTraceResult b = PathTraceFrame(RayScene(plain_lib, {{0, Rigid3()}}), cam, pose, o);
  EXPECT_NE(a.rgb.data, b.rgb.data);
}

// A quad OBJ whose MTL names `map_line` (a texture statement for tex.png).
TriangleMesh LoadQuadObj(const testing::TempDir& dir, const std::string& map_line, const Image8& tex) {
  WritePng(dir / "tex.png", tex);
  std::ofstream(dir / "quad.mtl") << "newmtl m\nKd 0.6 0.6 0.6\n" << map_line << " tex.png\n";
  std::ofstream(dir / "quad.obj") << "mtllib quad.mtl\nv -1 -1 0\nv 1 -1 0\nv 1 1 0\nv -1 1 0\n"
                                     "vt 0 0\nvt 1 0\nvt 1 1\nvt 0 1\nusemtl m\nf 1/1 2/2 3/3 4/4\n";
  return LoadMesh(dir / "quad.obj");
}

TEST(PbrMaps, ObjBumpMapBecomesTheNormalsOfItsSlope) {
  const testing::TempDir dir;
  Image8 ramp(32, 8, 3);  // grey 4 x (column), rising to the right
  for (int y = 0; y < ramp.height; ++y)
    for (int x = 0; x < ramp.width; ++x)
      for (int k = 0; k < 3; ++k) ramp.at(x, y, k) = static_cast<uint8_t>(4 * x);
  for (const char* statement : {"map_Bump", "bump"}) {
    const TriangleMesh mesh = LoadQuadObj(dir, statement, ramp);
    ASSERT_EQ(mesh.normal_texture.width, 32) << statement;
    EXPECT_TRUE(mesh.UsesMap(0, TriangleMesh::kNormalMap));
    // White is 10 texels high: slope 4 / 255 x 10 per texel, tilted away from the rise (-x).
    const double slope = 4.0 / 255 * 10;
    const Eigen::Vector3d n = Eigen::Vector3d(-slope, 0, 1).normalized();
    for (int y = 0; y < 8; ++y)
      for (int x = 1; x < 31; ++x)  // the ends wrap around (the texture repeats)
        for (int k = 0; k < 3; ++k)
          ASSERT_EQ(mesh.normal_texture.at(x, y, k), Encode(n[k])) << statement << " texel " << x << ", " << y;
  }
  const Image8 normals = Constant(4, 4, 200, 90, 230);
  const TriangleMesh mapped = LoadQuadObj(dir, "norm", normals);
  EXPECT_EQ(mapped.normal_texture.data, normals.data);
}

}  // namespace
}  // namespace gtforge
