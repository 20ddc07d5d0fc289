// Per-scene environment randomisation of render mode "path" (tools/pipelines/path_environment.h):
// the spec keys and their errors, draws seeded by (seed, scene) and in range, every map checked
// before anything renders, camera rays that miss showing the drawn map's texel at the drawn
// rotation times the drawn intensity (computed here from the map's convention), images
// byte-identical for 1 and 2 threads and for a shard, and the fixed form rendering the bytes of
// an Environment built directly from the file; per-scene light draws (intensity_range,
// color_jitter, position_jitter) seeded and in range, fixed lights untouched.
#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <set>

#include "formats/image_io.h"
#include "formats/scene_spec_json.h"
#include "render/renderer.h"
#include "tests/test_util.h"
#include "tools/pipelines/dataset_generator.h"

namespace gtforge {
namespace {

using nlohmann::json;
namespace fs = std::filesystem;

// An 8 x 4 map of distinct texels (texel (x, y) channel k = 0.1 + 0.2 x + 0.05 y + 0.01 k).
ImageF DistinctTexels() {
  ImageF map(8, 4, 3);
  for (int y = 0; y < 4; ++y)
    for (int x = 0; x < 8; ++x)
      for (int k = 0; k < 3; ++k) map.at(x, y, k) = 0.1f + 0.2f * x + 0.05f * y + 0.01f * k;
  return map;
}

json PathSpec(const json& environment) {
  json j = testing::SmallSpec();
  j["frames_per_scene"] = 1;
  j["render"] = {{"mode", "path"}, {"spp", 4}, {"max_bounces", 1}, {"environment", environment}};
  return j;
}

SceneSpec Parse(const json& j, const fs::path& base) { return ParseSceneSpecJson(j, base, "spec.json"); }

class PathEnvironment : public ::testing::Test {
 protected:
  void SetUp() override {
    WriteExrRgb(dir_ / "a.exr", DistinctTexels());
    ImageF b = DistinctTexels();
    for (float& v : b.data) v = 2.0f - v;
    WriteExrRgb(dir_ / "b.exr", b);
  }
  json Randomised() const {
    return {{"maps", {"a.exr", "b.exr"}}, {"rotation_deg_range", {-180, 180}}, {"intensity_range", {0.25, 2}}};
  }
  testing::TempDir dir_;
};

TEST_F(PathEnvironment, SpecKeysAndErrorsNameTheKey) {
  const SceneSpec s = Parse(PathSpec(Randomised()), dir_.path());
  ASSERT_EQ(s.render.environment.maps.size(), 2u);
  EXPECT_EQ(fs::path(s.render.environment.maps[1]).filename(), "b.exr");
  EXPECT_EQ(s.render.environment.rotation_deg_range->x(), -180);
  EXPECT_EQ(s.render.environment.intensity_range->y(), 2);
  const auto error = [&](const json& env) { return testing::ErrorOf([&] { Parse(PathSpec(env), dir_.path()); }); };
  const auto has = [](const std::string& message, const std::string& part) {
    return message.find(part) != std::string::npos ? ::testing::AssertionSuccess()
                                                   : ::testing::AssertionFailure() << message;
  };
  EXPECT_TRUE(has(error({{"map", "a.exr"}, {"maps", {"a.exr"}}}), "render.environment: give one of color, map or maps"));
  EXPECT_TRUE(has(error({{"maps", json::array()}}), "render.environment.maps: expected at least one map"));
  EXPECT_TRUE(has(error({{"maps", {"a.exr", "missing.hdr"}}}), "render.environment.maps[1]: file not found"));
  EXPECT_TRUE(has(error({{"color", {1, 1, 1}}, {"rotation_deg_range", {0, 10}}}),
                  "render.environment.rotation_deg_range: needs map or maps"));
  EXPECT_TRUE(has(error({{"map", "a.exr"}, {"intensity", 1}, {"intensity_range", {0, 1}}}),
                  "give intensity or intensity_range, not both"));
  EXPECT_TRUE(has(error({{"map", "a.exr"}, {"rotation_deg_range", {90, 10}}}),
                  "render.environment.rotation_deg_range: min must be <= max"));
}

TEST_F(PathEnvironment, DrawsAreSeededPerSceneAndInRange) {
  const EnvironmentSpec e = Parse(PathSpec(Randomised()), dir_.path()).render.environment;
  std::set<int> maps;
  std::set<double> rotations;
  for (int scene = 0; scene < 40; ++scene) {
    const EnvironmentDraw d = DrawEnvironment(e, 11, scene), again = DrawEnvironment(e, 11, scene);
    EXPECT_EQ(d.map, again.map);
    EXPECT_EQ(d.rotation_deg, again.rotation_deg);
    EXPECT_EQ(d.intensity, again.intensity);
    EXPECT_GE(d.rotation_deg, -180);
    EXPECT_LT(d.rotation_deg, 180);
    EXPECT_GE(d.intensity, 0.25);
    EXPECT_LT(d.intensity, 2);
    maps.insert(d.map);
    rotations.insert(d.rotation_deg);
  }
  EXPECT_EQ(maps, (std::set<int>{0, 1}));
  EXPECT_EQ(rotations.size(), 40u);
  EXPECT_NE(DrawEnvironment(e, 12, 0).rotation_deg, DrawEnvironment(e, 11, 0).rotation_deg);  // another seed
  const EnvironmentSpec fixed = Parse(PathSpec({{"map", "a.exr"}, {"rotation_deg", 30}, {"intensity", 0.5}}), dir_.path()).render.environment;
  EXPECT_FALSE(EnvironmentRandomised(fixed));
  EXPECT_TRUE(EnvironmentRandomised(e));
  for (int scene : {0, 5}) {
    const EnvironmentDraw d = DrawEnvironment(fixed, 11, scene);
    EXPECT_EQ(d.map, 0);
    EXPECT_EQ(d.rotation_deg, 30);
    EXPECT_EQ(d.intensity, 0.5);
  }
}

TEST_F(PathEnvironment, EveryMapIsCheckedBeforeRenderingAndTheErrorNamesIt) {
  ImageF bad = DistinctTexels();
  bad.at(3, 2, 1) = -0.5f;
  WriteExrRgb(dir_ / "bad.exr", bad);
  std::ofstream(dir_ / "corrupt.hdr") << "not a radiance file";
  const auto error = [&](const json& maps) {
    return testing::ErrorOf([&] { DatasetGenerator g(Parse(PathSpec({{"maps", maps}}), dir_.path())); });
  };
  const std::string negative = error({"a.exr", "b.exr", "bad.exr"});
  EXPECT_NE(negative.find("render.environment.maps[2]"), std::string::npos) << negative;
  EXPECT_NE(negative.find((dir_ / "bad.exr").string()), std::string::npos) << negative;
  EXPECT_NE(negative.find("pixel (3, 2) has radiance"), std::string::npos) << negative;
  const std::string corrupt = error({"corrupt.hdr", "a.exr"});
  EXPECT_NE(corrupt.find("render.environment.maps[0]"), std::string::npos) << corrupt;
  EXPECT_NE(corrupt.find("corrupt.hdr"), std::string::npos) << corrupt;
}

// The texel of an 8 x 4 map seen along world direction d for a map turned by rot (radians):
// u = (atan2(y, x) - rot) / 2 pi wrapped to [0, 1), v = acos(z) / pi (docs/scene_spec.md).
Eigen::Vector2i TexelAlong(const Eigen::Vector3d& d, double rot) {
  double u = (std::atan2(d.y(), d.x()) - rot) / (2 * M_PI);
  u -= std::floor(u);
  const double v = std::acos(std::clamp(d.z(), -1.0, 1.0)) / M_PI;
  return {std::min(7, int(u * 8)), std::min(3, int(v * 4))};
}

TEST_F(PathEnvironment, MissRaysShowTheDrawnTexelTimesTheDrawnIntensity) {
  json j = PathSpec(Randomised());
  j["support"] = {{"visible", false}};
  j["placement"]["area"] = {0.6, 0.6};
  const SceneSpec spec = Parse(j, dir_.path());
  const DatasetGenerator gen(spec);
  const ImageF a = DistinctTexels();
  std::set<int> drawn_maps;
  for (int scene : {0, 1, 2, 3}) {
    const EnvironmentDraw draw = DrawEnvironment(spec.render.environment, spec.seed, scene);
    drawn_maps.insert(draw.map);
    const ScenePlan plan = gen.PlanScene(scene);
    const RayScene rays(gen.library(), plan.instances);
    const Rigid3& pose = plan.cam_from_world.at(0);
    const PathTraceResult r = gen.PathTraceRgb(plan, rays, 0, 2);
    RenderOptions exact;
    exact.rgb = false;
    const FrameBuffers fb = RenderFrame(rays, spec.camera, pose, exact);
    const Rigid3 world_from_cam = Inverse(pose);
    const double rot = draw.rotation_deg * M_PI / 180;
    int checked = 0;
    for (int y = 1; y + 1 < spec.camera.height; ++y) {
      for (int x = 1; x + 1 < spec.camera.width; ++x) {
        bool clear = true;  // the pixel and its neighbours miss every object
        for (int dy = -1; dy <= 1; ++dy)
          for (int dx = -1; dx <= 1; ++dx) clear = clear && fb.instance.at(x + dx, y + dy) < 0;
        if (!clear) continue;
        Eigen::Vector2i t(-1, -1);
        bool one_texel = true;  // the whole pixel footprint sees one texel
        for (const Eigen::Vector2d& p : {Eigen::Vector2d(x, y), Eigen::Vector2d(x - 0.5, y - 0.5), Eigen::Vector2d(x + 0.5, y - 0.5),
                                         Eigen::Vector2d(x - 0.5, y + 0.5), Eigen::Vector2d(x + 0.5, y + 0.5)}) {
          const Eigen::Vector2i ti = TexelAlong((world_from_cam.rotation * spec.camera.RayDirection(p.x(), p.y())).normalized(), rot);
          one_texel = one_texel && (t.x() < 0 || ti == t);
          t = ti;
        }
        if (!one_texel) continue;
        for (int k = 0; k < 3; ++k) {
          const double texel = draw.map == 0 ? a.at(t.x(), t.y(), k) : 2.0 - a.at(t.x(), t.y(), k);
          ASSERT_NEAR(r.radiance.at(x, y, k), draw.intensity * texel, 1e-5 * draw.intensity * texel)
              << "scene " << scene << " pixel " << x << "," << y;
        }
        ++checked;
      }
    }
    EXPECT_GT(checked, 1000) << "scene " << scene;
  }
  EXPECT_EQ(drawn_maps.size(), 2u);  // both maps are exercised by these scenes
}

TEST_F(PathEnvironment, FixedFormRendersTheBytesOfTheEnvironmentBuiltFromTheFile) {
  const SceneSpec spec = Parse(PathSpec({{"map", "b.exr"}, {"rotation_deg", 30}, {"intensity", 0.6}}), dir_.path());
  const DatasetGenerator gen(spec);
  const ScenePlan plan = gen.PlanScene(1);
  const RayScene rays(gen.library(), plan.instances);
  const PathTraceResult r = gen.PathTraceRgb(plan, rays, 0, 2);
  // As versions before randomisation built it: one Environment from the file, for every scene.
  const Environment direct(ReadRadianceMap(dir_ / "b.exr"), 0.6f, static_cast<float>(30 * M_PI / 180.0));
  const PathRenderSetup setup = MakePathRenderSetup(spec);
  PathTraceOptions o = MakePathOptions(spec, setup, direct, plan.scene_id, 0, 1);
  std::vector<const TriangleMesh*> meshes;
  for (int i = 0; i < gen.library().size(); ++i) meshes.push_back(&gen.library().mesh(i));
  o.materials = ResolveMaterials(plan.instances, meshes, MaterialSpecsByMesh(spec), spec.seed, plan.scene_id);
  const PathTraceResult d = PathTraceFrame(rays, spec.camera, plan.cam_from_world.at(0), o);
  EXPECT_EQ(r.radiance.data, d.radiance.data);
  EXPECT_EQ(r.rgb.data, d.rgb.data);
}

TEST_F(PathEnvironment, LightDrawsAreSeededPerSceneAndInRange) {
  json j = PathSpec({{"color", {0.2, 0.2, 0.2}}});
  j["lights"] = json::parse(R"([{"type": "spot", "position": [0.2, -0.1, 1.4], "intensity_range": [2, 6],
      "color": [1, 0.8, 0.6], "color_jitter": 0.25, "position_jitter": [0.1, 0.2, 0]},
      {"position": [0, 0, 2], "intensity": 1.5, "color": [0.5, 0.5, 1]}])");
  const SceneSpec spec = Parse(j, dir_.path());
  std::set<float> reds;
  for (int scene = 0; scene < 30; ++scene) {
    const std::vector<PathLight> l = ScenePathLights(spec, scene), again = ScenePathLights(spec, scene);
    ASSERT_EQ(l.size(), 2u);
    EXPECT_EQ(l[0].radiance, again[0].radiance);
    EXPECT_EQ(l[0].position, again[0].position);
    // radiance = colour x (1 + U(-0.25, 0.25)) x U(2, 6) per channel
    const Eigen::Vector3f color(1, 0.8f, 0.6f);
    for (int k = 0; k < 3; ++k) {
      EXPECT_GE(l[0].radiance[k], color[k] * 0.75f * 2 - 1e-5f);
      EXPECT_LE(l[0].radiance[k], color[k] * 1.25f * 6 + 1e-5f);
    }
    EXPECT_LE(std::abs(l[0].position.x() - 0.2f), 0.1f + 1e-6f);
    EXPECT_LE(std::abs(l[0].position.y() + 0.1f), 0.2f + 1e-6f);
    EXPECT_EQ(l[0].position.z(), 1.4f);
    reds.insert(l[0].radiance[0]);
    EXPECT_EQ(l[1].radiance, Eigen::Vector3f(0.5f, 0.5f, 1) * 1.5f);  // not randomised: as given
    EXPECT_EQ(l[1].position, Eigen::Vector3f(0, 0, 2));
    EXPECT_EQ(MakePathOptions(spec, MakePathRenderSetup(spec), Environment(Eigen::Vector3f::Ones()), scene, 0, 1).lights[0].radiance,
              l[0].radiance);
  }
  EXPECT_EQ(reds.size(), 30u);
  EXPECT_NE(DescribeLightDraws(spec, 0).find("light 0: radiance ("), std::string::npos);
  EXPECT_EQ(DescribeLightDraws(spec, 0).find("light 1"), std::string::npos);
  json fast = testing::SmallSpec();
  fast["lights"][0].erase("intensity");
  fast["lights"][0]["intensity_range"] = {1, 2};
  EXPECT_NE(testing::ErrorOf([&] { Parse(fast, dir_.path()); }).find("lights[0].intensity_range: light randomisation needs"),
            std::string::npos);
}

