// Render mode "path" end to end: the spec keys (ranges, errors naming the key), materials from
// glTF 2.0 / OBJ-MTL files and their seeded per-object draws, radiance maps, and the guarantee
// that only rgb/ changes: every other file of a dataset is byte-identical to mode "fast".
#include <gtest/gtest.h>

#include <fstream>
#include <opencv2/imgcodecs.hpp>

#include "formats/image_io.h"
#include "formats/mesh_io.h"
#include "formats/scene_spec_json.h"
#include "tests/test_util.h"
#include "tools/pipelines/dataset_generator.h"

namespace gtforge {
namespace {

using nlohmann::json;

SceneSpec Parse(const json& j, const std::filesystem::path& base = testing::SourceDir()) {
  return ParseSceneSpecJson(j, base, "spec.json");
}

json PathSpec() {
  json j = testing::SmallSpec();
  j["render"] = {{"mode", "path"}, {"spp", 4}, {"max_bounces", 2}};
  return j;
}

TEST(PathRenderSpec, ParsesModeLightsEnvironmentAndMaterials) {
  json j = PathSpec();
  j["render"]["exposure"] = 0.5;
  j["render"]["environment"] = {{"color", {0.2, 0.3, 2.5}}, {"intensity", 1.5}};
  j["lights"] = json::parse(R"([{"type": "spot", "position": [0, 0, 1], "direction": [0, 0, -2],
      "cone_deg": 20, "falloff_deg": 4, "intensity": 3, "color": [1, 0.5, 0.25]},
      {"type": "quad", "size": [0.2, 0.4], "intensity": 5}])");
  j["models"][0]["material"] = {{"metallic", 1}, {"roughness_range", {0.1, 0.3}}, {"color_jitter", 0.2}};
  j["render"]["lens"] = {{"aperture_radius", 0.004}, {"focus_distance", 0.75}};
  j["render"]["sensor_noise"] = {{"read", 0.002}, {"shot", 0.01}};
  const SceneSpec s = Parse(j);
  EXPECT_EQ(s.render.lens_radius, 0.004);
  EXPECT_EQ(s.render.focus_distance, 0.75);
  EXPECT_EQ(s.render.noise_read, 0.002);
  EXPECT_EQ(s.render.noise_shot, 0.01);
  EXPECT_EQ(s.render.mode, RenderMode::kPath);
  EXPECT_EQ(s.render.spp, 4);
  EXPECT_EQ(s.render.max_bounces, 2);
  EXPECT_EQ(s.render.exposure, 0.5);
  EXPECT_FLOAT_EQ((*s.render.environment.color)[2], 2.5f);
  ASSERT_EQ(s.lights.size(), 2u);
  EXPECT_EQ(s.lights[0].type, LightType::kSpot);
  EXPECT_NEAR(s.lights[0].direction.z(), -1.0, 1e-12);  // normalised
  EXPECT_EQ(s.lights[1].type, LightType::kQuad);
  EXPECT_EQ(s.models[0].material.metallic.value(), 1.0);
  EXPECT_EQ(s.models[0].material.roughness_range->y(), 0.3);
}

