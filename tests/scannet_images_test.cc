// gtforge scannet images on synthetic scans written with SensWriter: JPEG bytes as stored, depth
// PNG values, pose and intrinsic text checked against numpy's np.savetxt / np.loadtxt and an
// mmdet3d-style directory listing, invalid poses dropped and counted, seeded and --every frame
// choices, the JSON index, and bad input (truncated .sens, non-JPEG colour, existing output).
#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <cmath>
#include <cstdlib>
#include <limits>
#include <nlohmann/json.hpp>
#include <opencv2/imgcodecs.hpp>
#include <set>

#include "formats/atomic_file.h"
#include "formats/image_io.h"
#include "formats/sens_io.h"
#include "libdata/random.h"
#include "tests/test_util.h"

namespace gtforge {
namespace {

namespace fs = std::filesystem;
using nlohmann::json;
using testing::RunGtforge;
using testing::TempDir;

using testing::Q;

constexpr int kFrames = 40, kDepthW = 32, kDepthH = 24;
const std::set<int> kInvalid = {5, 13, 22};

struct SyntheticScan {
  fs::path folder;
  std::vector<std::string> jpeg;   // per .sens frame
  std::vector<Image16> depth;      // per .sens frame
  std::vector<SensMatrix> pose;    // per .sens frame
  SensMatrix intrinsic;
};

SensMatrix Pose(int i) {
  // A rotation about z by i degrees and a translation, with non-round values.
  const double a = i * M_PI / 180;
  SensMatrix m = {static_cast<float>(std::cos(a)), static_cast<float>(-std::sin(a)), 0, 1.25f + 0.01f * i,
                  static_cast<float>(std::sin(a)), static_cast<float>(std::cos(a)), 0, -2.5f + 0.003f * i,
                  0, 0, 1, 1.4142135f,
                  0, 0, 0, 1};
  if (i == 5) m[0] = -std::numeric_limits<float>::infinity();
  if (i == 13) for (float& v : m) v = -std::numeric_limits<float>::infinity();
  if (i == 22) m[7] = std::numeric_limits<float>::quiet_NaN();
  return m;
}

// A scan folder dir/scene with {scene}.sens (40 frames) and a meta file (with axisAlignment
// unless told otherwise).
SyntheticScan MakeScan(const fs::path& dir, const std::string& scene, bool axis_align = true) {
  SyntheticScan s;
  s.folder = dir / scene;
  SensHeader h;
  h.sensor_name = "StructureSensor";
  s.intrinsic = {1169.621094f, 0, 646.295044f, 0, 0, 1167.105103f, 489.927032f, 0, 0, 0, 1, 0, 0, 0, 0, 1};
  h.intrinsic_color = s.intrinsic;
  h.intrinsic_depth = {577.590698f, 0, 318.905426f, 0, 0, 578.729797f, 242.683609f, 0, 0, 0, 1, 0, 0, 0, 0, 1};
  h.color_width = 20;
  h.color_height = 16;
  h.depth_width = kDepthW;
  h.depth_height = kDepthH;
  SensWriter w(s.folder / (scene + ".sens"), h);
  Random rng(7);
  for (int i = 0; i < kFrames; ++i) {
    cv::Mat img(16, 20, CV_8UC3);
    for (int p = 0; p < 16 * 20 * 3; ++p) img.data[p] = static_cast<uint8_t>(rng.Below(256));
    std::vector<uchar> buf;
    cv::imencode(".jpg", img, buf, {cv::IMWRITE_JPEG_QUALITY, 90});
    s.jpeg.emplace_back(buf.begin(), buf.end());
    Image16 d(kDepthW, kDepthH, 1);
    for (uint16_t& v : d.data) v = static_cast<uint16_t>(rng.Below(65536));
    s.depth.push_back(d);
    s.pose.push_back(Pose(i));
    w.AddFrame(s.pose.back(), 1000ull * i, 1000ull * i + 3, s.jpeg.back(), d);
  }
  w.Close();
  std::string meta = "colorHeight = 968\ncolorWidth = 1296\n";
  if (axis_align) meta += "axisAlignment = 0.945519 0.325568 0 -5.38439 -0.325568 0.945519 0 -2.87178 0 0 1 -0.06435 0 0 0 1\n";
  WriteFileAtomic(s.folder / (scene + ".txt"), meta + "sceneType = Bedroom\n");
  return s;
}

json Index(const fs::path& scene_dir) { return json::parse(ReadFileBytes(scene_dir / "index.json")); }

std::vector<int> SensFrames(const json& index) {
  std::vector<int> v;
  for (const json& im : index["images"]) v.push_back(im["sens_frame"].get<int>());
  return v;
}

TEST(ScannetImages, AllFramesBytesPosesDepthAndIndex) {
  TempDir dir;
  const SyntheticScan scan = MakeScan(dir / "scans", "scene0007_00");
  const fs::path out = dir / "posed";
  auto r = RunGtforge("scannet images " + Q(scan.folder) + " -o " + Q(out) + " --frames 0 --depth -q");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  EXPECT_NE(r.output.find("1 scene(s), 37 image(s) with depth; 3 frame(s) with invalid poses dropped"), std::string::npos)
      << r.output;
  EXPECT_NE(r.output.find("scene0007_00: 3 of 40 frames have invalid poses"), std::string::npos) << r.output;
  const fs::path sd = out / "scene0007_00";
  const json index = Index(sd);
  std::vector<int> want;
  for (int i = 0; i < kFrames; ++i)
    if (!kInvalid.count(i)) want.push_back(i);
  ASSERT_EQ(SensFrames(index), want);
  EXPECT_EQ(testing::CountFiles(sd), 37 * 3 + 2);  // jpg, txt, png per image; intrinsic.txt, index.json
  for (size_t i = 0; i < want.size(); ++i) {
    char name[32];
    std::snprintf(name, sizeof(name), "%05zu", i);
    EXPECT_EQ(ReadFileBytes(sd / (std::string(name) + ".jpg")), scan.jpeg[want[i]]) << name;
    const Image16 d = ReadPng16(sd / (std::string(name) + ".png"));
    EXPECT_EQ(d.width, kDepthW);
    EXPECT_EQ(d.data, scan.depth[want[i]].data) << name;
    const json& im = index["images"][i];
    EXPECT_EQ(im["image"], std::string(name) + ".jpg");
    EXPECT_EQ(im["pose"], std::string(name) + ".txt");
    EXPECT_EQ(im["depth"], std::string(name) + ".png");
    EXPECT_EQ(im["timestamp_color"], 1000 * want[i]);
    EXPECT_EQ(im["timestamp_depth"], 1000 * want[i] + 3);
    Eigen::Matrix4d c2w, w2c;
    for (int k = 0; k < 16; ++k) {
      EXPECT_EQ(im["camera_to_world"][k].get<double>(), static_cast<double>(scan.pose[want[i]][k]));
      c2w(k / 4, k % 4) = im["camera_to_world"][k];
      w2c(k / 4, k % 4) = im["world_to_camera"][k];
    }
    EXPECT_LT((w2c * c2w - Eigen::Matrix4d::Identity()).cwiseAbs().maxCoeff(), 1e-12) << name;
  }
  EXPECT_EQ(index["scene"], "scene0007_00");
  EXPECT_EQ(index["sens_frames"], 40);
  EXPECT_EQ(index["invalid_poses"], 3);
  EXPECT_EQ(index["selection"]["rule"], "all");
  EXPECT_EQ(index["color_width"], 20);
  EXPECT_EQ(index["depth_height"], kDepthH);
  EXPECT_EQ(index["depth_shift"], 1000.0);
  for (int k = 0; k < 16; ++k) EXPECT_EQ(index["intrinsic_color"][k].get<double>(), static_cast<double>(scan.intrinsic[k]));
  const std::vector<double> align = {0.945519, 0.325568, 0, -5.38439, -0.325568, 0.945519, 0, -2.87178,
                                     0, 0, 1, -0.06435, 0, 0, 0, 1};
  EXPECT_EQ(index["axis_align_matrix"].get<std::vector<double>>(), align);
  EXPECT_EQ(index["axis_align_note"], "");

  // numpy as the reference for the text files (mmdet3d writes them with np.savetxt(fmt='%f') and
  // its loader lists sorted *.jpg and *.txt but intrinsic.txt, then keeps finite extrinsics).
  ASSERT_EQ(std::system("/usr/bin/python3 -c 'import numpy' >/dev/null 2>&1"), 0) << "Debian's python3-numpy";
  const std::string py = R"PY(
import io, json, os, sys
import numpy as np
d = sys.argv[1]
ix = json.load(open(os.path.join(d, 'index.json')))
def savetxt(m):
    f = io.BytesIO()
    for line in m: np.savetxt(f, line[np.newaxis], fmt='%f')
    return f.getvalue()
K = np.array(ix['intrinsic_color'], dtype=np.float32).reshape(4, 4)
assert open(os.path.join(d, 'intrinsic.txt'), 'rb').read() == savetxt(K), 'intrinsic.txt'
imgs = [f for f in sorted(os.listdir(d)) if f.endswith('.jpg')]
poses = [f for f in sorted(os.listdir(d)) if f.endswith('.txt') and f != 'intrinsic.txt']
assert imgs == [im['image'] for im in ix['images']], imgs
assert poses == [im['pose'] for im in ix['images']], poses
for im in ix['images']:
    m = np.array(im['camera_to_world'], dtype=np.float32).reshape(4, 4)
    assert open(os.path.join(d, im['pose']), 'rb').read() == savetxt(m), im['pose']
    t = np.loadtxt(os.path.join(d, im['pose']))
    assert np.all(np.isfinite(t)) and np.abs(t - m).max() <= 5e-7, im['pose']
    w2c = np.array(im['world_to_camera']).reshape(4, 4)
    assert np.abs(w2c - np.linalg.inv(m.astype(np.float64))).max() < 1e-12, im['pose']
)PY";
  WriteFileAtomic(dir / "check.py", py);
  EXPECT_EQ(std::system(("/usr/bin/python3 " + Q(dir / "check.py") + " " + Q(sd) + " 2>&1").c_str()), 0);
}

TEST(ScannetImages, SeededSubsetIsReproducibleSortedAndThreadIndependent) {
  TempDir dir;
  const SyntheticScan scan = MakeScan(dir / "scans", "scene0007_00");
  auto run = [&](const std::string& name, const std::string& opts) {
    auto r = RunGtforge("scannet images " + Q(scan.folder) + " -o " + Q(dir / name) + " -q " + opts);
    EXPECT_EQ(r.exit_code, 0) << r.output;
    return SensFrames(Index(dir / name / "scene0007_00"));
  };
  const std::vector<int> a = run("a", "--frames 10 --seed 1 -j 1");
  const std::vector<int> b = run("b", "--frames 10 --seed 1 -j 4");
  const std::vector<int> c = run("c", "--frames 10 --seed 2");
  ASSERT_EQ(a.size(), 10u);
  EXPECT_EQ(a, b);
  EXPECT_NE(a, c);
  EXPECT_TRUE(std::is_sorted(a.begin(), a.end()));
  EXPECT_EQ(std::set<int>(a.begin(), a.end()).size(), 10u);
  for (int f : a) EXPECT_FALSE(kInvalid.count(f)) << f;
  EXPECT_EQ(testing::CountFiles(dir / "a"), 10 * 2 + 2 + 1);  // and the manifest of a/
  for (const auto& e : fs::recursive_directory_iterator(dir / "a")) {  // -j 1 and -j 4: identical files
    if (!e.is_regular_file()) continue;
    const fs::path rel = fs::relative(e.path(), dir / "a");
    EXPECT_EQ(ReadFileBytes(e.path()), ReadFileBytes(dir / "b" / rel)) << rel;
  }
  json idx = Index(dir / "a" / "scene0007_00");
  EXPECT_EQ(idx["selection"], json({{"rule", "seeded subset"}, {"frames", 10}, {"seed", 1}}));
  // More frames asked than valid: all valid frames.
  EXPECT_EQ(run("d", "--frames 1000").size(), 37u);
  // The default is mmdet3d's 300 per scene (here: all 37).
  EXPECT_EQ(run("e", "").size(), 37u);
}

TEST(ScannetImages, EveryKthFrame) {
  TempDir dir;
  const SyntheticScan scan = MakeScan(dir / "scans", "scene0007_00");
  auto r = RunGtforge("scannet images " + Q(scan.folder) + " -o " + Q(dir / "o") + " -q --every 5");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  const json idx = Index(dir / "o" / "scene0007_00");
  EXPECT_EQ(SensFrames(idx), (std::vector<int>{0, 10, 15, 20, 25, 30, 35}));  // 5 is invalid
  EXPECT_EQ(idx["selection"], json({{"rule", "every"}, {"every", 5}}));
  EXPECT_EQ(ReadFileBytes(dir / "o/scene0007_00/00001.jpg"), scan.jpeg[10]);
  EXPECT_FALSE(fs::exists(dir / "o/scene0007_00/00000.png"));  // no --depth
  for (const char* both : {" --every 5 --frames 3", " --every 5 --seed 3"}) {
    r = RunGtforge("scannet images " + Q(scan.folder) + " -o " + Q(dir / "p") + both);
    EXPECT_EQ(r.exit_code, 2) << both << r.output;
  }
  EXPECT_FALSE(fs::exists(dir / "p"));
}

TEST(ScannetImages, SplitFileNoAxisAlignmentAndOverwrite) {
  TempDir dir;
  MakeScan(dir / "scans", "scene0001_00");
  MakeScan(dir / "scans", "scene0002_00", /*axis_align=*/false);
  WriteFileAtomic(dir / "split.txt", "scene0001_00\nscene0002_00\n");
  const std::string base = "scannet images --scans-root " + Q(dir / "scans") + " --split " + Q(dir / "split.txt") +
                           " -o " + Q(dir / "out") + " -q";
  auto r = RunGtforge(base + " --frames 4");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  EXPECT_NE(r.output.find("2 scene(s), 8 image(s)"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("note: scene0002_00: no axisAlignment in"), std::string::npos) << r.output;
  const json idx = Index(dir / "out" / "scene0002_00");
  EXPECT_EQ(idx["axis_align_matrix"].get<std::vector<double>>(),
            (std::vector<double>{1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1}));
  EXPECT_NE(idx["axis_align_note"].get<std::string>().find("identity"), std::string::npos);
  // Different scenes draw different frames from the same seed.
  EXPECT_NE(SensFrames(Index(dir / "out" / "scene0001_00")), SensFrames(idx));

  r = RunGtforge(base);
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_NE(r.output.find("scene0001_00: exists (pass --overwrite"), std::string::npos) << r.output;
  // A file the user put into a scene folder blocks its replacement; the folder stays as it was.
  WriteFileAtomic(dir / "out" / "scene0001_00" / "notes.txt", "x");
  r = RunGtforge(base + " --overwrite --frames 2");
  EXPECT_EQ(r.exit_code, 1) << r.output;
  EXPECT_NE(r.output.find("scene0001_00/notes.txt is not in"), std::string::npos) << r.output;
  EXPECT_TRUE(fs::exists(dir / "out" / "scene0001_00" / "notes.txt"));
  fs::remove(dir / "out" / "scene0001_00" / "notes.txt");
  // Without it, --overwrite replaces the whole folder: frames of the old run that the new one
  // does not choose are gone.
  r = RunGtforge(base + " --overwrite --frames 2");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  EXPECT_EQ(testing::CountFiles(dir / "out" / "scene0001_00"), 2 * 2 + 2) << "2 x (jpg, txt), intrinsic, index";
  EXPECT_EQ(testing::CountFiles(dir / "out"), 2 * (2 * 2 + 2) + 1);  // and the manifest
}

TEST(ScannetImages, BadInputWritesNothing) {
  TempDir dir;
  const SyntheticScan good = MakeScan(dir / "scans", "scene0001_00");
  const SyntheticScan bad = MakeScan(dir / "scans", "scene0002_00");
  const fs::path sens = bad.folder / "scene0002_00.sens";
  const std::string bytes = ReadFileBytes(sens);
  const fs::path out = dir / "out";
  const std::string cmd = "scannet images " + Q(good.folder) + " " + Q(bad.folder) + " -o " + Q(out) + " -q";
  for (size_t cut : {size_t{100}, bytes.size() / 2, bytes.size() - 1}) {
    WriteFileAtomic(sens, std::string_view(bytes).substr(0, cut));
    auto r = RunGtforge(cmd);
    EXPECT_EQ(r.exit_code, 1) << r.output;
    EXPECT_NE(r.output.find("scene0002_00.sens: "), std::string::npos) << r.output;
    EXPECT_NE(r.output.find("truncated"), std::string::npos) << r.output;
    EXPECT_FALSE(fs::exists(out)) << "cut " << cut;
  }
  // A colour payload that is not a JPEG: found while writing, after the first scene was done.
  std::string not_jpeg = bytes;
  const size_t first_color = not_jpeg.find(bad.jpeg[0]);
  ASSERT_NE(first_color, std::string::npos);
  not_jpeg[first_color] = 'X';
  WriteFileAtomic(sens, not_jpeg);
  fs::create_directories(out / "keep");
  auto r = RunGtforge(cmd + " --frames 0");
  EXPECT_EQ(r.exit_code, 1) << r.output;
  EXPECT_NE(r.output.find("scene0002_00.sens: frame 0: colour bytes are not a JPEG"), std::string::npos) << r.output;
  EXPECT_EQ(testing::CountFiles(out), 0);
  EXPECT_EQ(std::distance(fs::directory_iterator(out), fs::directory_iterator()), 1);  // just keep/
  // No .sens at all.
  fs::remove(sens);
  r = RunGtforge(cmd);
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_NE(r.output.find("scene0002_00.sens: no such .sens file"), std::string::npos) << r.output;
}

TEST(ScannetImages, BenchRunsOnASmallScan) {
  auto r = RunGtforge("bench scannet --vertices 3000 --frames 20 --images 5 --repeats 1 -j 2");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  for (const char* row : {"scannet export --layout votenet", "scannet export --layout mmdet3d",
                          "scannet images --frames 5 ", "scannet images --frames 5 --depth", "scannet images --frames 0 ",
                          "scannet images --frames 0 --depth", "  20 images", "exported image counts and JPEG bytes as stored: yes"})
    EXPECT_NE(r.output.find(row), std::string::npos) << row << "\n" << r.output;
}

}  // namespace
// Sharded by scan index (issue 14): the merged shards are the unsharded run's folders, byte for
// byte, for N = 1..3 (N = 3 leaves a shard without scans).
TEST(ScannetImages, ShardsMergeIntoTheUnshardedRun) {
  TempDir dir;
  const SyntheticScan a = MakeScan(dir / "scans", "scene0001_00"), b = MakeScan(dir / "scans", "scene0002_00");
  const std::string base = "scannet images " + Q(a.folder) + " " + Q(b.folder) + " -q -j 2 --frames 6 --seed 3 --depth -o ";
  auto r = RunGtforge(base + Q(dir / "whole"));
  ASSERT_EQ(r.exit_code, 0) << r.output;
  const auto whole = testing::Snapshot(dir / "whole");
  for (int n : {1, 2, 3}) {
    const fs::path out = dir / ("n" + std::to_string(n));
    for (int i = n - 1; i >= 0; --i) {
      r = RunGtforge(base + Q(out) + " --shard " + std::to_string(i) + "/" + std::to_string(n));
      ASSERT_EQ(r.exit_code, 0) << r.output;
    }
    r = RunGtforge("merge -q " + Q(out));
    ASSERT_EQ(r.exit_code, 0) << r.output;
    EXPECT_EQ(testing::Snapshot(out), whole) << "N=" << n;
  }
  r = RunGtforge(base + Q(dir / "n2") + " --shard 2/2");
  EXPECT_EQ(r.exit_code, 2) << r.output;
}

}  // namespace gtforge