// Records the render log's notes.
struct Notes : ProgressReporter {
  void Begin(const std::string&, long long) override {}
  void Advance(long long) override {}
  void End() override {}
  void Note(const std::string& message) override { lines.push_back(message); }
  std::vector<std::string> lines;
};

TEST_F(PathEnvironment, ImagesAreIdenticalForThreadsAndShardsAndTheDrawIsLogged) {
  std::ofstream(dir_ / "spec.json") << PathSpec(Randomised()).dump();
  const DatasetGenerator gen(ParseSceneSpec(dir_ / "spec.json"));
  GeneratorOptions o;
  o.threads = 1;
  o.output = dir_ / "one";
  Notes notes;
  gen.Run(o, notes);
  o.threads = 2;
  o.output = dir_ / "two";
  gen.Run(o);
  o.output = dir_ / "sharded";
  o.shard = Shard{1, 2};
  gen.Run(o);
  const auto one = testing::Snapshot(dir_ / "one"), two = testing::Snapshot(dir_ / "two");
  ASSERT_EQ(one.size(), two.size());
  for (const auto& [name, bytes] : one) {
    if (name.find(".gtforge-manifest") != std::string::npos) continue;
    EXPECT_EQ(bytes, two.at(name)) << name;
  }
  const std::string rgb = "train_pbr/000001/rgb/000000.png";
  const auto shard = testing::Snapshot(ShardFolder(dir_ / "sharded", Shard{1, 2}));
  ASSERT_TRUE(shard.count(rgb) && one.count(rgb));
  EXPECT_EQ(shard.at(rgb), one.at(rgb));
  EXPECT_NE(one.at(rgb), one.at("train_pbr/000000/rgb/000000.png"));
  const EnvironmentSpec& e = gen.spec().render.environment;
  ASSERT_EQ(notes.lines.size(), 2u);
  for (int scene : {0, 1})
    EXPECT_EQ(notes.lines[scene], "scene " + std::to_string(scene) + ": " + DescribeEnvironmentDraw(e, DrawEnvironment(e, 11, scene)));
}

}  // namespace
}  // namespace gtforge