TEST(PathRenderSpec, ErrorsNameTheKey) {
  const auto error = [](const std::function<void(json&)>& edit) {
    json j = PathSpec();
    edit(j);
    return testing::ErrorOf([&] { Parse(j); });
  };
  const auto has = [](const std::string& message, const std::string& part) {
    return message.find(part) != std::string::npos ? ::testing::AssertionSuccess()
                                                   : ::testing::AssertionFailure() << message;
  };
  EXPECT_TRUE(has(error([](json& j) { j["render"] = {{"spp", 16}}; }), "render.spp: needs \"mode\": \"path\""));
  EXPECT_TRUE(has(error([](json& j) { j["render"]["mode"] = "pbr"; }), "render.mode: unknown render mode \"pbr\""));
  EXPECT_TRUE(has(error([](json& j) { j["render"]["spp"] = 0; }), "render.spp: expected an integer in [1, 65536], got 0"));
  EXPECT_TRUE(has(error([](json& j) { j["render"]["supersample"] = 2; }), "render.supersample: is for mode fast"));
  EXPECT_TRUE(has(error([](json& j) { j["render"]["lens"] = {{"aperture_radius", 0.01}}; }),
                  "render.lens: missing required key \"focus_distance\""));
  EXPECT_TRUE(has(error([](json& j) { j["render"]["lens"] = {{"aperture_radius", 0.01}, {"focus_distance", 0}}; }),
                  "render.lens.focus_distance: must be in (0, 10000), got 0"));
  EXPECT_TRUE(has(error([](json& j) { j["render"]["sensor_noise"] = {{"read", -1}}; }),
                  "render.sensor_noise.read: must be in [0, 1], got -1"));
  EXPECT_TRUE(has(error([](json& j) { j["render"]["environment"] = {{"map", "README.md"}}; }),
                  "render.environment.map: expected an equirect .exr or .hdr file"));
  EXPECT_TRUE(has(error([](json& j) { j["render"]["environment"] = {{"color", {1, -1, 0}}}; }),
                  "render.environment.color[1]: expected a finite number in [0, 1e+06], got -1"));
  EXPECT_TRUE(has(error([](json& j) { j["lights"] = json::parse(R"([{"type": "area"}])"); }),
                  "lights[0].type: unknown light type \"area\""));
  EXPECT_TRUE(has(error([](json& j) { j["lights"] = json::parse(R"([{"type": "spot", "cone_deg": 10, "falloff_deg": 20}])"); }),
                  "lights[0]: falloff_deg must be <= cone_deg"));
  EXPECT_TRUE(has(error([](json& j) { j["lights"] = json::parse(R"([{"size": [1, 1]}])"); }),
                  "lights[0].size: unknown key"));
  EXPECT_TRUE(has(error([](json& j) { j["lights"] = json::parse(R"([{"type": "quad", "direction": [0, 0, 0]}])"); }),
                  "lights[0].direction: expected a non-zero direction"));
  EXPECT_TRUE(has(error([](json& j) { j["models"][0]["material"] = {{"roughness", 1.5}}; }),
                  "models[0].material.roughness: expected a finite number in [0, 1], got 1.5"));
  EXPECT_TRUE(has(error([](json& j) { j["models"][0]["material"] = {{"metallic_range", {0.8, 0.2}}}; }),
                  "models[0].material.metallic_range: min must be <= max"));
  EXPECT_TRUE(has(error([](json& j) { j["models"][0]["material"] = {{"roughness", 0.2}, {"roughness_range", {0, 1}}}; }),
                  "give roughness or roughness_range, not both"));
  // Mode fast (the default) refuses what it would ignore.
  EXPECT_TRUE(has(error([](json& j) { j.erase("render"); j["models"][0]["material"] = {{"roughness", 0.2}}; }),
                  "models[0].material: materials need"));
  EXPECT_TRUE(has(error([](json& j) { j.erase("render"); j["lights"] = json::parse(R"([{"type": "spot"}])"); }),
                  "lights[0].type: spot and quad lights need"));
  EXPECT_TRUE(has(error([](json& j) { j.erase("render"); j["lights"] = json::parse(R"([{"color": [1, 0, 0]}])"); }),
                  "lights[0].color: light colours need"));
}

