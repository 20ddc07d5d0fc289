// LoadMesh on Debian's assimp-testmodels (counts verified by parsing the files independently)
// and WritePly round trips.
#include <gtest/gtest.h>

#include <algorithm>
#include <cstring>
#include <fstream>
#include <map>
#include <opencv2/imgcodecs.hpp>
#include <random>

#include "formats/atomic_file.h"
#include "formats/mesh_io.h"
#include "formats/mesh_io_internal.h"
#include "formats/ply_writer.h"
#include "tests/test_util.h"

namespace gtforge {
namespace {

using testing::AssimpModelsDir;
using testing::TempDir;

std::filesystem::path Model(const std::string& rel) { return AssimpModelsDir() / rel; }

void WriteText(const std::filesystem::path& p, const std::string& s) { WriteFileAtomic(p, s); }

// Message of the runtime_error LoadMesh throws; fails the test when none is thrown.
std::string LoadError(const std::filesystem::path& p) {
  try {
    LoadMesh(p);
  } catch (const std::runtime_error& e) {
    return e.what();
  }
  ADD_FAILURE() << "no error for " << p;
  return "";
}

struct Counts { const char* file; size_t vertices, faces; };

// Vertices after joining identical (position, colour, uv) vertices; faces after triangulation.
// cube.ply: 8 vertices, 6 quads; cube_binary.ply: 8 vertices, 12 triangles; box.obj: 8 v, 6
// quads; Spider_binary.stl: 1368 triangles over 722 distinct positions; box.fbx: 24 control
// points at 8 distinct positions, 36 polygon-vertex indices in triangles; BoxTextured: 24
// vertices, 36 indices; float-color.ply: 3 vertices, 1 triangle.
const Counts kCounts[] = {
    {"PLY/cube.ply", 8, 12},
    {"PLY/cube_binary.ply", 8, 12},
    {"OBJ/box.obj", 8, 12},
    {"STL/Spider_binary.stl", 722, 1368},
    {"FBX/box.fbx", 8, 12},
    {"glTF2/BoxTextured-glTF/BoxTextured.gltf", 24, 12},
    {"glTF2/BoxTextured-glTF-Binary/BoxTextured.glb", 24, 12},
    {"PLY/float-color.ply", 3, 1},
};

TEST(LoadMesh, CountsMatchTheFiles) {
  for (const Counts& c : kCounts) {
    SCOPED_TRACE(c.file);
    const TriangleMesh m = LoadMesh(Model(c.file));
    EXPECT_EQ(m.vertices.size(), c.vertices);
    EXPECT_EQ(m.faces.size(), c.faces);
    EXPECT_EQ(m.name, Model(c.file).string());
  }
}

TEST(LoadMesh, BoundsAndScale) {
  const TriangleMesh cube = LoadMesh(Model("PLY/cube.ply"), 0.001);
  EXPECT_TRUE(cube.Min().isApprox(Eigen::Vector3f(0, 0, 0)));
  EXPECT_TRUE(cube.Max().isApprox(Eigen::Vector3f(0.001f, 0.001f, 0.001f)));
  const TriangleMesh box = LoadMesh(Model("OBJ/box.obj"));
  EXPECT_TRUE(box.Max().isApprox(Eigen::Vector3f(0.5f, 0.5f, 0.5f)));
  EXPECT_THROW(LoadMesh(Model("PLY/cube.ply"), 0.0), std::runtime_error);
}

TEST(LoadMesh, VertexColours) {
  const TriangleMesh m = LoadMesh(Model("PLY/float-color.ply"));
  ASSERT_EQ(m.vertex_colors.size(), 3u);
  for (const auto& c : m.vertex_colors) EXPECT_TRUE(c.isApprox(Eigen::Vector3f(0, 0, 1))) << c.transpose();
  EXPECT_EQ(m.vertices[2], Eigen::Vector3f(200, 200, 0));
  const TriangleMesh obj = LoadMesh(Model("OBJ/cube_with_vertexcolors.obj"));
  EXPECT_EQ(obj.vertex_colors.size(), obj.vertices.size());
}

std::vector<float> RawFloats(const std::filesystem::path& bin, size_t offset, size_t count) {
  const std::string bytes = ReadFileBytes(bin);
  std::vector<float> out(count);
  std::memcpy(out.data(), bytes.data() + offset, count * 4);
  return out;
}

TEST(LoadMesh, GltfNodeTransformUvsAndTexture) {
  const auto dir = Model("glTF2/BoxTextured-glTF");
  const TriangleMesh m = LoadMesh(dir / "BoxTextured.gltf");
  // BoxTextured0.bin: POSITION at byte 288, TEXCOORD_0 at byte 576 (24 vertices each).
  const std::vector<float> pos = RawFloats(dir / "BoxTextured0.bin", 288, 72);
  const std::vector<float> uv = RawFloats(dir / "BoxTextured0.bin", 576, 48);
  ASSERT_EQ(m.vertices.size(), 24u);
  ASSERT_EQ(m.uvs.size(), 24u);
  for (int i = 0; i < 24; ++i) {
    // Node 0's column-major matrix maps (x, y, z) to (x, z, -y).
    EXPECT_EQ(m.vertices[i], Eigen::Vector3f(pos[3 * i], pos[3 * i + 2], -pos[3 * i + 1])) << i;
    EXPECT_EQ(m.uvs[i], Eigen::Vector2f(uv[2 * i], uv[2 * i + 1])) << i;  // glTF: v = 0 on top
  }
  ASSERT_EQ(m.texture.width, 211);
  ASSERT_EQ(m.texture.height, 211);
  cv::Mat png = cv::imread((dir / "CesiumLogoFlat.png").string(), cv::IMREAD_COLOR);
  ASSERT_FALSE(png.empty());
  for (int y = 0; y < 211; y += 7)
    for (int x = 0; x < 211; x += 7)
      for (int c = 0; c < 3; ++c) ASSERT_EQ(m.texture.at(x, y, c), png.at<cv::Vec3b>(y, x)[2 - c]);
  // The logo: sky blue at the top (v = 0.2), green hills at the bottom (v = 0.85).
  auto at = [&](float u, float v) { return &m.texture.at(int(u * 211), int(v * 211)); };
  EXPECT_GT(at(0.5f, 0.2f)[2], at(0.5f, 0.2f)[0] + 60);   // blue > red
  EXPECT_GT(at(0.5f, 0.85f)[1], at(0.5f, 0.85f)[2] + 60);  // green > blue

  const TriangleMesh glb = LoadMesh(Model("glTF2/BoxTextured-glTF-Binary/BoxTextured.glb"));
  EXPECT_EQ(glb.vertices, m.vertices);
  EXPECT_EQ(glb.uvs, m.uvs);
  EXPECT_EQ(glb.texture.data, m.texture.data);
}

// The assimp path flips assimp's bottom-up v; it must agree with the glTF path on the same file:
// the same distinct (position, uv) corners.
TEST(LoadMesh, AssimpUvConventionMatchesGltf) {
  const auto file = Model("glTF2/BoxTextured-glTF/BoxTextured.gltf");
  const TriangleMesh ref = LoadMesh(file);
  std::vector<std::string> warnings;
  const TriangleMesh via = mesh_io::MergeParts(mesh_io::ReadAssimpParts(file, warnings), warnings);
  ASSERT_EQ(via.faces.size(), ref.faces.size());
  ASSERT_EQ(via.uvs.size(), via.vertices.size());
  EXPECT_EQ(via.texture.data, ref.texture.data);
  auto corners = [](const TriangleMesh& m) {
    std::vector<std::array<float, 5>> out;
    for (size_t i = 0; i < m.vertices.size(); ++i) {
      const auto& v = m.vertices[i];
      const auto& t = m.uvs[i];
      out.push_back({std::round(v.x() * 1e4f), std::round(v.y() * 1e4f), std::round(v.z() * 1e4f),
                     std::round(t.x() * 1e4f), std::round(t.y() * 1e4f)});
    }
    std::sort(out.begin(), out.end());
    out.erase(std::unique(out.begin(), out.end()), out.end());  // the glTF repeats 4 corners
    return out;
  };
  EXPECT_EQ(corners(via), corners(ref));
}

TEST(LoadMesh, EmbeddedTexture) {
  std::vector<std::string> warnings;
  const TriangleMesh m = LoadMesh(Model("FBX/embedded_ascii/box.FBX"), 1.0, &warnings);
  EXPECT_FALSE(m.texture.empty());
  EXPECT_EQ(m.uvs.size(), m.vertices.size());
}

TEST(LoadMesh, ErrorsNameTheFile) {
  TempDir dir;
  const std::string missing = (dir / "missing.ply").string();
  EXPECT_EQ(LoadError(missing).rfind(missing, 0), 0u);

  const std::string points = Model("PLY/points.ply").string();
  const std::string msg = LoadError(points);
  EXPECT_EQ(msg.rfind(points, 0), 0u);
  EXPECT_NE(msg.find("no triangles"), std::string::npos) << msg;

  std::mt19937 rng(7);
  std::string noise(4096, '\0');
  for (char& c : noise) c = static_cast<char>(rng());
  WriteText(dir / "noise.ply", noise);
  EXPECT_EQ(LoadError(dir / "noise.ply").rfind((dir / "noise.ply").string(), 0), 0u);
  WriteText(dir / "noise.glb", noise);
  EXPECT_EQ(LoadError(dir / "noise.glb").rfind((dir / "noise.glb").string(), 0), 0u);
  WriteText(dir / "noise.obj", "v 0 0\nf 1 2 x\n" + noise.substr(0, 64));
  EXPECT_EQ(LoadError(dir / "noise.obj").rfind((dir / "noise.obj").string(), 0), 0u);

  const std::string header =
      "ply\nformat ascii 1.0\nelement vertex 3\nproperty float x\nproperty float y\n"
      "property float z\nelement face 1\nproperty list uchar int vertex_indices\nend_header\n";
  WriteText(dir / "nan.ply", header + "0 0 0\nnan 1 0\n0 0 1\n3 0 1 2\n");
  const std::string nan_msg = LoadError(dir / "nan.ply");
  EXPECT_EQ(nan_msg.rfind((dir / "nan.ply").string(), 0), 0u);
  EXPECT_NE(nan_msg.find("not finite"), std::string::npos) << nan_msg;
  WriteText(dir / "index.ply", header + "0 0 0\n1 1 0\n0 0 1\n3 0 1 7\n");
  EXPECT_NE(LoadError(dir / "index.ply").find("indexes vertex 7"), std::string::npos);
  // Truncations that make Debian's assimp 5.2.5 hang (header) or crash (binary body).
  WriteText(dir / "cut_header.ply", header.substr(0, 60));
  EXPECT_NE(LoadError(dir / "cut_header.ply").find("end_header"), std::string::npos);
  const std::string bin = ReadFileBytes(Model("PLY/cube_binary.ply"));
  WriteText(dir / "cut_body.ply", bin.substr(0, bin.size() - 20));
  EXPECT_NE(LoadError(dir / "cut_body.ply").find("truncated"), std::string::npos);
}

// A mesh whose vertices are all distinct, so loading cannot merge any.
TriangleMesh RandomMesh(int n, bool colours, bool textured) {
  std::mt19937 rng(11);
  std::uniform_real_distribution<float> u(-0.05f, 0.05f), c(0, 1);
  TriangleMesh m;
  for (int i = 0; i < n; ++i) {
    m.vertices.emplace_back(u(rng), u(rng), u(rng));
    if (colours) m.vertex_colors.emplace_back(c(rng), c(rng), c(rng));
    if (textured) m.uvs.emplace_back(c(rng), c(rng));
  }
  for (int i = 0; i + 2 < n; ++i) m.faces.emplace_back(i, i + 1, i + 2);
  if (textured) {
    m.texture = Image8(8, 4, 3);
    for (size_t k = 0; k < m.texture.data.size(); ++k) m.texture.data[k] = static_cast<uint8_t>(k * 7);
  }
  return m;
}

void ExpectSameCorners(const TriangleMesh& a, const TriangleMesh& b) {
  ASSERT_EQ(a.faces.size(), b.faces.size());
  for (size_t f = 0; f < a.faces.size(); ++f)
    for (int k = 0; k < 3; ++k) {
      const int i = a.faces[f][k], j = b.faces[f][k];
      ASSERT_LT((a.vertices[i] - b.vertices[j]).norm(), 1e-7f) << f;
      if (!a.vertex_colors.empty()) {
        ASSERT_EQ(b.vertex_colors.size(), b.vertices.size());
        ASSERT_LT((a.vertex_colors[i] - b.vertex_colors[j]).cwiseAbs().maxCoeff(), 0.5f / 255 + 1e-6f);
      }
      if (!a.uvs.empty()) {
        ASSERT_EQ(b.uvs.size(), b.vertices.size());
        ASSERT_LT((a.uvs[i] - b.uvs[j]).norm(), 1e-6f) << f;
      }
    }
}

TEST(WritePly, RoundTripsThroughLoadMesh) {
  TempDir dir;
  for (bool binary : {true, false}) {
    SCOPED_TRACE(binary ? "binary" : "ascii");
    const TriangleMesh m = RandomMesh(50, true, false);
    const auto path = dir / (binary ? "b.ply" : "a.ply");
    WritePly(path, m, 1000.0, binary);
    const TriangleMesh back = LoadMesh(path, 0.001);
    EXPECT_EQ(back.vertices.size(), m.vertices.size());
    ExpectSameCorners(m, back);
  }
}

TEST(WritePly, BopHeaderAndTexture) {
  TempDir dir;
  const TriangleMesh m = RandomMesh(20, true, true);
  WritePly(dir / "obj_000001.ply", m, 1000.0, true);
  const std::string bytes = ReadFileBytes(dir / "obj_000001.ply");
  const std::string header = bytes.substr(0, bytes.find("end_header") + 11);
  EXPECT_EQ(header,
            "ply\nformat binary_little_endian 1.0\ncomment TextureFile obj_000001.png\n"
            "element vertex 20\nproperty float x\nproperty float y\nproperty float z\n"
            "property float nx\nproperty float ny\nproperty float nz\n"
            "property uchar red\nproperty uchar green\nproperty uchar blue\n"
            "property float texture_u\nproperty float texture_v\n"
            "element face 18\nproperty list uchar int vertex_indices\nend_header\n");
  // First vertex: x in mm, then texture_v = 1 - v (OpenGL, bottom-up) after 6 floats + 3 uchars.
  float x, tv;
  std::memcpy(&x, bytes.data() + header.size(), 4);
  std::memcpy(&tv, bytes.data() + header.size() + 24 + 3 + 4, 4);
  EXPECT_FLOAT_EQ(x, m.vertices[0].x() * 1000);
  EXPECT_FLOAT_EQ(tv, 1.0f - m.uvs[0].y());
  cv::Mat png = cv::imread((dir / "obj_000001.png").string(), cv::IMREAD_COLOR);
  ASSERT_EQ(png.cols, 8);
  ASSERT_EQ(png.rows, 4);
  EXPECT_EQ(png.at<cv::Vec3b>(1, 2)[2], m.texture.at(2, 1, 0));

  const TriangleMesh back = LoadMesh(dir / "obj_000001.ply", 0.001);
  EXPECT_EQ(back.texture.data, m.texture.data);  // assimp's PLY reader follows TextureFile
  ExpectSameCorners(m, back);
}

TEST(WritePly, NormalsAreUnitAndOutward) {
  const TriangleMesh box = MakeBox(Eigen::Vector3f(1, 2, 3));
  const std::vector<Eigen::Vector3f> n = VertexNormals(box);
  ASSERT_EQ(n.size(), box.vertices.size());
  for (size_t i = 0; i < n.size(); ++i) {
    EXPECT_NEAR(n[i].norm(), 1.0f, 1e-6f);
    EXPECT_GT(n[i].dot(box.vertices[i]), 0.0f);
  }
  TriangleMesh bad = box;
  bad.faces.emplace_back(0, 1, 999);
  TempDir dir;
  EXPECT_THROW(WritePly(dir / "bad.ply", bad, 1000.0), std::runtime_error);
  EXPECT_FALSE(std::filesystem::exists(dir / "bad.ply"));
}

}  // namespace
}  // namespace gtforge
