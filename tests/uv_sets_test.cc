// A second uv set (glTF TEXCOORD_1): Debian's boxTexcoords.gltf keeps its metallic-roughness map
// on set 1 with the file's set-1 coordinates (read here from the .bin), and a generated glTF
// quad whose base colour texture is on TEXCOORD_0 and normal texture on TEXCOORD_1 shows, in the
// path tracer's first-hit buffers, the base texel at the set-0 coordinates and the normal texel
// at the set-1 coordinates (both PNGs decoded by OpenCV here, the tangent frame from set 1); a
// map on a third set is dropped with a warning.
#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <fstream>
#include <nlohmann/json.hpp>
#include <opencv2/imgcodecs.hpp>

#include "formats/mesh_io.h"
#include "render/path_tracer.h"
#include "tests/test_util.h"

namespace gtforge {
namespace {

namespace fs = std::filesystem;

// The VEC2 float accessor `index` of a glTF file with one buffer, read from the .bin directly.
std::vector<Eigen::Vector2f> ReadVec2Accessor(const fs::path& gltf, int index) {
  std::ifstream in(gltf);
  const nlohmann::json doc = nlohmann::json::parse(in);
  const auto& a = doc["accessors"][index];
  const auto& view = doc["bufferViews"][a["bufferView"].get<int>()];
  std::ifstream bin(gltf.parent_path() / doc["buffers"][0]["uri"].get<std::string>(), std::ios::binary);
  const std::string bytes((std::istreambuf_iterator<char>(bin)), std::istreambuf_iterator<char>());
  const size_t offset = view.value("byteOffset", 0) + a.value("byteOffset", 0), stride = view.value("byteStride", 8);
  std::vector<Eigen::Vector2f> out(a["count"].get<size_t>());
  for (size_t i = 0; i < out.size(); ++i) std::memcpy(out[i].data(), bytes.data() + offset + i * stride, 8);
  return out;
}

cv::Mat ReadBgr(const fs::path& png) { return cv::imread(png.string(), cv::IMREAD_COLOR); }

TEST(UvSets, BoxTexcoordsKeepsItsMetallicRoughnessMapOnSet1) {
  const fs::path gltf = testing::AssimpModelsDir() / "glTF2" / "BoxTexcoords-glTF" / "boxTexcoords.gltf";
  std::vector<std::string> warnings;
  const TriangleMesh mesh = LoadMesh(gltf, 1.0, &warnings);
  for (const std::string& w : warnings) EXPECT_EQ(w.find("TEXCOORD"), std::string::npos) << w;
  const cv::Mat png = ReadBgr(gltf.parent_path() / "texture.png");
  ASSERT_EQ(mesh.metallic_roughness_texture.width, png.cols);
  for (int y = 0; y < png.rows; ++y)
    for (int x = 0; x < png.cols; ++x)
      for (int k = 0; k < 3; ++k) ASSERT_EQ(mesh.metallic_roughness_texture.at(x, y, k), png.at<cv::Vec3b>(y, x)[2 - k]);
  EXPECT_EQ(mesh.uvs2_maps, TriangleMesh::kMetallicRoughnessMap);
  EXPECT_EQ(&mesh.UvsOf(TriangleMesh::kMetallicRoughnessMap), &mesh.uvs2);
  const std::vector<Eigen::Vector2f> set0 = ReadVec2Accessor(gltf, 2), set1 = ReadVec2Accessor(gltf, 3);
  ASSERT_EQ(mesh.uvs.size(), set0.size());
  ASSERT_EQ(mesh.uvs2.size(), set1.size());
  int differ = 0;
  for (size_t i = 0; i < set0.size(); ++i) {
    EXPECT_EQ(mesh.uvs[i], set0[i]) << i;
    EXPECT_EQ(mesh.uvs2[i], set1[i]) << i;
    differ += (set0[i] - set1[i]).norm() > 0.05f;
  }
  EXPECT_GT(differ, 12);  // the two sets really differ
  for (size_t f = 0; f < mesh.faces.size(); ++f) EXPECT_TRUE(mesh.UsesMap(f, TriangleMesh::kMetallicRoughnessMap));
}

constexpr int kTex = 64, kBlock = 8;  // textures of 8 x 8 constant blocks of 8 x 8 texels

// A quad z = 0, (x, y) in [-1, 1]^2: TEXCOORD_0 u = (x + 1) / 2, v = (1 - y) / 2 (image top at +y);
// TEXCOORD_1 u = (y + 1) / 2, v = (x + 1) / 2 (so dp/du = +y, dp/dv = +x).
Eigen::Vector2d Uv0(const Eigen::Vector3d& p) { return {(p.x() + 1) / 2, (1 - p.y()) / 2}; }
Eigen::Vector2d Uv1(const Eigen::Vector3d& p) { return {(p.y() + 1) / 2, (p.x() + 1) / 2}; }

void WriteQuadGltf(const fs::path& dir) {
  const float pos[12] = {-1, -1, 0, 1, -1, 0, 1, 1, 0, -1, 1, 0};
  float uv0[8], uv1[8];
  for (int i = 0; i < 4; ++i) {
    const Eigen::Vector3d p(pos[3 * i], pos[3 * i + 1], 0);
    for (int k = 0; k < 2; ++k) uv0[2 * i + k] = static_cast<float>(Uv0(p)[k]), uv1[2 * i + k] = static_cast<float>(Uv1(p)[k]);
  }
  const uint16_t idx[6] = {0, 1, 2, 0, 2, 3};
  std::ofstream bin(dir / "quad.bin", std::ios::binary);
  bin.write(reinterpret_cast<const char*>(pos), sizeof pos);
  bin.write(reinterpret_cast<const char*>(uv0), sizeof uv0);
  bin.write(reinterpret_cast<const char*>(uv1), sizeof uv1);
  bin.write(reinterpret_cast<const char*>(idx), sizeof idx);
  bin.close();
  std::ofstream(dir / "quad.gltf") << R"({"asset": {"version": "2.0"}, "scene": 0, "scenes": [{"nodes": [0]}],
    "nodes": [{"mesh": 0}],
    "meshes": [{"primitives": [{"attributes": {"POSITION": 0, "TEXCOORD_0": 1, "TEXCOORD_1": 2}, "indices": 3, "material": 0}]}],
    "materials": [{"pbrMetallicRoughness": {"baseColorTexture": {"index": 0, "texCoord": 0}, "metallicFactor": 0, "roughnessFactor": 1},
                   "normalTexture": {"index": 1, "texCoord": 1}}],
    "textures": [{"source": 0}, {"source": 1}], "images": [{"uri": "base.png"}, {"uri": "normal.png"}],
    "buffers": [{"uri": "quad.bin", "byteLength": 124}],
    "bufferViews": [{"buffer": 0, "byteOffset": 0, "byteLength": 48}, {"buffer": 0, "byteOffset": 48, "byteLength": 32},
                    {"buffer": 0, "byteOffset": 80, "byteLength": 32}, {"buffer": 0, "byteOffset": 112, "byteLength": 12}],
    "accessors": [{"bufferView": 0, "componentType": 5126, "count": 4, "type": "VEC3", "min": [-1, -1, 0], "max": [1, 1, 0]},
                  {"bufferView": 1, "componentType": 5126, "count": 4, "type": "VEC2"},
                  {"bufferView": 2, "componentType": 5126, "count": 4, "type": "VEC2"},
                  {"bufferView": 3, "componentType": 5123, "count": 6, "type": "SCALAR"}]})";
  cv::Mat base(kTex, kTex, CV_8UC3), normal(kTex, kTex, CV_8UC3);
  for (int y = 0; y < kTex; ++y) {
    for (int x = 0; x < kTex; ++x) {
      const int bx = x / kBlock, by = y / kBlock;
      base.at<cv::Vec3b>(y, x) = cv::Vec3b(100, 30 * by + 10, 30 * bx + 5);  // BGR
      const double tilt = (10 + 4 * ((bx + 3 * by) % 6)) * M_PI / 180, phi = (bx * 8 + by) * 0.7;
      const Eigen::Vector3d n(std::sin(tilt) * std::cos(phi), std::sin(tilt) * std::sin(phi), std::cos(tilt));
      for (int k = 0; k < 3; ++k) normal.at<cv::Vec3b>(y, x)[2 - k] = static_cast<uint8_t>(std::lround((n[k] + 1) / 2 * 255));
    }
  }
  ASSERT_TRUE(cv::imwrite((dir / "base.png").string(), base));
  ASSERT_TRUE(cv::imwrite((dir / "normal.png").string(), normal));
}