TEST(PathRenderMaterials, GltfFactorsAndMtlNsKsAreRead) {
  testing::TempDir dir;
  // One triangle; the buffer is 3 float3 positions + 3 uint16 indices (base64 below).
  const float pos[9] = {0, 0, 0, 1, 0, 0, 0, 1, 0};
  const uint16_t idx[4] = {0, 1, 2, 0};
  std::string bytes(reinterpret_cast<const char*>(pos), sizeof(pos));
  bytes.append(reinterpret_cast<const char*>(idx), sizeof(idx));
  std::ofstream(dir / "tri.bin", std::ios::binary) << bytes;
  std::ofstream(dir / "tri.gltf") << R"({"asset": {"version": "2.0"}, "scene": 0, "scenes": [{"nodes": [0]}],
    "nodes": [{"mesh": 0}], "meshes": [{"primitives": [{"attributes": {"POSITION": 0}, "indices": 1, "material": 0}]}],
    "materials": [{"pbrMetallicRoughness": {"baseColorFactor": [0.9, 0.2, 0.1, 1], "metallicFactor": 0.8, "roughnessFactor": 0.3}}],
    "buffers": [{"uri": "tri.bin", "byteLength": 44}],
    "bufferViews": [{"buffer": 0, "byteOffset": 0, "byteLength": 36}, {"buffer": 0, "byteOffset": 36, "byteLength": 6}],
    "accessors": [{"bufferView": 0, "componentType": 5126, "count": 3, "type": "VEC3", "min": [0, 0, 0], "max": [1, 1, 0]},
                  {"bufferView": 1, "componentType": 5123, "count": 3, "type": "SCALAR"}]})";
  const TriangleMesh g = LoadMesh(dir / "tri.gltf");
  EXPECT_FLOAT_EQ(g.metallic, 0.8f);
  EXPECT_FLOAT_EQ(g.roughness, 0.3f);
  EXPECT_FLOAT_EQ(g.base_color.x(), 0.9f);
  std::ofstream(dir / "tri.mtl") << "newmtl shiny\nKd 0.2 0.4 0.6\nKs 0.5 0.5 0.5\nNs 100\n";
  std::ofstream(dir / "tri.obj") << "mtllib tri.mtl\nv 0 0 0\nv 1 0 0\nv 0 1 0\nusemtl shiny\nf 1 2 3\n";
  const TriangleMesh o = LoadMesh(dir / "tri.obj");
  EXPECT_NEAR(o.roughness, std::pow(2.0 / 102.0, 0.25), 1e-5);  // Blinn-Phong -> Beckmann alpha -> roughness
  EXPECT_FLOAT_EQ(o.specular, 0.5f);
  EXPECT_FLOAT_EQ(o.metallic, 0.0f);
  EXPECT_FLOAT_EQ(o.base_color.y(), 0.4f);
}

TEST(PathRenderMaterials, PerObjectDrawsAreSeededAndInRange) {
  json j = PathSpec();
  j["models"][0]["material"] = {{"metallic", 1}, {"roughness_range", {0.1, 0.3}}, {"color_jitter", 0.2}};
  const SceneSpec spec = Parse(j);
  const DatasetGenerator gen(spec);
  std::vector<const TriangleMesh*> meshes;
  for (int i = 0; i < gen.library().size(); ++i) meshes.push_back(&gen.library().mesh(i));
  const ScenePlan plan = gen.PlanScene(0);
  const auto a = ResolveMaterials(plan.instances, meshes, MaterialSpecsByMesh(spec), spec.seed, 0);
  const auto b = ResolveMaterials(plan.instances, meshes, MaterialSpecsByMesh(spec), spec.seed, 0);
  const auto c = ResolveMaterials(plan.instances, meshes, MaterialSpecsByMesh(spec), spec.seed, 1);
  ASSERT_EQ(a.size(), plan.instances.size());
  int torus = 0, differs = 0;
  for (size_t i = 0; i < a.size(); ++i) {
    EXPECT_EQ(a[i].roughness, b[i].roughness);
    EXPECT_EQ(a[i].color_scale, b[i].color_scale);
    if (plan.instances[i].mesh != 0) {
      EXPECT_EQ(a[i].color_scale, Eigen::Vector3f::Ones());  // no jitter asked for
      continue;
    }
    ++torus;
    EXPECT_EQ(a[i].metallic, 1.0f);
    EXPECT_GE(a[i].roughness, 0.1f);
    EXPECT_LE(a[i].roughness, 0.3f);
    EXPECT_LE((a[i].color_scale - Eigen::Vector3f::Ones()).cwiseAbs().maxCoeff(), 0.2f + 1e-6f);
    differs += a[i].roughness != c[i].roughness;
  }
  EXPECT_GT(torus, 0);
  EXPECT_GT(differs, 0);  // another scene draws again
}

