// gtforge render end to end: masks, gt_info against a brute-force count, BOP round trip,
// determinism across thread counts, resume after an interrupted run, bad inputs.
#include <gtest/gtest.h>

#include <fstream>
#include <map>
#include <nlohmann/json.hpp>

#include "formats/atomic_file.h"
#include "formats/bop_io.h"
#include "formats/image_io.h"
#include "formats/scene_spec_json.h"
#include "formats/sixd_io.h"
#include "tests/test_util.h"
#include "tools/pipelines/dataset_generator.h"

namespace gtforge {
namespace {

namespace fs = std::filesystem;
using testing::CountFiles;
using testing::RunGtforge;
using testing::Snapshot;
using testing::SmallSpec;
using testing::TempDir;

// A small, fast spec on the demo models: 2 scenes x 3 frames at 128x96.
fs::path WriteSpec(const TempDir& dir, const nlohmann::json& spec, const std::string& name = "spec.json") {
  const fs::path p = dir / name;
  WriteFileAtomic(p, spec.dump(2));
  return p;
}

TEST(RenderDataset, MasksPartitionVisiblePixelsAndGtInfoMatchesBruteForce) {
  TempDir dir;
  const SceneSpec spec = ParseSceneSpec(WriteSpec(dir, SmallSpec()));
  const DatasetGenerator gen(spec);
  const ScenePlan plan = gen.PlanScene(0);
  const SceneRays rays(gen.library(), plan);
  const RayScene& scene = rays.all;
  const PinholeCamera& cam = spec.camera;
  const int W = cam.width, H = cam.height;
  for (int im = 0; im < spec.frames_per_scene; ++im) {
    const RenderedFrame f = gen.Render(plan, rays, im, 2);
    ASSERT_EQ(f.masks_visib.size(), plan.annotated.size());
    // mask_visib are disjoint, and with the support plane and distractors they cover exactly
    // the pixels whose first hit is an annotated object.
    for (int y = 0; y < H; ++y) {
      for (int x = 0; x < W; ++x) {
        int owners = 0;
        for (size_t g = 0; g < f.masks_visib.size(); ++g) {
          owners += f.masks_visib[g].at(x, y);
          if (f.masks_visib[g].at(x, y)) {
            EXPECT_TRUE(f.masks[g].at(x, y)) << "mask must contain mask_visib";
          }
        }
        const int inst = f.buffers.instance.at(x, y);
        const bool annotated = std::find(plan.annotated.begin(), plan.annotated.end(), inst) != plan.annotated.end();
        ASSERT_EQ(owners, annotated ? 1 : 0) << "pixel " << x << "," << y;
      }
    }
    // Brute force: one independent single ray per canvas pixel against each object alone.
    const Rigid3 world_from_cam = Inverse(plan.cam_from_world[im]);
    const Eigen::Vector3f origin = world_from_cam.translation.cast<float>();
    for (size_t g = 0; g < plan.annotated.size(); ++g) {
      const RayScene alone = scene.Only(plan.annotated[g]);
      int all = 0, visib = 0, valid = 0, min_x = 1 << 30, min_y = 1 << 30, max_x = -(1 << 30), max_y = -(1 << 30);
      for (int y = -H; y < 2 * H; ++y) {
        for (int x = -W; x < 2 * W; ++x) {
          const Eigen::Vector3f d = (world_from_cam.rotation * cam.RayDirection(x, y)).cast<float>();
          if (alone.Intersect(origin, d).instance < 0) continue;
          ++all;
          min_x = std::min(min_x, x), max_x = std::max(max_x, x);
          min_y = std::min(min_y, y), max_y = std::max(max_y, y);
          if (x >= 0 && x < W && y >= 0 && y < H) {
            ASSERT_TRUE(f.masks[g].at(x, y));
            valid += f.buffers.depth.at(x, y) > 0;
            visib += f.buffers.instance.at(x, y) == plan.annotated[g];
          }
        }
      }
      const GtInfo& info = f.gt_info[g];
      EXPECT_EQ(info.px_count_all, all);
      EXPECT_EQ(info.px_count_valid, valid);
      EXPECT_EQ(info.px_count_visib, visib);
      EXPECT_DOUBLE_EQ(info.visib_fract, all ? double(visib) / all : 0.0);
      if (visib > 0) {
        EXPECT_EQ(info.bbox_obj, (std::array<int, 4>{min_x, min_y, max_x - min_x, max_y - min_y}));
      } else {
        EXPECT_EQ(info.bbox_obj, (std::array<int, 4>{-1, -1, -1, -1}));
        EXPECT_EQ(info.bbox_visib, (std::array<int, 4>{-1, -1, -1, -1}));
      }
    }
  }
}

TEST(RenderDataset, WritesBopLayoutThatReadsBackWithoutLoss) {
  TempDir dir;
  const fs::path spec_file = WriteSpec(dir, SmallSpec());
  const fs::path out = dir / "ds";
  const auto r = RunGtforge("render '" + spec_file.string() + "' -o '" + out.string() + "' -j 2 -q");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  EXPECT_NE(r.output.find("6 frame(s)"), std::string::npos) << r.output;
  EXPECT_FALSE(fs::exists(out / ".gtforge_partial"));
  EXPECT_FALSE(fs::exists(dir / ".ds.gtforge-partial")) << "the staging folder became the dataset";
  const BopCamera cam = ReadBopCamera(out / "camera.json");
  EXPECT_EQ(cam.camera.width, 128);
  EXPECT_DOUBLE_EQ(cam.camera.fx, 150);
  const auto infos = ReadModelsInfo(out / "models" / "models_info.json");
  ASSERT_EQ(infos.size(), 3u);
  for (int obj = 1; obj <= 3; ++obj) {
    char name[32];
    std::snprintf(name, sizeof(name), "obj_%06d.ply", obj);
    EXPECT_TRUE(fs::exists(out / "models" / name)) << name;
  }
  // Recompute what the files should hold in process and compare after the JSON round trip.
  const SceneSpec spec = ParseSceneSpec(spec_file);
  const DatasetGenerator gen(spec);
  for (int s = 0; s < 2; ++s) {
    char scene_name[16];
    std::snprintf(scene_name, sizeof(scene_name), "%06d", s);
    const fs::path scene_dir = out / "train_pbr" / scene_name;
    const BopScene bop = ReadBopSceneFolder(scene_dir);
    const ScenePlan plan = gen.PlanScene(s);
    const SceneRays rays(gen.library(), plan);
    ASSERT_EQ(bop.gt.size(), 3u);
    for (int im = 0; im < 3; ++im) {
      const RenderedFrame f = gen.Render(plan, rays, im, 1);
      ASSERT_EQ(bop.gt.at(im).size(), f.gt.size());
      for (size_t g = 0; g < f.gt.size(); ++g) {
        EXPECT_EQ(bop.gt.at(im)[g].obj_id, f.gt[g].obj_id);
        EXPECT_LT((bop.gt.at(im)[g].cam_from_model.rotation - f.gt[g].cam_from_model.rotation).norm(), 1e-12);
        EXPECT_LT((bop.gt.at(im)[g].cam_from_model.translation - f.gt[g].cam_from_model.translation).norm(), 1e-12);
        EXPECT_EQ(bop.gt_info.at(im)[g].bbox_obj, f.gt_info[g].bbox_obj);
        EXPECT_EQ(bop.gt_info.at(im)[g].px_count_all, f.gt_info[g].px_count_all);
        char mask_name[32];
        std::snprintf(mask_name, sizeof(mask_name), "%06d_%06zu.png", im, g);
        const Image8 visib = ReadPng8(scene_dir / "mask_visib" / mask_name);
        const Image8 full = ReadPng8(scene_dir / "mask" / mask_name);
        for (size_t i = 0; i < visib.data.size(); ++i) {
          ASSERT_EQ(visib.data[i], f.masks_visib[g].data[i] * 255);
          ASSERT_EQ(full.data[i], f.masks[g].data[i] * 255);
        }
      }
      EXPECT_TRUE(bop.camera.at(im).cam_from_world.has_value());
      char depth_name[16];
      std::snprintf(depth_name, sizeof(depth_name), "%06d.png", im);
      const Image16 depth = ReadPng16(scene_dir / "depth" / depth_name);
      for (size_t i = 0; i < depth.data.size(); ++i) {
        const double mm = depth.data[i] * bop.camera.at(im).depth_scale;
        ASSERT_NEAR(mm, f.buffers.depth.data[i] * 1000.0, 0.5 * bop.camera.at(im).depth_scale + 1e-6);
      }
    }
  }
  EXPECT_FALSE(ReadTestTargets(out / "test_targets_bop19.json").empty());
}

TEST(RenderDataset, ByteIdenticalForOneAndTwoThreadsAndAfterResume) {
  TempDir dir;
  const fs::path spec_file = WriteSpec(dir, SmallSpec());
  const std::string spec_arg = "render '" + spec_file.string() + "' -q -o ";
  ASSERT_EQ(RunGtforge(spec_arg + "'" + (dir / "t1").string() + "' -j 1").exit_code, 0);
  ASSERT_EQ(RunGtforge(spec_arg + "'" + (dir / "t2").string() + "' -j 2").exit_code, 0);
  const auto t1 = Snapshot(dir / "t1");
  EXPECT_EQ(t1, Snapshot(dir / "t2"));
  // Interrupted after 4 frames (scene 0 complete, scene 1 started), then resumed.
  const auto killed = RunGtforge(spec_arg + "'" + (dir / "r").string() + "' -j 2 --stop-after-frames 4");
  ASSERT_EQ(killed.exit_code, 75) << killed.output;
  EXPECT_FALSE(fs::exists(dir / "r" / "camera.json"));
  const auto again = RunGtforge(spec_arg + "'" + (dir / "r").string() + "' -j 2");
  EXPECT_EQ(again.exit_code, 1) << "a non-empty folder needs --resume or --overwrite";
  const auto resumed = RunGtforge(spec_arg + "'" + (dir / "r").string() + "' -j 1 --resume");
  ASSERT_EQ(resumed.exit_code, 0) << resumed.output;
  EXPECT_NE(resumed.output.find("(4 resumed)"), std::string::npos) << resumed.output;
  EXPECT_EQ(t1, Snapshot(dir / "r"));
}

TEST(RenderDataset, SixdLayoutHoldsTheSameAnnotationsAsBop) {
  TempDir dir;
  nlohmann::json spec = SmallSpec();
  spec["scenes"] = 1;
  const fs::path spec_file = WriteSpec(dir, spec);
  const std::string run = "render '" + spec_file.string() + "' -q -j 2 -o ";
  ASSERT_EQ(RunGtforge(run + "'" + (dir / "bop").string() + "'").exit_code, 0);
  const auto r = RunGtforge(run + "'" + (dir / "sixd").string() + "' --layout sixd");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  const fs::path sixd = dir / "sixd", scene = sixd / "train_pbr" / "00";
  EXPECT_DOUBLE_EQ(ReadSixdCamera(sixd / "camera.yml").camera.fx, 150);
  EXPECT_EQ(ReadSixdModelsInfo(sixd / "models" / "models_info.yml").size(), 3u);
  EXPECT_TRUE(fs::exists(sixd / "models" / "obj_01.ply"));
  EXPECT_TRUE(fs::exists(scene / "rgb" / "0002.png"));
  EXPECT_TRUE(fs::exists(scene / "depth" / "0002.png"));
  EXPECT_TRUE(fs::exists(scene / "mask_visib" / "0002_00.png"));
  const BopScene bop = ReadBopSceneFolder(dir / "bop" / "train_pbr" / "000000");
  const SixdGt gt = ReadSixdGt(scene / "gt.yml");
  const auto info = ReadSixdInfo(scene / "info.yml");
  ASSERT_EQ(gt.poses.size(), bop.gt.size());
  for (const auto& [im, poses] : bop.gt) {
    ASSERT_EQ(gt.poses.at(im).size(), poses.size());
    for (size_t g = 0; g < poses.size(); ++g) {
      EXPECT_EQ(gt.poses.at(im)[g].obj_id, poses[g].obj_id);
      EXPECT_LT((gt.poses.at(im)[g].cam_from_model.translation - poses[g].cam_from_model.translation).norm(), 1e-9);
      EXPECT_EQ(gt.obj_bb.at(im)[g], bop.gt_info.at(im)[g].bbox_obj);
    }
    EXPECT_LT((info.at(im).K - bop.camera.at(im).K).norm(), 1e-9);
  }
}

// Each case: spec edits, expected words in the message. Exit 1, no output folder.
struct BadInput {
  std::string name;
  std::function<void(nlohmann::json&, const TempDir&)> edit;
  std::string expect;
};

TEST(RenderDataset, BadInputsFailClearlyAndWriteNothing) {
  const std::vector<BadInput> cases = {
      {"missing mesh", [](nlohmann::json& j, const TempDir&) { j["models"][0]["path"] = "/nonexistent/mesh.ply"; }, "nonexistent/mesh.ply"},
      {"corrupt mesh", [](nlohmann::json& j, const TempDir& d) {
         WriteFileAtomic(d / "corrupt.ply", "ply\nformat binary_little_endian 1.0\nelement vertex 99\nproperty float x\n\x01\x02garbage");
         j["models"][0]["path"] = (d / "corrupt.ply").string(); }, "corrupt.ply"},
      {"NaN vertex", [](nlohmann::json& j, const TempDir& d) {
         WriteFileAtomic(d / "nan.ply", "ply\nformat ascii 1.0\nelement vertex 3\nproperty float x\nproperty float y\n"
                         "property float z\nelement face 1\nproperty list uchar int vertex_indices\nend_header\n"
                         "0 0 0\n1 0 0\nnan 1 0\n3 0 1 2\n");
         j["models"][0]["path"] = (d / "nan.ply").string(); }, "nan.ply"},
      {"no faces", [](nlohmann::json& j, const TempDir& d) {
         WriteFileAtomic(d / "points.ply", "ply\nformat ascii 1.0\nelement vertex 3\nproperty float x\nproperty float y\nproperty float z\nend_header\n0 0 0\n1 0 0\n0 1 0\n");
         j["models"][0]["path"] = (d / "points.ply").string(); }, "points.ply"},
      {"fx <= 0", [](nlohmann::json& j, const TempDir&) { j["camera"]["K"][0] = 0; }, "camera"},
      {"duplicate obj_id", [](nlohmann::json& j, const TempDir&) { j["models"][1]["obj_id"] = 1; }, "obj_id"},
      {"unknown key", [](nlohmann::json& j, const TempDir&) { j["framez_per_scene"] = 2; }, "frames_per_scene"},
  };
  for (const BadInput& c : cases) {
    TempDir dir;
    nlohmann::json spec = SmallSpec();
    c.edit(spec, dir);
    const fs::path spec_file = WriteSpec(dir, spec);
    const auto r = RunGtforge("render '" + spec_file.string() + "' -q -o '" + (dir / "out").string() + "'");
    EXPECT_EQ(r.exit_code, 1) << c.name << ": " << r.output;
    EXPECT_NE(r.output.find(c.expect), std::string::npos) << c.name << ": " << r.output;
    EXPECT_EQ(std::count(r.output.begin(), r.output.end(), '\n'), 1) << c.name << ": one line: " << r.output;
    EXPECT_FALSE(fs::exists(dir / "out")) << c.name;
  }
}

TEST(RenderDataset, RefusesANonEmptyOutputFolder) {
  TempDir dir;
  const fs::path spec_file = WriteSpec(dir, SmallSpec());
  fs::create_directories(dir / "out");
  WriteFileAtomic(dir / "out" / "precious.txt", "keep me");
  const auto r = RunGtforge("render '" + spec_file.string() + "' -q -o '" + (dir / "out").string() + "'");
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_NE(r.output.find("not empty"), std::string::npos) << r.output;
  const auto o = RunGtforge("render '" + spec_file.string() + "' -q --overwrite -o '" + (dir / "out").string() + "'");
  EXPECT_EQ(o.exit_code, 1) << "--overwrite must not delete a folder that is not a dataset";
  EXPECT_EQ(ReadFileBytes(dir / "out" / "precious.txt"), "keep me");
  EXPECT_EQ(CountFiles(dir / "out"), 1);
}

}  // namespace
}  // namespace gtforge
