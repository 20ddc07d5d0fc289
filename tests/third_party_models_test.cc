// Real meshes nobody here wrote (Debian's assimp-testmodels) load and render through
// `gtforge render`: every model is seen in every frame, textured ones show their texture.
#include <gtest/gtest.h>

#include <nlohmann/json.hpp>
#include <set>

#include "formats/atomic_file.h"
#include "formats/bop_io.h"
#include "formats/image_io.h"
#include "formats/mesh_io.h"
#include "tests/test_util.h"

namespace gtforge {
namespace {

namespace fs = std::filesystem;

struct Model {
  std::string file;
  bool textured;
};

void PrintTo(const Model& m, std::ostream* os) { *os << m.file; }

class ThirdPartyModel : public ::testing::TestWithParam<Model> {};

TEST_P(ThirdPartyModel, LoadsAndRendersVisibly) {
  const fs::path path = testing::AssimpModelsDir() / GetParam().file;
  ASSERT_TRUE(fs::exists(path)) << path << ": install Debian's assimp-testmodels";
  const TriangleMesh mesh = LoadMesh(path);
  EXPECT_EQ(!mesh.texture.empty(), GetParam().textured);
  const double extent = (mesh.Max() - mesh.Min()).maxCoeff();
  ASSERT_GT(extent, 0);
  // Scale to a 12 cm object at the world origin; look at it from an orbit.
  nlohmann::json spec = {
      {"seed", 3}, {"scenes", 1}, {"frames_per_scene", 3},
      {"camera", {{"fov_deg", 50}, {"width", 160}, {"height", 120}}},
      {"models", {{{"obj_id", 1}, {"path", path.string()}, {"scale", 0.12 / extent}}}},
      {"support", nullptr},
      {"objects", {{{"obj_id", 1}, {"R", {1, 0, 0, 0, 1, 0, 0, 0, 1}}, {"t", {0, 0, 0}}}}},
      {"cameras", {{"type", "orbit"}, {"radius", 0.4}, {"elevation_deg", 30}}},
      {"lights", {{{"position", {0.5, 0.3, 1.0}}, {"intensity", 0.8}}}},
      {"background", {{"color", {0, 0, 0}}}}};
  testing::TempDir dir;
  WriteFileAtomic(dir / "spec.json", spec.dump());
  const auto r = testing::RunGtforge("render '" + (dir / "spec.json").string() + "' -q -o '" +
                                     (dir / "ds").string() + "'");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  const fs::path scene = dir / "ds" / "train_pbr" / "000000";
  const auto gt_info = ReadSceneGtInfo(scene / "scene_gt_info.json");
  ASSERT_EQ(gt_info.size(), 3u);
  for (const auto& [im_id, infos] : gt_info) {
    ASSERT_EQ(infos.size(), 1u);
    EXPECT_GT(infos[0].px_count_visib, 300) << GetParam().file << " frame " << im_id;
    // Nothing occludes a lone object: every in-image silhouette pixel is visible.
    EXPECT_EQ(infos[0].px_count_visib, infos[0].px_count_valid);
    EXPECT_LE(infos[0].px_count_visib, infos[0].px_count_all);
  }
  if (GetParam().textured) {
    // The texture shows: many distinct colours inside the mask (a flat colour gives a few).
    const Image8 rgb = ReadPng8(scene / "rgb" / "000000.png");
    const Image8 mask = ReadPng8(scene / "mask_visib" / "000000_000000.png");
    std::set<int> colours;
    for (int y = 0; y < rgb.height; ++y)
      for (int x = 0; x < rgb.width; ++x)
        if (mask.at(x, y)) colours.insert(rgb.at(x, y, 0) << 16 | rgb.at(x, y, 1) << 8 | rgb.at(x, y, 2));
    EXPECT_GT(colours.size(), 50u);
  }
}

INSTANTIATE_TEST_SUITE_P(
    AssimpTestModels, ThirdPartyModel,
    ::testing::Values(Model{"PLY/cube.ply", false}, Model{"PLY/cube_binary.ply", false},
                      Model{"PLY/Wuson.ply", false}, Model{"OBJ/spider.obj", true},
                      Model{"STL/Spider_binary.stl", false}, Model{"FBX/box.fbx", false},
                      Model{"glTF2/BoxTextured-glTF/BoxTextured.gltf", true},
                      Model{"glTF2/BoxTextured-glTF-Binary/BoxTextured.glb", true}),
    [](const ::testing::TestParamInfo<Model>& info) {
      std::string name = info.param.file;
      for (char& c : name) if (!isalnum(static_cast<unsigned char>(c))) c = '_';
      return name;
    });

}  // namespace
}  // namespace gtforge
