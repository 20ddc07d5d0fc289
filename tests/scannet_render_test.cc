// `gtforge render --layout scannet` (tools/scannet_render.h): a synthetic scene written as a raw
// ScanNet scan, checked against independent computations: `scannet export` boxes equal the world
// AABBs of the model meshes at the spec's poses, labels and instance ids per vertex, `.sens`
// depth equal to the BOP render's depth PNGs, poses and alignment round-trip, determinism across
// thread counts, bad input; and the committed samples/scannet/scene0001_00 is what the documented
// command makes.
#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <cmath>
#include <cstring>
#include <nlohmann/json.hpp>

#include "formats/atomic_file.h"
#include "formats/bop_io.h"
#include "formats/image_io.h"
#include "formats/mesh_io.h"
#include "formats/npy.h"
#include "formats/scannet_io.h"
#include "formats/sens_io.h"
#include "tests/test_util.h"

namespace gtforge {
namespace {

namespace fs = std::filesystem;
using nlohmann::json;
using testing::RunGtforge;
using testing::TempDir;

using testing::Q;
fs::path Samples() { return testing::SourceDir() / "samples"; }
std::string Stem(int im) { return std::string(6 - std::to_string(im).size(), '0') + std::to_string(im); }


// The sample spec with absolute model paths and depth_scale 1 (BOP depth PNG in mm, like .sens).
json TestSpec() {
  json spec = json::parse(ReadFileBytes(Samples() / "scannet_scene.json"));
  for (auto& m : spec["models"]) m["path"] = (Samples() / m["path"].get<std::string>()).string();
  spec["depth_scale"] = 1.0;
  return spec;
}

// World AABB rows [cx cy cz dx dy dz] of each explicit object, from the mesh files and poses.
std::vector<std::array<double, 6>> KnownWorldBoxes(const json& spec) {
  std::vector<std::array<double, 6>> out;
  for (const auto& o : spec["objects"]) {
    const json* model = nullptr;
    for (const auto& m : spec["models"])
      if (m["obj_id"] == o["obj_id"]) model = &m;
    const TriangleMesh mesh = LoadMesh((*model)["path"].get<std::string>(), (*model)["scale"].get<double>());
    const std::vector<double> r = o["R"].get<std::vector<double>>(), t = o["t"].get<std::vector<double>>();
    Eigen::Vector3d mn = Eigen::Vector3d::Constant(1e300), mx = -mn;
    for (const auto& v : mesh.vertices) {
      Eigen::Vector3d p;
      for (int i = 0; i < 3; ++i) p[i] = r[i * 3] * v.x() + r[i * 3 + 1] * v.y() + r[i * 3 + 2] * v.z() + t[i];
      mn = mn.cwiseMin(p);
      mx = mx.cwiseMax(p);
    }
    out.push_back({(mn.x() + mx.x()) / 2, (mn.y() + mx.y()) / 2, (mn.z() + mx.z()) / 2, mx.x() - mn.x(),
                   mx.y() - mn.y(), mx.z() - mn.z()});
  }
  return out;
}

void ExpectBoxes(const std::vector<double>& got, const std::vector<std::array<double, 6>>& want,
                 const std::vector<double>& labels) {
  ASSERT_EQ(got.size(), want.size() * 7);
  for (size_t i = 0; i < want.size(); ++i) {
    for (int k = 0; k < 6; ++k) EXPECT_NEAR(got[i * 7 + k], want[i][k], 2e-6) << "box " << i << " col " << k;
    EXPECT_EQ(got[i * 7 + 6], labels[i]) << i;
  }
}

const std::vector<double> kNyu40 = {7, 3, 39};  // table, cabinet, trash can

TEST(ScannetRender, ExportGivesTheKnownBoxesAndSensMatchesTheBopRender) {
  TempDir dir;
  const json spec = TestSpec();
  WriteFileAtomic(dir / "spec.json", spec.dump());
  auto r = RunGtforge("render " + Q(dir / "spec.json") + " -o " + Q(dir / "sn") + " --layout scannet -q -j 2");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  EXPECT_NE(r.output.find("1 ScanNet scan(s) (scene0000_00..scene0000_00), 4 frame(s), 3 annotated object(s)"),
            std::string::npos) << r.output;
  const fs::path scan = dir / "sn" / "scans" / "scene0000_00";
  EXPECT_EQ(ReadFileBytes(dir / "sn" / "scannetv2_train.txt"), "scene0000_00\n");
  EXPECT_EQ(ReadFileBytes(dir / "sn" / "scannetv2-labels.combined.tsv"),
            ReadFileBytes(Samples() / "scannet" / "scannetv2-labels.combined.tsv"));

  // Boxes through the unchanged ScanNet exporter (both frames).
  r = RunGtforge("scannet export --scans-root " + Q(dir / "sn" / "scans") + " --split " +
                 Q(dir / "sn" / "scannetv2_train.txt") + " -o " + Q(dir / "exp") + " --layout both -q");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  EXPECT_NE(r.output.find("3 box(es) of the 18 classes; 0 object(s) skipped"), std::string::npos) << r.output;
  const std::vector<std::array<double, 6>> world = KnownWorldBoxes(spec);
  ExpectBoxes(testing::NpyValues<double>(dir / "exp" / "votenet" / "scene0000_00_bbox.npy"), world, kNyu40);
  ExpectBoxes(testing::NpyValues<double>(dir / "exp" / "mmdet3d" / "scene0000_00_aligned_bbox.npy"), world, kNyu40);

  // Per-vertex labels and instance ids: each object's mesh vertices, then the plane's 4, unannotated.
  std::vector<uint32_t> want_sem, want_ins;
  for (size_t i = 0; i < 3; ++i) {
    const json& m = spec["models"][i];
    const size_t n = LoadMesh(m["path"].get<std::string>(), m["scale"].get<double>()).vertices.size();
    want_sem.insert(want_sem.end(), n, static_cast<uint32_t>(kNyu40[i]));
    want_ins.insert(want_ins.end(), n, static_cast<uint32_t>(i + 1));
  }
  want_sem.insert(want_sem.end(), 4, 0);
  want_ins.insert(want_ins.end(), 4, 0);
  EXPECT_EQ(testing::NpyValues<uint32_t>(dir / "exp" / "votenet" / "scene0000_00_sem_label.npy"), want_sem);
  EXPECT_EQ(testing::NpyValues<uint32_t>(dir / "exp" / "votenet" / "scene0000_00_ins_label.npy"), want_ins);

  // Alignment: a yaw + translation (world +z up); it maps the raw mesh onto the world boxes (above),
  // and the raw frame is not the world frame.
  std::array<double, 16> a{};
  ASSERT_TRUE(ReadScannetAxisAlignment(scan / "scene0000_00.txt", a));
  const Eigen::Matrix4d A = Eigen::Map<const Eigen::Matrix<double, 4, 4, Eigen::RowMajor>>(a.data());
  EXPECT_LT((A.topLeftCorner<3, 3>().transpose() * A.topLeftCorner<3, 3>() - Eigen::Matrix3d::Identity()).norm(), 1e-12);
  EXPECT_EQ(A.row(2).head<3>(), Eigen::RowVector3d(0, 0, 1));
  EXPECT_EQ(A.row(3), Eigen::RowVector4d(0, 0, 0, 1));
  EXPECT_GT((A - Eigen::Matrix4d::Identity()).cwiseAbs().maxCoeff(), 0.1);
  EXPECT_EQ(testing::NpyValues<double>(dir / "exp" / "mmdet3d" / "scene0000_00_axis_align_matrix.npy"),
            std::vector<double>(a.begin(), a.end()));

  // .sens against the same spec rendered as BOP (depth PNG in mm, scene_camera poses).
  r = RunGtforge("render " + Q(dir / "spec.json") + " -o " + Q(dir / "bop") + " -q");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  const fs::path bop_scene = dir / "bop" / "train_pbr" / "000000";
  const std::map<int, FrameCamera> cams = ReadSceneCamera(bop_scene / "scene_camera.json");
  SensReader sens(scan / "scene0000_00.sens");
  const SensHeader& h = sens.header();
  EXPECT_EQ(h.color_width, 80u);
  EXPECT_EQ(h.color_height, 60u);
  EXPECT_EQ(h.depth_width, 80u);
  EXPECT_EQ(h.depth_height, 60u);
  EXPECT_EQ(h.depth_shift, 1000.f);
  EXPECT_EQ(h.num_frames, 4u);
  const Eigen::Matrix3d K = cams.at(0).K;
  for (int rr = 0; rr < 3; ++rr)
    for (int c = 0; c < 3; ++c) {
      EXPECT_FLOAT_EQ(h.intrinsic_color[rr * 4 + c], static_cast<float>(K(rr, c)));
      EXPECT_FLOAT_EQ(h.intrinsic_depth[rr * 4 + c], static_cast<float>(K(rr, c)));
    }
  SensFrame f;
  int im = 0;
  for (; sens.Next(f); ++im) {
    const Image16 depth = DecodeSensDepth(h, f.depth_bytes, "frame");
    const Image16 png = ReadPng16(bop_scene / "depth" / (Stem(im) + ".png"));
    EXPECT_EQ(depth.data, png.data) << "frame " << im;
    size_t with_depth = 0;
    for (uint16_t v : depth.data) with_depth += v > 0;
    EXPECT_GT(with_depth, depth.data.size() / 4) << im;
    // A · camera_to_world = world_from_cam of the BOP frame.
    Eigen::Matrix4d c2w;
    for (int k = 0; k < 16; ++k) c2w(k / 4, k % 4) = f.camera_to_world[k];
    const Eigen::Matrix4d world_from_cam = Inverse(*cams.at(im).cam_from_world).Matrix();
    EXPECT_LT((A * c2w - world_from_cam).cwiseAbs().maxCoeff(), 2e-6) << im;
    // The colour frame is a JPEG of the BOP frame's RGB image.
    WriteFileAtomic(dir / "frame.jpg", f.color_bytes);
    const Image8 jpg = ReadPng8(dir / "frame.jpg");
    const Image8 rgb = ReadPng8(bop_scene / "rgb" / (Stem(im) + ".png"));
    ASSERT_EQ(jpg.data.size(), rgb.data.size());
    double diff = 0;
    for (size_t i = 0; i < rgb.data.size(); ++i) diff += std::abs(int(jpg.data[i]) - int(rgb.data[i]));
    EXPECT_LT(diff / rgb.data.size(), 6.0) << im;
  }
  EXPECT_EQ(im, 4);

  // The same output for another thread count.
  r = RunGtforge("render " + Q(dir / "spec.json") + " -o " + Q(dir / "sn1") + " --layout scannet -q -j 1");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  for (const auto& e : fs::directory_iterator(scan))
    EXPECT_EQ(ReadFileBytes(e.path()), ReadFileBytes(dir / "sn1" / "scans" / "scene0000_00" / e.path().filename()))
        << e.path().filename();

  // gtforge boxes on the synthetic scan recovers the table's yaw (0.6435 rad) and size 1.0 x 0.7 x 0.5.
  r = RunGtforge("boxes " + Q(scan) + " -o " + Q(dir / "boxes") + " -q");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  const std::vector<double> up = testing::NpyValues<double>(dir / "boxes" / "scene0000_00_upright.npy");
  ASSERT_EQ(up.size(), 3u * 8);
  EXPECT_NEAR(up[6], std::atan2(0.6, 0.8), 1e-5);
  EXPECT_NEAR(up[3], 1.0, 1e-5);
  EXPECT_NEAR(up[4], 0.7, 1e-5);
  EXPECT_NEAR(up[5], 0.5, 1e-5);
}

TEST(ScannetRender, BadInputWritesNothing) {
  TempDir dir;
  json spec = TestSpec();
  spec["models"][1].erase("scannet_label");
  WriteFileAtomic(dir / "a.json", spec.dump());
  auto r = RunGtforge("render " + Q(dir / "a.json") + " -o " + Q(dir / "o") + " --layout scannet -q");
  EXPECT_EQ(r.exit_code, 1) << r.output;
  EXPECT_NE(r.output.find("a.json: models[1] (obj_id 2): no scannet_label"), std::string::npos) << r.output;
  spec["models"][1]["scannet_label"] = "chiar";
  WriteFileAtomic(dir / "b.json", spec.dump());
  r = RunGtforge("render " + Q(dir / "b.json") + " -o " + Q(dir / "o") + " --layout scannet -q");
  EXPECT_EQ(r.exit_code, 1) << r.output;
  EXPECT_NE(r.output.find("models[1] (obj_id 2).scannet_label: \"chiar\" is not a raw_category of"), std::string::npos)
      << r.output;
  spec["models"][1]["scannet_label"] = 5;
  WriteFileAtomic(dir / "c.json", spec.dump());
  r = RunGtforge("render " + Q(dir / "c.json") + " -o " + Q(dir / "o") + " --layout scannet -q");
  EXPECT_EQ(r.exit_code, 1) << r.output;
  EXPECT_NE(r.output.find("models[1].scannet_label: expected a string"), std::string::npos) << r.output;
  EXPECT_FALSE(fs::exists(dir / "o"));
  // Usage errors.
  WriteFileAtomic(dir / "ok.json", TestSpec().dump());
  EXPECT_EQ(RunGtforge("render " + Q(dir / "ok.json") + " -o " + Q(dir / "o") + " --layout scannet --resume").exit_code, 2);
  EXPECT_EQ(RunGtforge("render " + Q(dir / "ok.json") + " -o " + Q(dir / "o") + " --layout scannet --rgb-format jpg")
                .exit_code, 2);
  EXPECT_EQ(RunGtforge("render " + Q(dir / "ok.json") + " -o " + Q(dir / "o") + " --first-scene 3").exit_code, 2);
  EXPECT_FALSE(fs::exists(dir / "o"));
  // Existing scans are kept without --overwrite.
  r = RunGtforge("render " + Q(dir / "ok.json") + " -o " + Q(dir / "o") + " --layout scannet -q --first-scene 7");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  r = RunGtforge("render " + Q(dir / "ok.json") + " -o " + Q(dir / "o") + " --layout scannet -q --first-scene 7");
  EXPECT_EQ(r.exit_code, 1) << r.output;
  EXPECT_NE(r.output.find("exists (pass --overwrite"), std::string::npos) << r.output;
  r = RunGtforge("render " + Q(dir / "ok.json") + " -o " + Q(dir / "o") + " --layout scannet -q --first-scene 7 --overwrite");
  EXPECT_EQ(r.exit_code, 0) << r.output;
  EXPECT_EQ(testing::CountFiles(dir / "o"), 8);  // 5 scan files, the split, the tsv, the manifest
}

TEST(ScannetRender, CommittedSampleScanHasTheKnownBoxesAndIsReproducible) {
  TempDir dir;
  const fs::path sample = Samples() / "scannet" / "scene0001_00";
  auto r = RunGtforge("scannet export " + Q(sample) + " -o " + Q(dir / "exp") + " -q");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  json spec = TestSpec();
  ExpectBoxes(testing::NpyValues<double>(dir / "exp" / "scene0001_00_bbox.npy"), KnownWorldBoxes(spec), kNyu40);
  // Hand-computed for the table (1.0 x 0.7 x 0.5 box at yaw atan2(0.6, 0.8), centre (0.2, 0.3, 0.25)):
  // dx = 1.0*0.8 + 0.7*0.6, dy = 1.0*0.6 + 0.7*0.8.
  const std::vector<double> b = testing::NpyValues<double>(dir / "exp" / "scene0001_00_bbox.npy");
  EXPECT_NEAR(b[3], 1.22, 2e-6);
  EXPECT_NEAR(b[4], 1.16, 2e-6);
  EXPECT_NEAR(b[7 + 3], 0.6, 2e-6);  // the cabinet: 0.6 x 0.42 x 0.3, not rotated
  EXPECT_NEAR(b[7 + 4], 0.42, 2e-6);
  EXPECT_NEAR(b[7 + 5], 0.3, 2e-6);
  // The documented command (scripts/make_scannet_sample.sh) makes exactly these files.
  r = RunGtforge("render " + Q(Samples() / "scannet_scene.json") + " -o " + Q(dir / "re") +
                 " --layout scannet --first-scene 1 -q");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  size_t files = 0, bytes = 0;
  for (const auto& e : fs::directory_iterator(sample)) {
    ++files;
    bytes += fs::file_size(e.path());
    EXPECT_EQ(ReadFileBytes(e.path()), ReadFileBytes(dir / "re" / "scans" / "scene0001_00" / e.path().filename()))
        << e.path().filename();
  }
  EXPECT_EQ(files, 5u);
  EXPECT_LT(bytes, 1000000u);
  // The unchanged posed-image exporter reads it: every frame, with the scan's alignment.
  r = RunGtforge("scannet images " + Q(sample) + " -o " + Q(dir / "posed") + " --frames 0 --depth -q");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  const json index = json::parse(ReadFileBytes(dir / "posed" / "scene0001_00" / "index.json"));
  EXPECT_EQ(index["images"].size(), 4u);
  std::array<double, 16> a{};
  ASSERT_TRUE(ReadScannetAxisAlignment(sample / "scene0001_00.txt", a));
  EXPECT_EQ(index["axis_align_matrix"].get<std::vector<double>>(), std::vector<double>(a.begin(), a.end()));
}

}  // namespace
}  // namespace gtforge
