// gtforge export pvnet end to end on a small rendered dataset: counts, contiguous numbering,
// pose NPY bytes against scene_gt.json, camera.txt against cam_K, masks against mask_visib,
// the model in metres, and bad inputs that must leave nothing behind.
#include <gtest/gtest.h>

#include <cstdlib>
#include <cstring>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>

#include "formats/atomic_file.h"
#include "formats/image_io.h"
#include "formats/mesh_io.h"
#include "tools/pipelines/pvnet_export.h"
#include "tests/test_util.h"

namespace gtforge {
namespace {

namespace fs = std::filesystem;
using nlohmann::json;
using testing::RunGtforge;
using testing::TempDir;

// Renders a 128x96 dataset, 1 scene x 4 frames, with the three demo objects (some repeated).
fs::path RenderSmallDataset(const TempDir& dir, const std::string& rgb_format = "png") {
  const std::string models = (testing::SourceDir() / "samples" / "models").string();
  const json spec = json::parse(R"({
    "seed": 5, "scenes": 1, "frames_per_scene": 4,
    "camera": {"K": [150, 0, 63.5, 0, 151, 47.5, 0, 0, 1], "width": 128, "height": 96},
    "models": [{"obj_id": 1, "path": ")" + models + R"(/torus.ply"},
               {"obj_id": 2, "path": ")" + models + R"(/box.obj"},
               {"obj_id": 3, "path": ")" + models + R"(/sphere.ply"}],
    "placement": {"count": 4, "num_distractors": 0, "area": [0.35, 0.35]},
    "cameras": {"type": "hemisphere", "distance": [0.45, 0.7], "elevation_deg": [25, 70]},
    "lights": [{"position": [0.4, -0.3, 1.5], "intensity": 0.8}]
  })");
  WriteFileAtomic(dir / "spec.json", spec.dump(2));
  const fs::path ds = dir / "ds";
  const auto r = RunGtforge("render '" + (dir / "spec.json").string() + "' -o '" + ds.string() +
                            "' -j 2 -q --rgb-format " + rgb_format);
  EXPECT_EQ(r.exit_code, 0) << r.output;
  return ds;
}

json ReadJson(const fs::path& p) { return json::parse(ReadFileBytes(p)); }

struct Expected {
  int im_id, gt_id;
};

// The export rule, restated: im_id order; the object's annotations; none -> skip; several ->
// skip, or the largest px_count_visib (lowest gt_id on ties); px_count_visib 0 -> skip.
std::vector<Expected> ExpectedFrames(const fs::path& scene, int obj_id, bool most_visible) {
  const json gt = ReadJson(scene / "scene_gt.json"), info = ReadJson(scene / "scene_gt_info.json");
  std::map<int, std::string> ims;  // numeric im_id order
  for (const auto& [key, v] : gt.items()) ims[std::stoi(key)] = key;
  std::vector<Expected> out;
  for (const auto& [im, key] : ims) {
    int best = -1, best_px = 0, count = 0;
    for (size_t g = 0; g < gt[key].size(); ++g) {
      if (gt[key][g]["obj_id"] != obj_id) continue;
      ++count;
      const int px = info[key][g]["px_count_visib"];
      if (best < 0 || px > best_px) best = static_cast<int>(g), best_px = px;
    }
    if (count == 0 || (count > 1 && !most_visible) || best_px == 0) continue;
    out.push_back({im, best});
  }
  return out;
}

Image8 Mask(const Image8& m) {
  Image8 b(m.width, m.height, 1);
  for (size_t i = 0; i < b.data.size(); ++i) b.data[i] = m.data[i * m.channels] != 0;
  return b;
}

std::vector<double> Numbers(const fs::path& p) {
  std::istringstream in(ReadFileBytes(p));
  std::vector<double> v;
  for (double x; in >> x;) v.push_back(x);
  return v;
}

TEST(PvnetExport, EndToEndOnARenderedScene) {
  TempDir dir;
  const fs::path ds = RenderSmallDataset(dir);
  const fs::path scene = ds / "train_pbr" / "000000";
  // The object with the most exported images under --several most-visible.
  int obj = 1;
  for (int o : {2, 3})
    if (ExpectedFrames(scene, o, true).size() > ExpectedFrames(scene, obj, true).size()) obj = o;
  const std::vector<Expected> expected = ExpectedFrames(scene, obj, true);
  ASSERT_GT(expected.size(), 0u);

  const fs::path out = dir / "pvnet";
  const auto r = RunGtforge("export pvnet '" + ds.string() + "' --scene 0 --obj-id " + std::to_string(obj) +
                            " --several most-visible -j 2 -o '" + out.string() + "'");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  EXPECT_NE(r.output.find(std::to_string(expected.size()) + " image(s)"), std::string::npos) << r.output;
  EXPECT_EQ(testing::CountFiles(out / "rgb"), static_cast<int>(expected.size()));
  EXPECT_EQ(testing::CountFiles(out / "mask"), static_cast<int>(expected.size()));
  EXPECT_EQ(testing::CountFiles(out / "pose"), static_cast<int>(expected.size()));
  for (const auto& e : fs::directory_iterator(dir.path()))
    EXPECT_EQ(e.path().filename().string().find(".gtforge-staging"), std::string::npos) << e.path();

  // camera.txt equals cam_K.
  const json cams = ReadJson(scene / "scene_camera.json");
  const std::vector<double> K = Numbers(out / "camera.txt");
  ASSERT_EQ(K.size(), 9u);
  for (int i = 0; i < 9; ++i) EXPECT_DOUBLE_EQ(K[i], cams[std::to_string(expected[0].im_id)]["cam_K"][i].get<double>());

  // diameter.txt and model.ply in metres.
  const json info = ReadJson(ds / "models" / "models_info.json");
  const std::vector<double> diameter = Numbers(out / "diameter.txt");
  ASSERT_EQ(diameter.size(), 1u);
  EXPECT_NEAR(diameter[0], info[std::to_string(obj)]["diameter"].get<double>() / 1000, 1e-9);
  EXPECT_EQ(ReadFileBytes(out / "model.ply").rfind("ply\nformat ascii 1.0\n", 0), 0u);
  const TriangleMesh m_out = LoadMesh(out / "model.ply", 1.0);
  const TriangleMesh m_bop = LoadMesh(ds / "models" / ("obj_00000" + std::to_string(obj) + ".ply"), 0.001);
  EXPECT_NEAR((m_out.Max() - m_bop.Max()).norm(), 0, 1e-7);
  EXPECT_NEAR((m_out.Min() - m_bop.Min()).norm(), 0, 1e-7);
  EXPECT_EQ(Numbers(out / "fps.txt").size(), 8u * 3);
  EXPECT_EQ(Numbers(out / "corners.txt").size(), 8u * 3);

  const json gt = ReadJson(scene / "scene_gt.json");
  for (size_t i = 0; i < expected.size(); ++i) {
    const std::string n = std::to_string(i), im = std::to_string(expected[i].im_id);
    char stem[32];
    std::snprintf(stem, sizeof stem, "%06d_%06d.png", expected[i].im_id, expected[i].gt_id);
    // Pose: NPY 1.0 header bytes, then 12 float64 = [R | t / 1000] of scene_gt.json.
    const std::string npy = ReadFileBytes(out / "pose" / ("pose" + n + ".npy"));
    ASSERT_EQ(npy.size(), 128u + 96u);
    std::string header = std::string("\x93NUMPY\x01\x00\x76\x00", 10) +
                         "{'descr': '<f8', 'fortran_order': False, 'shape': (3, 4), }";
    header += std::string(127 - header.size(), ' ') + "\n";
    EXPECT_EQ(npy.substr(0, 128), header);
    double v[12];
    std::memcpy(v, npy.data() + 128, sizeof v);
    const json& a = gt[im][expected[i].gt_id];
    for (int row = 0; row < 3; ++row) {
      for (int c = 0; c < 3; ++c) EXPECT_DOUBLE_EQ(v[row * 4 + c], a["cam_R_m2c"][row * 3 + c].get<double>());
      EXPECT_NEAR(v[row * 4 + 3], a["cam_t_m2c"][row].get<double>() / 1000, 1e-15);
    }
    // Mask: non-zero exactly where mask_visib is.
    const Image8 mask = ReadPng8(out / "mask" / (n + ".png"));
    EXPECT_EQ(mask.channels, 1);
    EXPECT_EQ(Mask(mask).data, Mask(ReadPng8(scene / "mask_visib" / stem)).data) << "frame " << i;
    // RGB: a JPEG of the PNG (lossy: compare the mean error).
    const Image8 jpg = ReadPng8(out / "rgb" / (n + ".jpg")), png = ReadPng8(scene / "rgb" / (std::string(stem, 6) + ".png"));
    ASSERT_EQ(jpg.width, png.width);
    ASSERT_EQ(jpg.height, png.height);
    ASSERT_EQ(jpg.channels, 3);
    double err = 0;
    for (size_t p = 0; p < jpg.data.size(); ++p) err += std::abs(int(jpg.data[p]) - int(png.data[p]));
    EXPECT_LT(err / jpg.data.size(), 6.0);
    EXPECT_EQ(ReadFileBytes(out / "rgb" / (n + ".jpg")).substr(0, 2), "\xff\xd8");
  }
  EXPECT_FALSE(fs::exists(out / "rgb" / (std::to_string(expected.size()) + ".jpg")));

  // clean-pvnet's own readers (handle_custom_dataset.py: np.loadtxt / np.load) accept the layout;
  // Debian's python3-numpy for the system interpreter (scripts/install-deps.sh).
  const std::string py = "import numpy as np, os; d = '" + out.string() + "'\n"
      "K = np.loadtxt(os.path.join(d, 'camera.txt')); assert K.shape == (3, 3), K.shape\n"
      "f = np.loadtxt(os.path.join(d, 'fps.txt')); assert f.shape == (8, 3), f.shape\n"
      "c = np.loadtxt(os.path.join(d, 'corners.txt')); assert c.shape == (8, 3), c.shape\n"
      "r = float(np.loadtxt(os.path.join(d, 'diameter.txt'))); assert 0 < r < 1, r\n"
      "n = len(os.listdir(os.path.join(d, 'rgb'))); assert n == " + std::to_string(expected.size()) + "\n"
      "for i in range(n):\n"
      "  p = np.load(os.path.join(d, 'pose', 'pose%d.npy' % i)); assert p.shape == (3, 4) and p.dtype == np.float64\n"
      "  assert abs(np.linalg.det(p[:, :3]) - 1) < 1e-9 and 0.2 < p[2, 3] < 2, p\n"
      "  x = (K @ (p[:, :3] @ f.T + p[:, 3:])).T; assert (x[:, 2] > 0).all()\n";
  WriteFileAtomic(dir / "check.py", py);
  EXPECT_EQ(std::system(("/usr/bin/python3 '" + (dir / "check.py").string() + "'").c_str()), 0) << py;

  // The default rule skips images with several instances.
  const size_t alone = ExpectedFrames(scene, obj, false).size();
  const auto skip = RunGtforge("export pvnet '" + ds.string() + "' --scene 0 --obj-id " + std::to_string(obj) +
                               " -o '" + (dir / "alone").string() + "'");
  if (alone > 0) {
    ASSERT_EQ(skip.exit_code, 0) << skip.output;
    EXPECT_EQ(testing::CountFiles(dir / "alone" / "pose"), static_cast<int>(alone));
  } else {
    EXPECT_EQ(skip.exit_code, 1) << skip.output;
    EXPECT_FALSE(fs::exists(dir / "alone"));
  }

  // Existing output is not replaced without --overwrite, and is left as it was.
  const std::string before = ReadFileBytes(out / "camera.txt");
  const auto again = RunGtforge("export pvnet '" + ds.string() + "' --scene 0 --obj-id " + std::to_string(obj) +
                                " --several most-visible -o '" + out.string() + "'");
  EXPECT_EQ(again.exit_code, 1) << again.output;
  EXPECT_EQ(ReadFileBytes(out / "camera.txt"), before);
}

TEST(PvnetExport, JpegRgbIsCopiedByteForByte) {
  TempDir dir;
  const fs::path ds = RenderSmallDataset(dir, "jpg");
  const fs::path scene = ds / "train_pbr" / "000000";
  int obj = 1;
  for (int o : {2, 3})
    if (ExpectedFrames(scene, o, true).size() > ExpectedFrames(scene, obj, true).size()) obj = o;
  const auto expected = ExpectedFrames(scene, obj, true);
  const fs::path out = dir / "pvnet";
  const auto r = RunGtforge("export pvnet '" + ds.string() + "' --scene 0 --obj-id " + std::to_string(obj) +
                            " --several most-visible -o '" + out.string() + "'");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  for (size_t i = 0; i < expected.size(); ++i) {
    char name[32];
    std::snprintf(name, sizeof name, "%06d.jpg", expected[i].im_id);
    EXPECT_EQ(ReadFileBytes(out / "rgb" / (std::to_string(i) + ".jpg")), ReadFileBytes(scene / "rgb" / name));
  }
}

TEST(PvnetExport, BadInputsWriteNothing) {
  TempDir dir;
  const fs::path ds = RenderSmallDataset(dir);
  auto run = [&](const std::string& args) {
    return RunGtforge("export pvnet '" + ds.string() + "' " + args + " -o '" + (dir / "out").string() + "'");
  };
  const auto no_scene = run("--scene 7 --obj-id 1");
  EXPECT_EQ(no_scene.exit_code, 1) << no_scene.output;
  EXPECT_NE(no_scene.output.find("no scene 7"), std::string::npos) << no_scene.output;
  const auto no_model = run("--scene 0 --obj-id 42");
  EXPECT_EQ(no_model.exit_code, 1) << no_model.output;
  EXPECT_NE(no_model.output.find("obj_000042.ply"), std::string::npos) << no_model.output;
  // A model that exists but is not annotated in the scene.
  fs::copy_file(ds / "models" / "obj_000001.ply", ds / "models" / "obj_000009.ply");
  const auto absent = run("--scene 0 --obj-id 9");
  EXPECT_EQ(absent.exit_code, 1) << absent.output;
  EXPECT_NE(absent.output.find("not annotated"), std::string::npos) << absent.output;
  const auto split = run("--scene 0 --obj-id 1 --split test");
  EXPECT_EQ(split.exit_code, 1) << split.output;
  // A missing mask_visib is found before anything is written.
  for (const auto& e : fs::directory_iterator(ds / "train_pbr" / "000000" / "mask_visib")) fs::remove(e.path());
  const auto no_mask = run("--scene 0 --obj-id 1 --several most-visible");
  EXPECT_EQ(no_mask.exit_code, 1) << no_mask.output;
  EXPECT_NE(no_mask.output.find("missing mask_visib"), std::string::npos) << no_mask.output;
  EXPECT_EQ(run("--obj-id 1").exit_code, 2);  // --scene is required: usage error
  EXPECT_FALSE(fs::exists(dir / "out"));
  for (const auto& e : fs::directory_iterator(dir.path()))
    EXPECT_EQ(e.path().filename().string().find(".out"), std::string::npos) << e.path();
}

TEST(PvnetExport, PoseNpyMatchesNumpyLayout) {
  Rigid3 p;
  p.rotation << 0, -1, 0, 1, 0, 0, 0, 0, 1;
  p.translation = Eigen::Vector3d(0.1, -0.2, 0.75);
  const std::string b = PoseNpyBytes(p);
  ASSERT_EQ(b.size(), 128u + 96u);
  EXPECT_EQ(b.substr(0, 8), std::string("\x93NUMPY\x01\x00", 8));
  EXPECT_EQ(static_cast<unsigned char>(b[8]) + 256 * static_cast<unsigned char>(b[9]), 118);
  EXPECT_EQ(b[127], '\n');
  double v[12];
  std::memcpy(v, b.data() + 128, sizeof v);
  const double want[12] = {0, -1, 0, 0.1, 1, 0, 0, -0.2, 0, 0, 1, 0.75};
  for (int i = 0; i < 12; ++i) EXPECT_EQ(v[i], want[i]) << i;
}

}  // namespace
}  // namespace gtforge