// The block of a coordinate if bilinear sampling there (texel centres at (i + 0.5) / kTex) only
// reads texels of that block; -1 near a block edge.
int BlockOf(double u) {
  const double t = u * kTex - 0.5;
  const int i = static_cast<int>(std::floor(t));
  return (i >= 0 && i / kBlock == (i + 1) / kBlock && i + 1 < kTex) ? i / kBlock : -1;
}

TEST(UvSets, NormalMapOnSet1IsSampledWithSet1Coordinates) {
  const testing::TempDir dir;
  WriteQuadGltf(dir.path());
  std::vector<std::string> warnings;
  const TriangleMesh mesh = LoadMesh(dir / "quad.gltf", 1.0, &warnings);
  EXPECT_TRUE(warnings.empty()) << warnings.front();
  ASSERT_EQ(mesh.uvs2_maps, TriangleMesh::kNormalMap);
  MeshLibrary lib({mesh});
  const RayScene scene(lib, {{0, Rigid3()}});
  const PinholeCamera cam = PinholeCamera::FromHorizontalFov(50 * M_PI / 180, 48, 48);
  const Eigen::Vector3d eye(0.05, 0.03, 2.0);
  const Rigid3 pose = LookAt(eye, Eigen::Vector3d(0.05, 0.03, 0), Eigen::Vector3d::UnitY());
  PathTraceOptions o;
  o.spp = 4;
  o.threads = 2;
  o.max_bounces = 0;
  o.aovs = true;
  const PathTraceResult r = PathTraceFrame(scene, cam, pose, o);
  const cv::Mat base = ReadBgr(dir / "base.png"), normal = ReadBgr(dir / "normal.png");
  const Rigid3 world_from_cam = Inverse(pose);
  // Tangent frame of set 1 on this quad (normal +z): T = dp/du = +y, B = towards v = 0 = -x.
  const Eigen::Vector3d t(0, 1, 0), b(-1, 0, 0), n(0, 0, 1);
  int checked = 0, sets_disagree = 0;
  for (int y = 0; y < cam.height; ++y) {
    for (int x = 0; x < cam.width; ++x) {
      Eigen::Vector2i block0(-2, -2), block1(-2, -2);
      bool clean = true;  // the pixel's footprint stays inside one block of each texture
      for (const Eigen::Vector2d& s : {Eigen::Vector2d(x, y), Eigen::Vector2d(x - 0.5, y - 0.5), Eigen::Vector2d(x + 0.5, y - 0.5),
                                       Eigen::Vector2d(x - 0.5, y + 0.5), Eigen::Vector2d(x + 0.5, y + 0.5)}) {
        const Eigen::Vector3d d = world_from_cam.rotation * cam.RayDirection(s.x(), s.y());
        const Eigen::Vector3d p = eye + (-eye.z() / d.z()) * d;
        const Eigen::Vector2d a = Uv0(p), c = Uv1(p);
        const Eigen::Vector2i b0(BlockOf(a.x()), BlockOf(a.y())), b1(BlockOf(c.x()), BlockOf(c.y()));
        clean = clean && std::abs(p.x()) < 1 && std::abs(p.y()) < 1 && b0.minCoeff() >= 0 && b1.minCoeff() >= 0 &&
                (block0.x() == -2 || (b0 == block0 && b1 == block1));
        block0 = b0, block1 = b1;
      }
      if (!clean) continue;
      const cv::Vec3b base_texel = base.at<cv::Vec3b>(block0.y() * kBlock, block0.x() * kBlock);
      const cv::Vec3b normal_texel = normal.at<cv::Vec3b>(block1.y() * kBlock, block1.x() * kBlock);
      // glTF's baseColorTexture is sRGB-encoded: mode path decodes it (the sRGB EOTF, written out here).
      const auto srgb = [](double c) { return c <= 0.04045 ? c / 12.92 : std::pow((c + 0.055) / 1.055, 2.4); };
      for (int k = 0; k < 3; ++k) ASSERT_NEAR(r.albedo.at(x, y, k), srgb(base_texel[2 - k] / 255.0), 1e-5) << x << "," << y;
      const Eigen::Vector3d c(normal_texel[2] / 255.0 * 2 - 1, normal_texel[1] / 255.0 * 2 - 1, normal_texel[0] / 255.0 * 2 - 1);
      const Eigen::Vector3d expected = (c.x() * t + c.y() * b + c.z() * n).normalized();
      for (int k = 0; k < 3; ++k) ASSERT_NEAR(r.normal.at(x, y, k), expected[k], 1e-4) << x << "," << y;
      // What set 0 would have given: another block of the normal map for most pixels.
      sets_disagree += normal.at<cv::Vec3b>(block0.y() * kBlock, block0.x() * kBlock) != normal_texel;
      ++checked;
    }
  }
  EXPECT_GT(checked, 600);
  EXPECT_GT(sets_disagree, checked / 2);
}

TEST(UvSets, MapOnAThirdSetIsDroppedWithAWarning) {
  const testing::TempDir dir;
  WriteQuadGltf(dir.path());
  std::ifstream in(dir / "quad.gltf");
  nlohmann::json doc = nlohmann::json::parse(in);
  doc["materials"][0]["pbrMetallicRoughness"]["metallicRoughnessTexture"] = {{"index", 1}, {"texCoord", 2}};
  std::ofstream(dir / "three.gltf") << doc.dump();
  std::vector<std::string> warnings;
  const TriangleMesh mesh = LoadMesh(dir / "three.gltf", 1.0, &warnings);
  EXPECT_TRUE(mesh.metallic_roughness_texture.empty());
  EXPECT_FALSE(mesh.normal_texture.empty());  // set 1 is kept
  ASSERT_EQ(warnings.size(), 1u);
  EXPECT_NE(warnings[0].find("metallicRoughnessTexture uses TEXCOORD_2, a third uv set; ignored"), std::string::npos) << warnings[0];
}

}  // namespace
}  // namespace gtforge
