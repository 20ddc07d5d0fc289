// gtforge fruxel on a small BOP dataset written here: outputs, Z-GAN layout, NumPy loading,
// refusals that write nothing (bad parameters, existing output, an open mesh), convert.
#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <set>
#include <fstream>

#include "formats/atomic_file.h"
#include "formats/bop_io.h"
#include "formats/fruxel_sheet.h"
#include "formats/image_io.h"
#include "formats/mesh_io.h"
#include "formats/npy.h"
#include "formats/npz.h"
#include "formats/ply_writer.h"
#include "libdata/mesh.h"
#include "test_util.h"

namespace gtforge {
namespace {

namespace fs = std::filesystem;
using testing::CountFiles;
using testing::RunGtforge;
using testing::TempDir;

// camera 160 x 120, two models (sphere, box), one scene with two frames of two objects each.
void WriteDataset(const fs::path& root, const TriangleMesh& obj1) {
  BopCamera cam;
  cam.camera = PinholeCamera::FromK((Eigen::Matrix3d() << 200, 0, 79.5, 0, 200, 59.5, 0, 0, 1).finished(), 160, 120);
  WriteBopCamera(root / "camera.json", cam);
  WritePly(root / "models" / "obj_000001.ply", obj1, 1000);
  WritePly(root / "models" / "obj_000002.ply", MakeSubdividedBox(Eigen::Vector3f(0.08f, 0.06f, 0.05f), 3), 1000);
  std::map<int, FrameCamera> cams;
  std::map<int, std::vector<GtPose>> gt;
  for (int im = 0; im < 2; ++im) {
    cams[im].K = cam.camera.K();
    const Eigen::Matrix3d r = Eigen::AngleAxisd(0.4 + im, Eigen::Vector3d(1, 1, 0).normalized()).toRotationMatrix();
    gt[im] = {GtPose{1, Rigid3(r, Eigen::Vector3d(-0.06, 0.01, 0.7 + 0.1 * im))},
              GtPose{2, Rigid3(r.transpose(), Eigen::Vector3d(0.07, -0.02, 0.8))}};
    WritePng(root / "train" / "000000" / "rgb" / (std::string("00000") + char('0' + im) + ".png"), Image8(160, 120, 3, 50));
  }
  WriteSceneCamera(root / "train" / "000000" / "scene_camera.json", cams);
  WriteSceneGt(root / "train" / "000000" / "scene_gt.json", gt);
}

using testing::Q;

// Debian's python3-numpy is installed for the system interpreter (not a pyenv python3 on PATH).
bool HaveNumpy() { return std::system("/usr/bin/python3 -c 'import numpy' >/dev/null 2>&1") == 0; }

TEST(FruxelCommandTest, WritesSceneFilesAndZganLayout) {
  TempDir dir;
  WriteDataset(dir.path(), MakeUvSphere(0.05f, 24, 48));
  const auto r = RunGtforge("fruxel " + Q(dir.path()) + " --near 0.3 --far 1.5 --slices 32 --downsample 4 "
                            "--labels instance -j 2 --zgan " + Q(dir / "zgan"));
  ASSERT_EQ(r.exit_code, 0) << r.output;
  const fs::path scene = dir / "train" / "000000";
  const NpyArray a = ReadNpy(scene / "fruxel" / "000000.npy");
  EXPECT_EQ(a.dtype, NpyDtype::kU2);
  EXPECT_EQ(a.shape, (std::vector<size_t>{30, 40, 32}));
  std::set<uint16_t> labels;
  for (size_t c = 0; c < a.size(); ++c) labels.insert(uint16_t(uint8_t(a.data[2 * c]) | uint8_t(a.data[2 * c + 1]) << 8));
  EXPECT_EQ(labels, (std::set<uint16_t>{0, 1, 2})) << "gt_id + 1 for both objects";
  EXPECT_TRUE(fs::exists(scene / "fruxel" / "000001.npy"));
  const std::string json = ReadFileBytes(scene / "scene_fruxel.json");
  EXPECT_NE(json.find("\"dtype\": \"<u2\""), std::string::npos) << json;
  EXPECT_NE(json.find("\"labels\": \"instance\""), std::string::npos) << json;
  const NpyArray z = ReadNpy(dir / "zgan" / "FruxelModels" / "train_000000_000001.npy");
  EXPECT_EQ(z.dtype, NpyDtype::kU1);
  EXPECT_EQ(z.shape, (std::vector<size_t>{30, 40, 32}));
  EXPECT_TRUE(fs::exists(dir / "zgan" / "ColorImages" / "train_000000_000001.png"));
  ASSERT_TRUE(HaveNumpy()) << "Debian's python3-numpy (scripts/install-deps.sh)";
  const std::string py = "/usr/bin/python3 -c \"import numpy as np; a = np.load('" +
                         (dir / "zgan" / "FruxelModels" / "train_000000_000001.npy").string() +
                         "'); assert a.dtype == np.uint8 and a.shape == (30, 40, 32) and set(np.unique(a)) == {0, 1}\"";
  EXPECT_EQ(std::system(py.c_str()), 0);
}

// --shard I/N (issue 14): N tasks started at once on one dataset, each writing the scene folders
// i mod N == I and taking turns at the manifest, leave the files of the unsharded run.
TEST(FruxelCommandTest, ConcurrentShardsLeaveTheUnshardedRunsFiles) {
  TempDir dir;
  for (const char* copy : {"whole", "sharded"}) {
    const fs::path root = dir / copy;
    WriteDataset(root, MakeUvSphere(0.05f, 12, 24));
    for (const char* scene : {"000001", "000002", "000003"})
      fs::copy(root / "train" / "000000", root / "train" / scene, fs::copy_options::recursive);
  }
  const std::string opts = " --slices 16 --downsample 8 --labels instance -q -j 1";
  auto r = RunGtforge("fruxel " + Q(dir / "whole") + opts);
  ASSERT_EQ(r.exit_code, 0) << r.output;
  std::string tasks;
  for (int i = 0; i < 3; ++i)
    tasks += Q(testing::GtforgeBinary()) + " fruxel " + Q(dir / "sharded") + opts + " --shard " + std::to_string(i) +
             "/3 & ";
  ASSERT_EQ(std::system(("(" + tasks + "wait) > " + Q(dir / "log") + " 2>&1").c_str()), 0);
  const std::string log = ReadFileBytes(dir / "log");
  EXPECT_EQ(log.find("error"), std::string::npos) << log;
  EXPECT_NE(log.find("fruxel, shard 2/3: 1 scene(s)"), std::string::npos) << log;
  EXPECT_EQ(testing::Snapshot(dir / "sharded"), testing::Snapshot(dir / "whole"));
  EXPECT_TRUE(fs::exists(dir / "sharded" / "train" / "000003" / "fruxel" / "000001.npy"));
  r = RunGtforge("fruxel " + Q(dir / "sharded") + opts + " --shard 0/2 --zgan " + Q(dir / "z"));
  EXPECT_EQ(r.exit_code, 2) << r.output;
  EXPECT_NE(r.output.find("not with --shard"), std::string::npos) << r.output;
}

TEST(FruxelCommandTest, BadParametersAndExistingOutputWriteNothing) {
  TempDir dir;
  WriteDataset(dir.path(), MakeUvSphere(0.05f, 24, 48));
  const int before = CountFiles(dir.path());
  const std::string base = "fruxel " + Q(dir.path()) + " ";
  struct Case {
    std::string args, expect;
  };
  for (const Case& c : {Case{"--near 1.5 --far 0.3", "near"}, Case{"--slices 0", "slices"},
                        Case{"--downsample 7", "does not divide"}, Case{"--near 0.3 --far 0.3", "less than far"}}) {
    const auto r = RunGtforge(base + c.args);
    EXPECT_NE(r.exit_code, 0) << c.args;
    EXPECT_NE(r.output.find(c.expect), std::string::npos) << c.args << ": " << r.output;
    EXPECT_EQ(CountFiles(dir.path()), before) << c.args << " wrote something";
  }
  ASSERT_EQ(RunGtforge(base + "--slices 8 --downsample 8").exit_code, 0);
  const auto again = RunGtforge(base + "--slices 8 --downsample 8");
  EXPECT_EQ(again.exit_code, 1);
  EXPECT_NE(again.output.find("--overwrite"), std::string::npos) << again.output;
  EXPECT_EQ(RunGtforge(base + "--slices 8 --downsample 8 --overwrite").exit_code, 0);
}

TEST(FruxelCommandTest, OpenMeshIsRejectedByNameUnlessDropped) {
  const fs::path stl = testing::AssimpModelsDir() / "STL" / "sphereWithHole.stl";
  ASSERT_TRUE(fs::exists(stl)) << stl << ": scripts/install-deps.sh installs assimp-testmodels";
  TriangleMesh open = LoadMesh(stl);
  open.Translate(-(open.Min() + open.Max()) / 2);
  open.Scale(0.1f / (open.Max() - open.Min()).maxCoeff());
  TempDir dir;
  WriteDataset(dir.path(), open);
  const int before = CountFiles(dir.path());
  const auto r = RunGtforge("fruxel " + Q(dir.path()) + " --slices 16 --downsample 8");
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_NE(r.output.find("obj_000001.ply"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("does not bound a volume (open"), std::string::npos) << r.output;
  EXPECT_EQ(CountFiles(dir.path()), before);
  // --open-mesh drop: sliced anyway, with a warning; unclosed intervals are dropped. The result,
  // checked against the ball the open sphere spans (frame 0: centre (-0.06, 0.01, 0.7) in the
  // camera frame, radius r): no occupied cell lies outside the ball (up to half a cell), and
  // the cells well inside it are filled except where rays pass through the hole.
  const auto d = RunGtforge("fruxel " + Q(dir.path()) + " --near 0.3 --far 1.1 --slices 80 --downsample 4 "
                            "--labels class --open-mesh drop");
  ASSERT_EQ(d.exit_code, 0) << d.output;
  EXPECT_NE(d.output.find("warning"), std::string::npos) << d.output;
  const NpyArray a = ReadNpy(dir / "train" / "000000" / "fruxel" / "000000.npy");
  ASSERT_EQ(a.shape, (std::vector<size_t>{30, 40, 80}));
  const double radius = 0.5 * (open.Max() - open.Min()).maxCoeff(), s_z = 0.8 / 80;
  const Eigen::Vector3d centre(-0.06, 0.01, 0.7);
  long long outside = 0, inner = 0, inner_filled = 0, occupied = 0;
  for (size_t row = 0; row < 30; ++row) {
    for (size_t col = 0; col < 40; ++col) {
      for (size_t k = 0; k < 80; ++k) {
        const size_t c = (row * 40 + col) * 80 + k;
        const bool on = (uint8_t(a.data[2 * c]) | uint8_t(a.data[2 * c + 1]) << 8) == 1;
        const double z = 0.3 + (k + 0.5) * s_z;
        const Eigen::Vector3d p((4.0 * col + 1.5 - 79.5) / 200 * z, (4.0 * row + 1.5 - 59.5) / 200 * z, z);
        const double dist = (p - centre).norm(), half_cell = 0.5 * std::sqrt(s_z * s_z + 2 * std::pow(4 * z / 200, 2));
        occupied += on;
        if (on && dist > radius + half_cell) ++outside;
        if (dist < radius - 2 * half_cell) {
          ++inner;
          inner_filled += on;
        }
      }
    }
  }
  EXPECT_GT(occupied, 0);
  EXPECT_EQ(outside, 0) << "cells outside the open sphere's ball";
  ASSERT_GT(inner, 30);
  EXPECT_GT(double(inner_filled) / inner, 0.7) << inner_filled << " of " << inner << " inner cells";
}

TEST(FruxelCommandTest, ConvertToDepthAndSilhouette) {
  TempDir dir;
  WriteDataset(dir.path(), MakeUvSphere(0.05f, 24, 48));
  ASSERT_EQ(RunGtforge("fruxel " + Q(dir.path()) + " --slices 64 --downsample 4 --near 0.4 --far 1.2").exit_code, 0);
  const fs::path f = dir / "train" / "000000" / "fruxel" / "000000.npy";
  auto r = RunGtforge("fruxel convert " + Q(f) + " --near 0.4 --far 1.2 --to depth -o " + Q(dir / "d.npy"));
  ASSERT_EQ(r.exit_code, 0) << r.output;
  const NpyArray d = ReadNpy(dir / "d.npy");
  EXPECT_EQ(d.dtype, NpyDtype::kF4);
  ASSERT_EQ(d.shape, (std::vector<size_t>{30, 40}));
  std::vector<float> z(d.size());
  std::memcpy(z.data(), d.data.data(), d.data.size());
  int hit = 0;
  for (float x : z) {
    if (x == 0) continue;
    ++hit;
    EXPECT_GT(x, 0.55f);  // nearest surface at about 0.64 m
    EXPECT_LT(x, 0.85f);
  }
  EXPECT_GT(hit, 20);
  r = RunGtforge("fruxel convert " + Q(f) + " --near 0.4 --far 1.2 --to silhouette -o " + Q(dir / "s.png"));
  ASSERT_EQ(r.exit_code, 0) << r.output;
  const Image8 s = ReadPng8(dir / "s.png");
  int on = 0;
  for (uint8_t x : s.data) on += x == 255;
  EXPECT_EQ(on, hit) << "silhouette = columns with a depth";
}

long long NonZero(const NpyArray& a) {
  long long n = 0;
  const size_t item = NpyItemSize(a.dtype);
  for (size_t c = 0; c < a.size(); ++c)
    for (size_t b = 0; b < item; ++b)
      if (a.data[c * item + b]) {
        ++n;
        break;
      }
  return n;
}

TEST(FruxelCommandTest, ConvertToVoxelsAndBack) {
  TempDir dir;
  WriteDataset(dir.path(), MakeUvSphere(0.05f, 24, 48));
  ASSERT_EQ(RunGtforge("fruxel " + Q(dir.path()) + " --slices 64 --downsample 4 --near 0.4 --far 1.2 --labels instance").exit_code, 0);
  const fs::path f = dir / "train" / "000000" / "fruxel" / "000001.npy";
  // K, near, far, downsample and labels come from scene_camera.json / scene_fruxel.json.
  // Voxel size 0.004 m: no larger than the nearest occupied cells (4 * 0.64 / 200 = 12.8 mm
  // laterally, 12.5 mm deep), so the round trip is exact.
  auto r = RunGtforge("fruxel convert " + Q(f) + " --to voxel --voxel-size 0.004 -o " + Q(dir / "v.npz"));
  ASSERT_EQ(r.exit_code, 0) << r.output;
  const auto at = r.output.find("--voxel-origin ");
  ASSERT_NE(at, std::string::npos) << r.output;
  const std::string grid_args = r.output.substr(at, r.output.find(" (camera frame") - at);
  const NpyArray v = ReadNpyOrNpz(dir / "v.npz");
  EXPECT_EQ(v.dtype, NpyDtype::kU2);
  ASSERT_EQ(v.shape.size(), 3u);
  EXPECT_NE(grid_args.find("--voxel-dims " + std::to_string(v.shape[1]) + "," + std::to_string(v.shape[0]) + "," +
                           std::to_string(v.shape[2])), std::string::npos) << grid_args;
  // A ball of radius 5 cm in 4 mm voxels: about 4/3 pi 0.05^3 / 0.004^3 = 8181 voxels (the box too).
  EXPECT_GT(NonZero(v), 8000);
  r = RunGtforge("fruxel convert " + Q(dir / "v.npz") + " --from-voxel --K 200,200,79.5,59.5 --downsample 4 --near 0.4 "
                 "--far 1.2 --fruxel-dims 40,30,64 " + grid_args + " -o " + Q(dir / "back.npy"));
  ASSERT_EQ(r.exit_code, 0) << r.output;
  const NpyArray a = ReadNpy(f), b = ReadNpy(dir / "back.npy");
  ASSERT_EQ(a.shape, b.shape);
  EXPECT_EQ(a.data, b.data) << "fruxel -> 4 mm voxels -> fruxel is exact";
  // Refusals: no camera for a file outside a scene folder, a shape that contradicts --voxel-dims.
  WriteFileAtomic(dir / "loose.npy", ReadFileBytes(f));
  const int before = CountFiles(dir.path());
  r = RunGtforge("fruxel convert " + Q(dir / "loose.npy") + " --to voxel -o " + Q(dir / "x.npy"));
  EXPECT_EQ(r.exit_code, 2);  // a missing option: usage error
  EXPECT_NE(r.output.find("loose.npy: the voxel conversion needs the camera"), std::string::npos) << r.output;
  r = RunGtforge("fruxel convert " + Q(dir / "v.npz") + " --from-voxel --K 200,200,79.5,59.5 --downsample 4 "
                 "--fruxel-dims 40,30,64 --voxel-dims 1,2,3 -o " + Q(dir / "x.npy"));
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.output.find("does not match --voxel-dims"), std::string::npos) << r.output;
  r = RunGtforge("fruxel convert " + Q(f) + " --to voxel --voxel-size -1 -o " + Q(dir / "x.npy"));
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_NE(r.output.find("size must be"), std::string::npos) << r.output;
  EXPECT_EQ(CountFiles(dir.path()), before);
}

TEST(FruxelCommandTest, ShowWritesASheetOfTheDocumentedSize) {
  TempDir dir;
  WriteDataset(dir.path(), MakeUvSphere(0.05f, 24, 48));
  ASSERT_EQ(RunGtforge("fruxel " + Q(dir.path()) + " --slices 64 --downsample 4 --near 0.4 --far 1.2 --labels instance").exit_code, 0);
  const fs::path f = dir / "train" / "000000" / "fruxel" / "000000.npy";
  // 40 x 30 columns, default scale ceil(160 / 40) = 4: tiles 160 x 120; RGB found in rgb/.
  auto r = RunGtforge("fruxel show " + Q(f) + " -o " + Q(dir / "sheet.png"));
  ASSERT_EQ(r.exit_code, 0) << r.output;
  EXPECT_NE(r.output.find("rgb/000000.png"), std::string::npos) << r.output;
  FruxelSheetOptions o;
  o.slices.resize(8);
  o.scale = 4;
  o.columns = 4;
  Image8 rgb(160, 120, 3);
  o.rgb = &rgb;
  int w, h;
  SheetSize(40, 30, o, &w, &h);
  EXPECT_EQ(w, kSheetPad + 4 * (160 + kSheetPad));
  EXPECT_EQ(h, kSheetPad + 3 * (kSheetLabel + 120 + kSheetPad));
  Image8 sheet = ReadPng8(dir / "sheet.png");
  EXPECT_EQ(sheet.width, w);
  EXPECT_EQ(sheet.height, h);
  EXPECT_EQ(sheet.channels, 3);
  // Chosen slices, 3 per row, scale 2, no RGB (a Z-GAN-style file with --near/--far).
  WriteFileAtomic(dir / "loose.npy", ReadFileBytes(f));
  r = RunGtforge("fruxel show " + Q(dir / "loose.npy") + " --near 0.4 --far 1.2 --slices 10,20,30,40 --columns 3 --scale 2 -o " +
                 Q(dir / "s2.png"));
  ASSERT_EQ(r.exit_code, 0) << r.output;
  o.slices.resize(4);
  o.scale = 2;
  o.columns = 3;
  o.rgb = nullptr;
  SheetSize(40, 30, o, &w, &h);
  sheet = ReadPng8(dir / "s2.png");
  EXPECT_EQ(sheet.width, w);
  EXPECT_EQ(sheet.height, h);
  EXPECT_EQ(w, kSheetPad + 3 * (80 + kSheetPad));
  EXPECT_EQ(h, kSheetPad + 3 * (kSheetLabel + 60 + kSheetPad));
  // An empty volume still gives a sheet (black depth and slices).
  const std::vector<uint8_t> zeros(30 * 40 * 64, 0);
  WriteNpy(dir / "empty.npy", NpyDtype::kU1, {30, 40, 64}, zeros.data(), zeros.size());
  r = RunGtforge("fruxel show " + Q(dir / "empty.npy") + " -o " + Q(dir / "empty.png"));
  ASSERT_EQ(r.exit_code, 0) << r.output;
  sheet = ReadPng8(dir / "empty.png");
  o.slices.resize(8);
  o.scale = 4;
  o.columns = 4;
  SheetSize(40, 30, o, &w, &h);
  EXPECT_EQ(sheet.width, w);
  EXPECT_EQ(sheet.height, h);
  // Bad slice: one line, no file.
  r = RunGtforge("fruxel show " + Q(f) + " --slices 64 -o " + Q(dir / "bad.png"));
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_NE(r.output.find("slice 64 out of range [0, 64)"), std::string::npos) << r.output;
  EXPECT_FALSE(fs::exists(dir / "bad.png"));
}

TEST(FruxelCommandTest, NpzSceneOutputLoadsInNumpyAndEqualsTheNpy) {
  TempDir dir;
  WriteDataset(dir.path(), MakeUvSphere(0.05f, 24, 48));
  const std::string base = "fruxel " + Q(dir.path()) + " --slices 32 --downsample 4 --labels class ";
  ASSERT_EQ(RunGtforge(base).exit_code, 0);
  const fs::path scene = dir / "train" / "000000";
  const NpyArray npy = ReadNpy(scene / "fruxel" / "000000.npy");
  fs::rename(scene / "fruxel", dir / "npy");
  const auto r = RunGtforge(base + "--npz --overwrite");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  const fs::path npz = scene / "fruxel" / "000000.npz";
  ASSERT_TRUE(fs::exists(npz));
  EXPECT_FALSE(fs::exists(scene / "fruxel" / "000000.npy"));
  const NpyArray z = ReadNpyOrNpz(npz, "fruxel");
  EXPECT_EQ(z.dtype, npy.dtype);
  EXPECT_EQ(z.shape, npy.shape);
  EXPECT_EQ(z.data, npy.data);
  const auto bytes = fs::file_size(npz), raw = fs::file_size(dir / "npy" / "000000.npy");
  std::printf(".npz %ju bytes, .npy %ju bytes (%.1fx smaller)\n", uintmax_t(bytes), uintmax_t(raw), double(raw) / bytes);
  EXPECT_LT(bytes * 10, raw);
  EXPECT_NE(ReadFileBytes(scene / "scene_fruxel.json").find("fruxel/{im_id:06d}.npz"), std::string::npos);
  ASSERT_TRUE(HaveNumpy());
  const std::string py = "/usr/bin/python3 -c \"import numpy as np; z = np.load('" + npz.string() + "')['fruxel']; a = np.load('" +
                         (dir / "npy" / "000000.npy").string() +
                         "'); assert z.dtype == np.uint16 and z.shape == (30, 40, 32) and np.array_equal(z, a) and set(np.unique(z)) == {0, 1, 2}\"";
  EXPECT_EQ(std::system(py.c_str()), 0);
}

}  // namespace
}  // namespace gtforge
