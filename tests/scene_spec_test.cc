// Scene spec JSON: the sample parses, every validation error names the file and key path.
#include "formats/scene_spec_json.h"

#include <gtest/gtest.h>

#include <cstdlib>
#include <fstream>
#include <iostream>
#include <functional>

#include "tests/test_util.h"

namespace gtforge {
namespace {

namespace fs = std::filesystem;
using nlohmann::json;
using testing::TempDir;

void Touch(const fs::path& p) {
  fs::create_directories(p.parent_path());
  std::ofstream(p) << "x";
}

void WriteText(const fs::path& p, const std::string& text) { std::ofstream(p) << text; }

// A valid spec whose (dummy) mesh files exist under `dir`.
json Base(const TempDir& dir) {
  for (const char* f : {"models/a.ply", "models/b.ply", "models/cone.ply"}) Touch(dir / f);
  return json::parse(R"({
    "seed": 3, "scenes": 2, "frames_per_scene": 4,
    "camera": {"K": [500, 0, 319.5, 0, 500, 239.5, 0, 0, 1], "width": 640, "height": 480},
    "models": [{"obj_id": 1, "path": "models/a.ply"}, {"obj_id": 2, "path": "models/b.ply", "scale": 0.001}],
    "distractors": [{"path": "models/cone.ply"}],
    "objects": [{"obj_id": 2, "R": [1, 0, 0, 0, 1, 0, 0, 0, 1], "t": [0, 0, 0.02]}],
    "placement": {"count": 3, "obj_ids": [1, 2], "num_distractors": 1},
    "cameras": {"type": "hemisphere", "distance": [0.5, 1.0], "elevation_deg": [20, 70]},
    "render": {"supersample": 2}
  })");
}

SceneSpec Parse(const TempDir& dir, const json& j) {
  const fs::path p = dir / "spec.json";
  WriteText(p, j.dump(2));
  return ParseSceneSpec(p);
}

// The error message of parsing `j`, or "" when it parses.
std::string ErrorOf(const TempDir& dir, const json& j) {
  try {
    Parse(dir, j);
  } catch (const std::runtime_error& e) {
    return e.what();
  }
  return "";
}

TEST(SceneSpec, SampleParses) {
  // The demo spec, against dummy copies of the mesh files it names.
  TempDir dir;
  fs::copy_file(testing::SourceDir() / "samples" / "scene.json", dir / "scene.json");
  const json sample = json::parse(std::ifstream(dir / "scene.json"));
  for (const auto& m : sample["models"]) Touch(dir / m["path"].get<std::string>());
  for (const auto& m : sample["distractors"]) Touch(dir / m["path"].get<std::string>());
  const SceneSpec s = ParseSceneSpec(dir / "scene.json");
  ASSERT_EQ(s.models.size(), 3u);
  EXPECT_EQ(s.models[0].obj_id, 1);
  EXPECT_EQ(s.models[2].obj_id, 3);
  EXPECT_EQ(s.models[0].path, (dir / "models" / "torus.ply").string());
  EXPECT_EQ(s.distractors.size(), 1u);
  EXPECT_EQ(s.camera.width, 640);
  EXPECT_DOUBLE_EQ(s.camera.fx, 572.4);
  EXPECT_DOUBLE_EQ(s.camera.cy, 239.5);
  EXPECT_EQ(s.cameras.mode, CameraMode::kHemisphere);
  EXPECT_DOUBLE_EQ(s.cameras.distance[1], 1.1);
  EXPECT_DOUBLE_EQ(s.cameras.elevation_range_deg[0], 30);
  EXPECT_EQ(s.frames_per_scene, 8);
  EXPECT_EQ(s.num_scenes, 2);
  EXPECT_EQ(s.seed, 7u);
  ASSERT_EQ(s.objects.size(), 1u);
  EXPECT_DOUBLE_EQ(s.objects[0].world_from_model.translation.z(), 0.025);
  EXPECT_EQ(s.placement.count, 5);
  EXPECT_EQ(s.placement.num_distractors, 2);
  EXPECT_EQ(s.lights.size(), 2u);
  EXPECT_EQ(s.render.supersample, 2);
  EXPECT_TRUE(s.has_support);
  EXPECT_EQ(s.source, (dir / "scene.json").string());
}

TEST(SceneSpec, SampleInTreeParsesWhenModelsArePresent) {
  const fs::path spec = testing::SourceDir() / "samples" / "scene.json";
  const json sample = json::parse(std::ifstream(spec));
  for (const auto& m : sample["models"])
    ASSERT_TRUE(fs::exists(spec.parent_path() / m["path"].get<std::string>())) << "sample meshes missing";
  EXPECT_EQ(ParseSceneSpec(spec).models.size(), 3u);
}

TEST(SceneSpec, ValidBaseAndDefaults) {
  TempDir dir;
  const SceneSpec s = Parse(dir, Base(dir));
  EXPECT_EQ(s.seed, 3u);
  EXPECT_DOUBLE_EQ(s.models[1].scale, 0.001);
  EXPECT_TRUE(fs::path(s.models[0].path).is_absolute());
  EXPECT_EQ(s.split, "train_pbr");
  EXPECT_DOUBLE_EQ(s.depth_scale, 0.1);
  EXPECT_EQ(s.lights.size(), 1u);  // no "lights": one default light
  EXPECT_EQ(s.placement.obj_ids, (std::vector<int>{1, 2}));
  EXPECT_DOUBLE_EQ(s.placement.area.x(), 0.6);
}

TEST(SceneSpec, CameraForms) {
  TempDir dir;
  json j = Base(dir);
  j["camera"] = {{"fov_deg", 90}, {"width", 100}, {"height", 50}};
  SceneSpec s = Parse(dir, j);
  EXPECT_NEAR(s.camera.fx, 50.0, 1e-9);
  EXPECT_DOUBLE_EQ(s.camera.cx, 49.5);
  j["camera"] = {{"fx", 400}, {"fy", 410}, {"cx", 10}, {"cy", 20}, {"width", 100}, {"height", 50}};
  s = Parse(dir, j);
  EXPECT_DOUBLE_EQ(s.camera.fy, 410);
  EXPECT_DOUBLE_EQ(s.camera.cy, 20);
}

TEST(SceneSpec, SupportOff) {
  TempDir dir;
  json j = Base(dir);
  j["support"] = nullptr;
  EXPECT_FALSE(Parse(dir, j).has_support);
  j["support"] = false;
  EXPECT_FALSE(Parse(dir, j).has_support);
  j["support"] = {{"visible", false}, {"size", {2, 3}}};
  const SceneSpec s = Parse(dir, j);
  EXPECT_TRUE(s.has_support);
  EXPECT_FALSE(s.support.visible);
  EXPECT_DOUBLE_EQ(s.support.size.y(), 3);
}

TEST(SceneSpec, ExplicitCamerasSetFrameCount) {
  TempDir dir;
  json j = Base(dir);
  j.erase("frames_per_scene");
  j["cameras"] = json::parse(R"({"type": "explicit", "poses": [
      {"cam_from_world": [1, 0, 0, 0.1, 0, -1, 0, 0.2, 0, 0, -1, 1, 0, 0, 0, 1]},
      {"R": [1, 0, 0, 0, 1, 0, 0, 0, 1], "t": [0, 0, 1]}]})");
  const SceneSpec s = Parse(dir, j);
  EXPECT_EQ(s.cameras.mode, CameraMode::kExplicit);
  EXPECT_EQ(s.frames_per_scene, 2);
  ASSERT_EQ(s.cameras.cam_from_world.size(), 2u);
  EXPECT_DOUBLE_EQ(s.cameras.cam_from_world[0].translation.y(), 0.2);
  EXPECT_DOUBLE_EQ(s.cameras.cam_from_world[0].rotation(1, 1), -1);
  j["frames_per_scene"] = 2;  // consistent: fine
  EXPECT_EQ(Parse(dir, j).frames_per_scene, 2);
}

