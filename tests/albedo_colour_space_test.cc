// Albedo colour spaces of render mode `path` (docs/scene_spec.md, "Colour spaces"): a Lambert
// quad read from each kind of file, lit by one point light straight above it, returns the
// analytic radiance albedo / pi x I cos / r^2 of the albedo its source's convention gives: the
// sRGB EOTF of the byte for an OBJ map_Kd texture, a PLY uchar vertex colour, a glTF
// baseColorTexture (times baseColorFactor, linear) and the spec's support texture convention;
// byte / 255 as stored for glTF COLOR_0 (linear). The EOTF is written out here independently.
#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <string>

#include "formats/image_io.h"
#include "formats/mesh_io.h"
#include "libdata/mesh.h"
#include "render/path_tracer.h"
#include "render/renderer.h"
#include "render/surface.h"
#include "test_util.h"

namespace gtforge {
namespace {

constexpr double kPiD = M_PI;
constexpr uint8_t kTexel[3] = {200, 90, 30};

double Eotf(double c) { return c <= 0.04045 ? c / 12.92 : std::pow((c + 0.055) / 1.055, 2.4); }

// The quad [-1, 1]^2 at z = 0 under a point light at height 1, seen from 2 m straight above
// through a narrow lens (the radiance varies < 0.1% over the image); direct light only.
Eigen::Vector3d RenderedRadiance(const TriangleMesh& quad) {
  MeshLibrary lib({quad});
  RayScene scene(lib, {{0, Rigid3()}});
  const PinholeCamera cam = PinholeCamera::FromHorizontalFov(2 * kPiD / 180, 4, 4);
  const Rigid3 pose = LookAt(Eigen::Vector3d(0, 0, 2), Eigen::Vector3d::Zero(), Eigen::Vector3d::UnitY());
  PathTraceOptions o;
  o.spp = 4;
  o.threads = 1;
  o.max_bounces = 0;
  PathLight light;
  light.position = {0, 0, 1};
  light.radiance = {2, 2, 2};
  o.lights = {light};
  InstanceMaterial lambert;  // the mesh's own albedo, exactly Lambert
  lambert.specular = 0;
  lambert.metallic = 0;
  o.materials = {lambert};
  const PathTraceResult r = PathTraceFrame(scene, cam, pose, o);
  Eigen::Vector3d sum = Eigen::Vector3d::Zero();
  for (int y = 0; y < cam.height; ++y)
    for (int x = 0; x < cam.width; ++x)
      for (int k = 0; k < 3; ++k) sum[k] += r.radiance.at(x, y, k);
  return sum / (cam.width * cam.height);
}

// albedo / pi x I cos / r^2 at the quad's centre (I = 2, cos = 1, r = 1).
double Expected(double albedo) { return albedo / kPiD * 2; }

void ExpectAlbedo(const TriangleMesh& quad, const Eigen::Vector3d& albedo, const Eigen::Vector3d& wrong,
                  const std::string& what) {
  const Eigen::Vector3d got = RenderedRadiance(quad);
  for (int k = 0; k < 3; ++k) {
    EXPECT_NEAR(got[k], Expected(albedo[k]), 3e-3 * Expected(albedo[k])) << what << " channel " << k;
    // The other convention is far off (at least 20% for these bytes): the test can tell them apart.
    EXPECT_GT(std::abs(got[k] - Expected(wrong[k])), 0.2 * Expected(albedo[k])) << what << " channel " << k;
  }
}

Eigen::Vector3d Decoded() { return {Eotf(kTexel[0] / 255.0), Eotf(kTexel[1] / 255.0), Eotf(kTexel[2] / 255.0)}; }
Eigen::Vector3d Raw() { return {kTexel[0] / 255.0, kTexel[1] / 255.0, kTexel[2] / 255.0}; }

Image8 ConstantTexture() {
  Image8 img(4, 4, 3);
  for (size_t i = 0; i < img.data.size(); ++i) img.data[i] = kTexel[i % 3];
  return img;
}

TEST(AlbedoColourSpace, ObjMapKdTextureIsSrgb) {
  const testing::TempDir dir;
  WritePng(dir / "tex.png", ConstantTexture());
  std::ofstream(dir / "quad.mtl") << "newmtl m\nKd 1 1 1\nmap_Kd tex.png\n";
  std::ofstream(dir / "quad.obj") << "mtllib quad.mtl\nv -1 -1 0\nv 1 -1 0\nv 1 1 0\nv -1 1 0\n"
                                     "vt 0 0\nvt 1 0\nvt 1 1\nvt 0 1\nusemtl m\nf 1/1 2/2 3/3 4/4\n";
  ExpectAlbedo(LoadMesh(dir / "quad.obj"), Decoded(), Raw(), "OBJ map_Kd");
}

TEST(AlbedoColourSpace, SupportTextureConventionIsSrgb) {
  // The support plane: MakePlane with the spec's texture as read (tools/pipelines/dataset_generator.cc).
  TriangleMesh plane = MakePlane(2, 2);
  plane.texture = ConstantTexture();
  ASSERT_FALSE(plane.uvs.empty());
  ExpectAlbedo(plane, Decoded(), Raw(), "support texture");
}

TEST(AlbedoColourSpace, PlyUcharVertexColoursAreSrgb) {
  const testing::TempDir dir;
  std::ofstream ply(dir / "quad.ply");
  ply << "ply\nformat ascii 1.0\nelement vertex 4\nproperty float x\nproperty float y\nproperty float z\n"
         "property uchar red\nproperty uchar green\nproperty uchar blue\nelement face 1\n"
         "property list uchar int vertex_indices\nend_header\n";
  for (const char* xy : {"-1 -1", "1 -1", "1 1", "-1 1"})
    ply << xy << " 0 " << int(kTexel[0]) << " " << int(kTexel[1]) << " " << int(kTexel[2]) << "\n";
  ply << "4 0 1 2 3\n";
  ply.close();
  ExpectAlbedo(LoadMesh(dir / "quad.ply"), Decoded(), Raw(), "PLY vertex colours");
}

// A glTF quad; `material` and extra attributes / accessors appended by the caller.
void WriteGltfQuad(const testing::TempDir& dir, const std::string& attributes, const std::string& material,
                   const std::string& accessors) {
  const float pos[12] = {-1, -1, 0, 1, -1, 0, 1, 1, 0, -1, 1, 0};
  const float uv[8] = {0, 1, 1, 1, 1, 0, 0, 0};
  const uint16_t idx[6] = {0, 1, 2, 0, 2, 3};
  uint8_t col[16];
  for (int i = 0; i < 16; ++i) col[i] = i % 4 == 3 ? 255 : kTexel[i % 4];
  std::ofstream bin(dir / "quad.bin", std::ios::binary);
  bin.write(reinterpret_cast<const char*>(pos), sizeof pos);  // 0..48
  bin.write(reinterpret_cast<const char*>(uv), sizeof uv);    // 48..80
  bin.write(reinterpret_cast<const char*>(col), sizeof col);  // 80..96
  bin.write(reinterpret_cast<const char*>(idx), sizeof idx);  // 96..108
  bin.close();
  std::ofstream(dir / "quad.gltf")
      << R"({"asset": {"version": "2.0"}, "scene": 0, "scenes": [{"nodes": [0]}], "nodes": [{"mesh": 0}],
  "meshes": [{"primitives": [{"attributes": {"POSITION": 0, "TEXCOORD_0": 1)" << attributes
      << R"(}, "indices": 2, "material": 0}]}],
  "materials": [)" << material << R"(],
  "buffers": [{"byteLength": 108, "uri": "quad.bin"}],
  "bufferViews": [{"buffer": 0, "byteOffset": 0, "byteLength": 48}, {"buffer": 0, "byteOffset": 48, "byteLength": 32},
                  {"buffer": 0, "byteOffset": 96, "byteLength": 12}, {"buffer": 0, "byteOffset": 80, "byteLength": 16}],
  "accessors": [{"bufferView": 0, "componentType": 5126, "count": 4, "type": "VEC3", "min": [-1, -1, 0], "max": [1, 1, 0]},
                {"bufferView": 1, "componentType": 5126, "count": 4, "type": "VEC2"},
                {"bufferView": 2, "componentType": 5123, "count": 6, "type": "SCALAR"})"
      << accessors << "]" << (material.find("baseColorTexture") != std::string::npos
                                  ? R"(, "textures": [{"source": 0}], "images": [{"uri": "tex.png"}])"
                                  : "")
      << "}";
}

TEST(AlbedoColourSpace, GltfColor0IsLinear) {
  const testing::TempDir dir;
  WriteGltfQuad(dir, R"(, "COLOR_0": 3)", R"({"pbrMetallicRoughness": {}})",
                R"(, {"bufferView": 3, "componentType": 5121, "normalized": true, "count": 4, "type": "VEC4"})");
  const TriangleMesh quad = LoadMesh(dir / "quad.gltf");
  ASSERT_EQ(quad.vertex_colors.size(), 4u);
  ExpectAlbedo(quad, Raw(), Decoded(), "glTF COLOR_0");
}

TEST(AlbedoColourSpace, GltfBaseColorTextureIsSrgbTimesTheLinearFactor) {
  const testing::TempDir dir;
  WritePng(dir / "tex.png", ConstantTexture());
  const Eigen::Vector3d factor(0.5, 1, 0.8);
  WriteGltfQuad(dir, "",
                R"({"pbrMetallicRoughness": {"baseColorFactor": [0.5, 1, 0.8, 1], "baseColorTexture": {"index": 0}}})", "");
  const TriangleMesh quad = LoadMesh(dir / "quad.gltf");
  ASSERT_FALSE(quad.texture.empty());
  // The reader stores round(byte x factor) (mode fast's albedo); mode path takes the factor
  // back out before decoding, so the stored byte's rounding (< 0.5 / (255 x 0.5)) bounds the error.
  const Eigen::Vector3d expected = factor.cwiseProduct(Decoded());
  const Eigen::Vector3d got = RenderedRadiance(quad);
  for (int k = 0; k < 3; ++k) {
    EXPECT_NEAR(got[k], Expected(expected[k]), 0.01 * Expected(expected[k])) << "channel " << k;
    EXPECT_GT(std::abs(got[k] - Expected(factor[k] * Raw()[k])), 0.2 * Expected(expected[k])) << "channel " << k;
  }
}

TEST(AlbedoColourSpace, SrgbDecodeIsTheExactEotf) {
  for (int b = 0; b < 256; ++b) EXPECT_NEAR(SrgbDecode(b / 255.f), Eotf(b / 255.0), 1e-6) << b;
  for (double c : {0.001, 0.04, 0.0405, 0.3337, 0.77777, 0.999}) EXPECT_NEAR(SrgbDecode(float(c)), Eotf(c), 1e-6) << c;
}

}  // namespace
}  // namespace gtforge