TEST(PathRenderMaps, ExrAndHdrRadianceMapsReadBack) {
  testing::TempDir dir;
  ImageF map(8, 4, 3);
  for (size_t i = 0; i < map.data.size(); ++i) map.data[i] = 0.01f * i + 0.5f * (i % 3);
  WriteExrRgb(dir / "sky.exr", map);
  EXPECT_EQ(ReadRadianceMap(dir / "sky.exr").data, map.data);
  cv::Mat bgr(4, 8, CV_32FC3);
  for (int y = 0; y < 4; ++y)
    for (int x = 0; x < 8; ++x)
      for (int k = 0; k < 3; ++k) bgr.at<cv::Vec3f>(y, x)[2 - k] = map.at(x, y, k);
  ASSERT_TRUE(cv::imwrite((dir / "sky.hdr").string(), bgr));
  const ImageF hdr = ReadRadianceMap(dir / "sky.hdr");
  ASSERT_EQ(hdr.width, 8);
  for (size_t i = 0; i < map.data.size(); ++i) EXPECT_NEAR(hdr.data[i], map.data[i], 0.01 * map.data[i] + 0.02);  // RGBE
  map.data[5] = -1;
  WriteExrRgb(dir / "bad.exr", map);
  EXPECT_NE(testing::ErrorOf([&] { ReadRadianceMap(dir / "bad.exr"); }).find("pixel (1, 0) has radiance"), std::string::npos);
}

TEST(PathRenderDataset, OnlyRgbDiffersFromModeFast) {
  testing::TempDir dir;
  json fast_json = testing::SmallSpec();
  fast_json["scenes"] = 1;
  json path_json = fast_json;
  path_json["render"] = {{"mode", "path"}, {"spp", 4}, {"max_bounces", 2}, {"denoise", true},
                         {"lens", {{"aperture_radius", 0.01}, {"focus_distance", 0.6}}},
                         {"sensor_noise", {{"read", 0.01}, {"shot", 0.002}}}};  // RGB only
  std::ofstream(dir / "fast.json") << fast_json.dump();
  std::ofstream(dir / "path.json") << path_json.dump();
  GeneratorOptions o;
  o.threads = 2;
  o.output = dir / "fast";
  DatasetGenerator(ParseSceneSpec(dir / "fast.json")).Run(o);
  o.output = dir / "path";
  const GenerationSummary s = DatasetGenerator(ParseSceneSpec(dir / "path.json")).Run(o);
  EXPECT_GT(s.rgb_noise_max, 0);
  const auto fast = testing::Snapshot(dir / "fast"), path = testing::Snapshot(dir / "path");
  int rgb = 0, noisy = 0, same = 0;
  for (const auto& [name, bytes] : path) {
    if (name.find("rgb_noisy/") != std::string::npos) {
      ++noisy;
      continue;
    }
    if (name.find(".gtforge-manifest") != std::string::npos) continue;
    ASSERT_TRUE(fast.count(name)) << name;
    if (name.find("/rgb/") != std::string::npos) {
      ++rgb;
      EXPECT_NE(bytes, fast.at(name)) << name;
      continue;
    }
    EXPECT_EQ(bytes, fast.at(name)) << name;
    ++same;
  }
  EXPECT_EQ(rgb, 3);
  EXPECT_EQ(noisy, 3);
  EXPECT_GT(same, 20);
  EXPECT_EQ(path.size(), fast.size() + noisy);
}

}  // namespace
}  // namespace gtforge