TEST(SceneSpec, ExactMessageForTypeError) {
  TempDir dir;
  json j = Base(dir);
  j["models"][1]["obj_id"] = "a";
  EXPECT_EQ(ErrorOf(dir, j), (dir / "spec.json").string() + ": models[1].obj_id: expected an integer, got \"a\"");
}

struct ErrorCase {
  const char* name;
  std::function<void(json&)> edit;
  std::vector<std::string> expect;  // substrings of the message
};

TEST(SceneSpec, ValidationErrorsNameKeyPathAndRange) {
  const std::vector<ErrorCase> cases = {
      {"typo camera key", [](json& j) { j["camera"]["Kk"] = 1; }, {"camera.Kk: unknown key (did you mean \"K\"?)"}},
      {"typo top key", [](json& j) { j["modles"] = j["models"]; }, {"modles: unknown key (did you mean \"models\"?)"}},
      {"typo nested key", [](json& j) { j["placement"]["min_gpa"] = 1; }, {"placement.min_gpa", "\"min_gap\""}},
      {"typo render key", [](json& j) { j["render"]["supersampel"] = 2; }, {"render.supersampel", "\"supersample\""}},
      {"far-off key lists valid keys", [](json& j) { j["render"]["zzzzzzzzzzzz"] = 2; },
       {"render.zzzzzzzzzzzz: unknown key (valid keys: mode, supersample, normals, depth_exr, spp, max_bounces, exposure, clamp, denoise, environment, lens, sensor_noise)"}},
      {"fx <= 0", [](json& j) { j["camera"]["K"][0] = 0; }, {"camera.K[0]", "fx must be > 0"}},
      {"fy <= 0", [](json& j) { j["camera"]["K"][4] = -5; }, {"camera.K[4]", "fy must be > 0"}},
      {"K last row", [](json& j) { j["camera"]["K"][8] = 2; }, {"camera.K", "[fx, 0, cx, 0, fy, cy, 0, 0, 1]"}},
      {"K size", [](json& j) { j["camera"]["K"] = {1, 2}; }, {"camera.K: expected 9 numbers, got 2"}},
      {"K and fov", [](json& j) { j["camera"]["fov_deg"] = 60; }, {"camera: give exactly one of"}},
      {"fov range", [](json& j) { j["camera"].erase("K"); j["camera"]["fov_deg"] = 180; },
       {"camera.fov_deg", "(0, 180)"}},
      {"width 0", [](json& j) { j["camera"]["width"] = 0; }, {"camera.width", "[1, 65535]", "got 0"}},
      {"height missing", [](json& j) { j["camera"].erase("height"); }, {"camera: missing required key \"height\""}},
      {"no camera", [](json& j) { j.erase("camera"); }, {"missing required key \"camera\""}},
      {"duplicate obj_id", [](json& j) { j["models"][1]["obj_id"] = 1; },
       {"models[1].obj_id", "duplicate obj_id 1 (also models[0])"}},
      {"obj_id 0", [](json& j) { j["models"][0]["obj_id"] = 0; }, {"models[0].obj_id", "[1, 999999]"}},
      {"obj_id float", [](json& j) { j["models"][0]["obj_id"] = 1.5; }, {"models[0].obj_id: expected an integer, got 1.5"}},
      {"scale <= 0", [](json& j) { j["models"][1]["scale"] = -1; }, {"models[1].scale", "must be > 0"}},
      {"no models", [](json& j) { j["models"] = json::array(); }, {"models: at least one model"}},
      {"models missing", [](json& j) { j.erase("models"); }, {"missing required key \"models\""}},
      {"missing model file", [](json& j) { j["models"][1]["path"] = "models/nope.ply"; },
       {"models[1].path: file not found", "nope.ply"}},
      {"missing distractor", [](json& j) { j["distractors"][0]["path"] = "gone.ply"; }, {"distractors[0].path: file not found"}},
      {"supersample 9", [](json& j) { j["render"]["supersample"] = 9; }, {"render.supersample", "[1, 8]", "got 9"}},
      {"supersample 0", [](json& j) { j["render"]["supersample"] = 0; }, {"render.supersample", "[1, 8]"}},
      {"normals type", [](json& j) { j["render"]["normals"] = 1; }, {"render.normals: expected true or false, got 1"}},
      {"frames 0", [](json& j) { j["frames_per_scene"] = 0; }, {"frames_per_scene", "[1, 999999]"}},
      {"scenes string", [](json& j) { j["scenes"] = "two"; }, {"scenes: expected an integer, got \"two\""}},
      {"seed negative", [](json& j) { j["seed"] = -1; }, {"seed: expected a non-negative integer"}},
      {"split path", [](json& j) { j["split"] = "../x"; }, {"split: expected a folder name"}},
      {"depth_scale", [](json& j) { j["depth_scale"] = 0; }, {"depth_scale: must be > 0"}},
      {"placement obj_ids", [](json& j) { j["placement"]["obj_ids"] = {1, 7}; },
       {"placement.obj_ids[1]", "obj_id 7 is not in models (valid: 1, 2)"}},
      {"placement distractors", [](json& j) { j.erase("distractors"); }, {"placement.num_distractors", "must be 0"}},
      {"placement area", [](json& j) { j["placement"]["area"] = {0.5, 0}; }, {"placement.area[1]", "> 0"}},
      {"placement max_tries", [](json& j) { j["placement"]["max_tries"] = 0; }, {"placement.max_tries", "[1, "}},
      {"placement gap", [](json& j) { j["placement"]["min_gap"] = -0.1; }, {"placement.min_gap", ">= 0"}},
      {"object obj_id", [](json& j) { j["objects"][0]["obj_id"] = 9; }, {"objects[0].obj_id", "obj_id 9 is not in models"}},
      {"object not rotation", [](json& j) { j["objects"][0]["R"] = {1, 0, 0, 0, 1, 0, 0, 0, 1.01}; },
       {"objects[0].R", "orthonormal", "tolerance 0.0001"}},
      {"object reflection", [](json& j) { j["objects"][0]["R"] = {1, 0, 0, 0, 1, 0, 0, 0, -1}; },
       {"objects[0].R", "det +1"}},
      {"object matrix last row", [](json& j) {
         j["objects"][0] = {{"obj_id", 1}, {"world_from_model", {1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1, 0, 0, 0, 1, 1}}};
       }, {"objects[0].world_from_model", "last row must be [0, 0, 0, 1]"}},
      {"object both forms", [](json& j) {
         j["objects"][0]["world_from_model"] = {1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1};
       }, {"objects[0]: give either world_from_model"}},
      {"object t size", [](json& j) { j["objects"][0]["t"] = {0, 0}; }, {"objects[0].t: expected 3 numbers, got 2"}},
      {"elevation 0", [](json& j) { j["cameras"]["elevation_deg"] = {0, 50}; }, {"cameras.elevation_deg[0]", "(0, 90]"}},
      {"elevation order", [](json& j) { j["cameras"]["elevation_deg"] = {60, 50}; }, {"cameras.elevation_deg", "min must be <= max"}},
      {"distance order", [](json& j) { j["cameras"]["distance"] = {1.0, 0.5}; }, {"cameras.distance", "min must be <= max"}},
      {"distance zero", [](json& j) { j["cameras"]["distance"] = {0, 0.5}; }, {"cameras.distance[0]", "must be > 0"}},
      {"orbit elevation", [](json& j) { j["cameras"] = {{"type", "orbit"}, {"elevation_deg", 95}}; },
       {"cameras.elevation_deg", "(0, 90]", "got 95"}},
      {"orbit radius", [](json& j) { j["cameras"] = {{"type", "orbit"}, {"radius", 0}}; }, {"cameras.radius", "must be > 0"}},
      {"orbit wrong key", [](json& j) { j["cameras"] = {{"type", "orbit"}, {"raduis", 1}}; },
       {"cameras.raduis: unknown key (did you mean \"radius\"?)"}},
      {"jitter", [](json& j) { j["cameras"]["jitter_deg"] = 90; }, {"cameras.jitter_deg", "[0, 90)"}},
      {"camera type", [](json& j) { j["cameras"]["type"] = "orbitt"; }, {"cameras.type", "did you mean \"orbit\""}},
      {"camera type missing", [](json& j) { j["cameras"].erase("type"); }, {"cameras: missing required key \"type\""}},
      {"explicit zero poses", [](json& j) { j.erase("frames_per_scene"); j["cameras"] = {{"type", "explicit"}, {"poses", json::array()}}; },
       {"cameras.poses", "at least 1 pose"}},
      {"explicit frame mismatch", [](json& j) {
         j["cameras"] = json::parse(R"({"type": "explicit", "poses": [{"R": [1,0,0,0,1,0,0,0,1], "t": [0,0,1]}]})");
       }, {"frames_per_scene", "must equal the number of explicit camera poses (1), got 4"}},
      {"light intensity", [](json& j) { j["lights"] = json::parse(R"([{"intensity": -1}])"); }, {"lights[0].intensity", ">= 0"}},
      {"ambient", [](json& j) { j["ambient"] = 2; }, {"ambient", "[0, 1]"}},
      {"background color", [](json& j) { j["background"] = {{"color", {0, 0, 1.5}}}; }, {"background.color[2]", "[0, 1]"}},
      {"background image", [](json& j) { j["background"] = {{"images", {"nope.png"}}}; }, {"background.images[0]", "file not found"}},
      {"support size", [](json& j) { j["support"] = {{"size", {1, -1}}}; }, {"support.size[1]", "> 0"}},
      {"support type", [](json& j) { j["support"] = 3; }, {"support: expected an object, got 3"}},
      {"top-level array", [](json& j) { j = json::array(); }, {"expected an object"}},
  };
  for (const auto& c : cases) {
    SCOPED_TRACE(c.name);
    TempDir dir;
    json j = Base(dir);
    c.edit(j);
    const std::string msg = ErrorOf(dir, j);
    ASSERT_FALSE(msg.empty()) << "expected an error";
    if (std::getenv("GTFORGE_SHOW_MESSAGES")) std::cerr << msg << "\n";
    EXPECT_EQ(msg.rfind((dir / "spec.json").string() + ": ", 0), 0u) << msg;
    for (const auto& part : c.expect) EXPECT_NE(msg.find(part), std::string::npos) << msg << "\nmissing: " << part;
  }
}

TEST(SceneSpec, SyntaxErrorNamesFileAndLine) {
  TempDir dir;
  const fs::path p = dir / "bad.json";
  WriteText(p, "{\n  \"seed\": 1,\n  \"scenes\": ,\n}\n");
  try {
    ParseSceneSpec(p);
    FAIL() << "expected an error";
  } catch (const std::runtime_error& e) {
    const std::string msg = e.what();
    if (std::getenv("GTFORGE_SHOW_MESSAGES")) std::cerr << msg << "\n";
    EXPECT_EQ(msg.rfind(p.string() + ": JSON syntax error at line 3, column 13", 0), 0u) << msg;
  }
}

TEST(SceneSpec, MissingFileAndJsonEntryPoint) {
  EXPECT_THROW(ParseSceneSpec("/nonexistent/spec.json"), std::runtime_error);
  TempDir dir;
  json j = Base(dir);
  j["render"]["supersample"] = 20;
  try {
    ParseSceneSpecJson(j, dir.path(), "inline.json");
    FAIL();
  } catch (const std::runtime_error& e) {
    EXPECT_EQ(std::string(e.what()).rfind("inline.json: render.supersample", 0), 0u) << e.what();
  }
  j["render"]["supersample"] = 1;
  EXPECT_EQ(ParseSceneSpecJson(j, dir.path(), "inline.json").source, "inline.json");
}

TEST(SceneSpec, EditDistance) {
  EXPECT_EQ(EditDistance("Kk", "K"), 1);
  EXPECT_EQ(EditDistance("kitten", "sitting"), 3);
  EXPECT_EQ(EditDistance("", "abc"), 3);
  EXPECT_EQ(EditDistance("FX", "fx"), 0);
}

}  // namespace
}  // namespace gtforge
