// Bad and unlucky input (issue 9: "Crashes", "Bad input that exits 0", "Messages"): every case is
// an exit 1 (or 2 for usage) with one line naming the file, the field or line and what was
// expected -- never an abort, a SIGFPE, an allocation of what a corrupt header claims, or exit 0.
#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <fstream>
#include <limits>
#include <opencv2/imgcodecs.hpp>
#include <string>
#include <vector>

#include "formats/atomic_file.h"
#include "formats/bop_io.h"
#include "formats/detection_io.h"
#include "formats/image_check.h"
#include "formats/image_io.h"
#include "formats/json_reader.h"
#include "formats/mesh_io.h"
#include "formats/npy.h"
#include "formats/npz.h"
#include "formats/ply_reader.h"
#include "formats/scannet_io.h"
#include "formats/scene_spec_json.h"
#include "formats/sens_io.h"
#include "render/ray_check.h"
#include "tests/test_util.h"

namespace gtforge {
namespace {

namespace fs = std::filesystem;
using nlohmann::json;
using testing::CountFiles;
using testing::Q;
using testing::RunGtforge;
using testing::TempDir;

// The message of what `fn` throws ("" when it does not throw).
template <typename Fn>
std::string ErrorOf(Fn&& fn) {
  try {
    fn();
  } catch (const std::exception& e) {
    return e.what();
  }
  return "";
}

void ExpectHas(const std::string& text, const std::string& part) {
  EXPECT_NE(text.find(part), std::string::npos) << "missing: " << part << "\nin: " << text;
}

size_t Count(const std::string& text, const std::string& part) {
  size_t n = 0;
  for (size_t at = text.find(part); at != std::string::npos; at = text.find(part, at + 1)) ++n;
  return n;
}

// Lines of `output` that are not empty.
int Lines(const std::string& output) {
  int n = 0;
  std::string line;
  for (char c : output) {
    if (c == '\n') {
      n += !line.empty();
      line.clear();
    } else {
      line += c;
    }
  }
  return n + !line.empty();
}

std::string Jpeg(int width, int height, int seed) {
  cv::Mat img(height, width, CV_8UC3);
  for (int i = 0; i < width * height * 3; ++i) img.data[i] = static_cast<uint8_t>((i * 37 + seed * 11) % 251);
  std::vector<uchar> buf;
  cv::imencode(".jpg", img, buf, {cv::IMWRITE_JPEG_QUALITY, 90});
  return std::string(buf.begin(), buf.end());
}

// The first `keep` of the entropy-coded bytes after the JPEG's SOS segment, then nothing.
std::string CutInScan(const std::string& jpeg, double keep) {
  const size_t sos = jpeg.find("\xFF\xDA");
  const size_t len = (static_cast<unsigned char>(jpeg[sos + 2]) << 8) | static_cast<unsigned char>(jpeg[sos + 3]);
  const size_t data = sos + 2 + len;
  size_t cut = data + static_cast<size_t>((jpeg.size() - 2 - data) * keep);
  while (static_cast<unsigned char>(jpeg[cut - 1]) == 0xFF) --cut;  // not between FF and its stuffed 00
  return jpeg.substr(0, cut);
}

// ---------------------------------------------------------------------------------------------
// JSON: duplicate keys and number overflow, in the one parser every reader uses.

TEST(BadInputJson, DuplicateKeysAreRejectedWithFileAndKeyPath) {
  std::string msg = ErrorOf([] { ParseJsonText(R"({"a": 1, "b": 2, "a": 3})", "x.json"); });
  EXPECT_EQ(msg.rfind("x.json: ", 0), 0u) << msg;
  ExpectHas(msg, "duplicate key \"a\" in the top-level object");
  msg = ErrorOf([] { ParseJsonText(R"({"s1": [{"bbox": 1}, {"label": 2, "bbox": 3, "label": 4}]})", "y.json"); });
  ExpectHas(msg, "y.json: duplicate key \"label\" in s1[1]");
  // The same key in different objects is fine, and so is an array of equal values.
  EXPECT_NO_THROW(ParseJsonText(R"({"a": {"k": 1}, "b": {"k": 1}, "c": [1, 1, {"k": 2}]})", "z.json"));
}

TEST(BadInputJson, EvalGroundTruthWithADuplicatedSceneIsAnError) {
  // The eval GT loader used to keep the second list and silently drop the first one's boxes.
  TempDir dir;
  WriteFileAtomic(dir / "gt.json", R"({"s1": [{"bbox": [0, 0, 0, 1, 1, 1], "label": "chair"}],
    "s1": [{"bbox": [5, 0, 0, 1, 1, 1], "label": "chair"}]})");
  const std::string msg = ErrorOf([&] { ReadDetGroundTruth(dir / "gt.json", DetIntLabels::kClassIndex); });
  ExpectHas(msg, (dir / "gt.json").string() + ": duplicate key \"s1\"");
}

TEST(BadInputJson, SceneSpecWithDuplicateKeysIsAnError) {
  TempDir dir;
  WriteFileAtomic(dir / "spec.json", "{\n  // comments are allowed in specs\n  \"seed\": 1,\n  \"seed\": 2\n}\n");
  const std::string msg = ErrorOf([&] { ParseSceneSpec(dir / "spec.json"); });
  ExpectHas(msg, (dir / "spec.json").string() + ": duplicate key \"seed\"");
}

TEST(BadInputJson, NumberOverflowNamesFileAndLine) {
  const std::string msg = ErrorOf([] { ParseJsonText("{\n  \"a\": [1,\n 1e999]\n}", "big.json"); });
  EXPECT_EQ(msg.rfind("big.json: line 3: number 1e999 is out of range", 0), 0u) << msg;
  TempDir dir;
  WriteFileAtomic(dir / "pred.json", R"({"s1": [{"bbox": [0, 0, 0, 1, 1, 1], "label": 2, "score": -1e999}]})");
  const std::string pred = ErrorOf([&] { ReadDetPredictions(dir / "pred.json", DetIntLabels::kClassIndex); });
  EXPECT_EQ(pred.rfind((dir / "pred.json").string() + ": line 1: number -1e999 is out of range", 0), 0u) << pred;
}

// ---------------------------------------------------------------------------------------------
// Scene spec: every number that reaches a ray is range-checked, with the range in the message.

json BaseSpec() {
  const std::string box = (testing::SourceDir() / "samples" / "models" / "box.obj").string();
  return json::parse(R"({"scenes": 1, "frames_per_scene": 1,
    "camera": {"fx": 100, "fy": 100, "cx": 15.5, "cy": 11.5, "width": 32, "height": 24},
    "models": [{"obj_id": 1, "path": ")" + box + R"("}],
    "objects": [{"obj_id": 1, "R": [1, 0, 0, 0, 1, 0, 0, 0, 1], "t": [0, 0, 0]}],
    "cameras": {"type": "hemisphere", "distance": [1, 1.5], "elevation_deg": [30, 60], "target": [0, 0, 0]}})");
}

std::string SpecError(const TempDir& dir, const json& spec) {
  WriteFileAtomic(dir / "scene.json", spec.dump(1));
  return ErrorOf([&] { ParseSceneSpec(dir / "scene.json"); });
}

TEST(BadInputSceneSpec, NumbersThatReachRaysAreRangeChecked) {
  TempDir dir;
  ASSERT_EQ(SpecError(dir, BaseSpec()), "");
  const std::string file = (dir / "scene.json").string() + ": ";
  json j = BaseSpec();
  j["camera"]["fx"] = 1e-20;
  j["camera"]["fy"] = 1e-20;
  EXPECT_EQ(SpecError(dir, j), file + "camera.fx: expected a finite number in [0.01, 1e+07], got 1e-20");
  j = BaseSpec();
  j["camera"]["cx"] = 1e300;
  EXPECT_EQ(SpecError(dir, j), file + "camera.cx: expected a finite number in [-1e+06, 1e+06], got 1e+300");
  j = BaseSpec();
  j["camera"] = json::parse(R"({"K": [1e-20, 0, 16, 0, 100, 12, 0, 0, 1], "width": 32, "height": 24})");
  EXPECT_EQ(SpecError(dir, j), file + "camera.K[0]: expected a finite number in [0.01, 1e+07], got 1e-20");
  j = BaseSpec();
  j["cameras"]["target"] = json::parse("[0, 18446744073709551616, 0]");  // 2^64
  EXPECT_EQ(SpecError(dir, j),
            file + "cameras.target[1]: expected a finite number in [-100000, 100000], got 1.84467e+19");
  j = BaseSpec();
  j["depth_scale"] = 1e-300;
  EXPECT_EQ(SpecError(dir, j), file + "depth_scale: expected a finite number in [0.001, 1000], got 1e-300");
  j = BaseSpec();
  j["objects"][0]["t"] = {0, 0, 1e30};
  EXPECT_EQ(SpecError(dir, j), file + "objects[0].t[2]: expected a finite number in [-100000, 100000], got 1e+30");
  j = BaseSpec();
  j["cameras"]["distance"] = {1, 1e300};
  EXPECT_EQ(SpecError(dir, j), file + "cameras.distance[1]: expected a finite number in [0, 100000], got 1e+300");
  j = BaseSpec();
  j["models"][0]["scale"] = 1e300;
  EXPECT_EQ(SpecError(dir, j), file + "models[0].scale: expected a finite number in [1e-06, 1e+06], got 1e+300");
}

TEST(BadInputRender, RaysEmbreeCannotTraceAreAnExceptionNotAnAbort) {
  PinholeCamera cam;
  cam.width = 32;
  cam.height = 24;
  cam.fx = cam.fy = 100;
  cam.cx = 15.5;
  cam.cy = 11.5;
  EXPECT_NO_THROW(CheckCameraRays(cam, Rigid3()));
  PinholeCamera tiny = cam;
  tiny.fx = tiny.fy = 1e-20;  // directions of 1e21: beyond Embree's FLT_LARGE
  EXPECT_THROW(CheckCameraRays(tiny, Rigid3()), std::invalid_argument);
  PinholeCamera far = cam;
  far.cx = 1e300;  // -inf as a float
  EXPECT_THROW(CheckCameraRays(far, Rigid3()), std::invalid_argument);
  const Rigid3 away(Eigen::Matrix3d::Identity(), Eigen::Vector3d(0, std::ldexp(1.0, 64), 0));  // 2^64
  const std::string msg = ErrorOf([&] { CheckCameraRays(cam, away); });
  ExpectHas(msg, "which Embree cannot trace");
  Rigid3 nan_pose;
  nan_pose.translation.x() = std::nan("");
  EXPECT_THROW(CheckCameraRays(cam, nan_pose), std::invalid_argument);
  EXPECT_FALSE(RayIsValid(Eigen::Vector3f(0, 0, 0), Eigen::Vector3f(0, 0, INFINITY), 0.f, INFINITY));
  EXPECT_FALSE(RayIsValid(Eigen::Vector3f(2e18f, 0, 0), Eigen::Vector3f(0, 0, 1), 0.f, INFINITY));
  EXPECT_FALSE(RayIsValid(Eigen::Vector3f(0, 0, 0), Eigen::Vector3f(0, 0, 1), NAN, INFINITY));
  EXPECT_TRUE(RayIsValid(Eigen::Vector3f(1e17f, 0, 0), Eigen::Vector3f(0, 0, 1), 0.f, INFINITY));
}

TEST(BadInputRender, CliRejectsTheSpecsThatAbortedInEmbree) {
  TempDir dir;
  for (const char* edit : {"fx", "cx", "target"}) {
    SCOPED_TRACE(edit);
    json j = BaseSpec();
    if (std::string(edit) == "fx") j["camera"]["fx"] = j["camera"]["fy"] = 1e-20;
    if (std::string(edit) == "cx") j["camera"]["cx"] = 1e300;
    if (std::string(edit) == "target") j["cameras"]["target"] = json::parse("[18446744073709551616, 0, 0]");
    WriteFileAtomic(dir / "scene.json", j.dump(1));
    const auto r = RunGtforge("render " + Q(dir / "scene.json") + " -o " + Q(dir / "out") + " -q");
    EXPECT_EQ(r.exit_code, 1) << r.output;
    ExpectHas(r.output, "scene.json: ");
    ExpectHas(r.output, "expected a finite number in [");
    EXPECT_EQ(Lines(r.output), 1) << r.output;
    EXPECT_FALSE(fs::exists(dir / "out"));
  }
}

// ---------------------------------------------------------------------------------------------
// PLY: non-finite vertices, face indices, counts checked against the file size.

const char* kPlyHeader =
    "ply\nformat ascii 1.0\nelement vertex 3\nproperty float x\nproperty float y\nproperty float z\n"
    "element face 1\nproperty list uchar int vertex_indices\nend_header\n";

TEST(BadInputPly, NonFiniteVertexNamesFileAndVertex) {
  TempDir dir;
  for (const char* bad : {"nan", "inf", "-inf", "1e39"}) {
    SCOPED_TRACE(bad);
    WriteFileAtomic(dir / "v.ply", std::string(kPlyHeader) + "0 0 0\n1 0 0\n0 1 " + bad + "\n3 0 1 2\n");
    const std::string msg = ErrorOf([&] { ReadPlyData(dir / "v.ply"); });
    EXPECT_EQ(msg.rfind((dir / "v.ply").string() + ": vertex 2: z = ", 0), 0u) << msg;
    ExpectHas(msg, "is not finite");
  }
}

TEST(BadInputPly, FaceIndexOutOfRangeIsRejectedByTheReader) {
  TempDir dir;
  WriteFileAtomic(dir / "f.ply", std::string(kPlyHeader) + "0 0 0\n1 0 0\n0 1 0\n3 0 1 999\n");
  EXPECT_EQ(ErrorOf([&] { ReadPlyData(dir / "f.ply"); }),
            (dir / "f.ply").string() + ": face 0 indexes vertex 999 of 3 (expected 0..2)");
}

TEST(BadInputPly, HugeCountsAreCheckedAgainstTheFileSizeBeforeAllocating) {
  TempDir dir;
  std::string bin = "ply\nformat binary_little_endian 1.0\nelement vertex 4000000000\nproperty float x\n"
                    "property float y\nproperty float z\nend_header\n";
  bin += std::string(36, '\0');
  WriteFileAtomic(dir / "big.ply", bin);
  std::string msg = ErrorOf([&] { ReadPlyData(dir / "big.ply"); });
  EXPECT_EQ(msg.rfind((dir / "big.ply").string() + ": element 'vertex' declares 4000000000 rows, more than the 36 bytes", 0),
            0u)
      << msg;
  std::string ascii = "ply\nformat ascii 1.0\nelement vertex 4000000000\nproperty float x\nproperty float y\n"
                      "property float z\nend_header\n0 0 0\n";
  WriteFileAtomic(dir / "big_ascii.ply", ascii);
  msg = ErrorOf([&] { ReadPlyData(dir / "big_ascii.ply"); });
  ExpectHas(msg, (dir / "big_ascii.ply").string() + ": element 'vertex' declares 4000000000 rows");
}

std::string Base64(const std::string& in) {
  static const char* k = "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
  std::string out;
  for (size_t i = 0; i < in.size(); i += 3) {
    uint32_t v = static_cast<unsigned char>(in[i]) << 16;
    if (i + 1 < in.size()) v |= static_cast<unsigned char>(in[i + 1]) << 8;
    if (i + 2 < in.size()) v |= static_cast<unsigned char>(in[i + 2]);
    out += k[(v >> 18) & 63];
    out += k[(v >> 12) & 63];
    out += i + 1 < in.size() ? k[(v >> 6) & 63] : '=';
    out += i + 2 < in.size() ? k[v & 63] : '=';
  }
  return out;
}

// A one-triangle glTF whose vertex 1 has y = `y`; `extra` goes into the top-level object.
std::string TriangleGltf(float y, const std::string& extra = "") {
  const float v[9] = {0, 0, 0, 1, y, 0, 0, 1, 0};
  const std::string buf(reinterpret_cast<const char*>(v), sizeof v);
  return R"({"asset": {"version": "2.0"}, "scene": 0, "scenes": [{"nodes": [0]}], "nodes": [{"mesh": 0}],)" + extra +
         R"("meshes": [{"primitives": [{"attributes": {"POSITION": 0}}]}],
    "buffers": [{"byteLength": 36, "uri": "data:application/octet-stream;base64,)" + Base64(buf) + R"("}],
    "bufferViews": [{"buffer": 0, "byteLength": 36}],
    "accessors": [{"bufferView": 0, "componentType": 5126, "count": 3, "type": "VEC3",
                   "min": [0, 0, 0], "max": [1, 1, 0]}]})";
}

TEST(BadInputMesh, GltfNonFiniteVertexAndDuplicateKeysAreRejected) {
  TempDir dir;
  WriteFileAtomic(dir / "ok.gltf", TriangleGltf(0.f));
  EXPECT_EQ(ErrorOf([&] { LoadMesh(dir / "ok.gltf", 1.0); }), "");
  WriteFileAtomic(dir / "nan.gltf", TriangleGltf(std::numeric_limits<float>::quiet_NaN()));
  EXPECT_EQ(ErrorOf([&] { LoadMesh(dir / "nan.gltf", 1.0); }),
            (dir / "nan.gltf").string() + ": POSITION accessor 0: vertex 1 is not finite (NaN or Inf, after the node transform)");
  WriteFileAtomic(dir / "dup.gltf", TriangleGltf(0.f, R"("scene": 0,)"));
  EXPECT_EQ(ErrorOf([&] { LoadMesh(dir / "dup.gltf", 1.0); }).rfind((dir / "dup.gltf").string() + ": duplicate key \"scene\"", 0),
            0u);
  // A scale that overflows float is caught after scaling.
  WriteFileAtomic(dir / "big.gltf", TriangleGltf(3e38f));
  EXPECT_NE(ErrorOf([&] { LoadMesh(dir / "big.gltf", 10.0); }).find("vertex 1 times scale"), std::string::npos);
}

// ---------------------------------------------------------------------------------------------
// ScanNet scans: NaN vertices (SIGFPE in `boxes`), a face index 999 of 30, a singular axisAlignment.

fs::path CopySampleScan(const TempDir& dir) {
  const std::string scene = "scene0000_00";
  const fs::path src = testing::SourceDir() / "samples" / "scannet" / scene, dst = dir / scene;
  fs::create_directories(dst);
  for (const auto& e : fs::directory_iterator(src)) fs::copy_file(e.path(), dst / e.path().filename());
  return dst;
}

// Replaces the first occurrence of `from` after the PLY header of the scan's mesh.
void EditScanPly(const fs::path& scan, const std::string& from, const std::string& to) {
  const fs::path ply = scan / "scene0000_00_vh_clean_2.ply";
  std::string text = ReadFileBytes(ply);
  const size_t body = text.find("end_header\n") + 11;
  const size_t at = text.find(from, body);
  ASSERT_NE(at, std::string::npos) << from;
  text.replace(at, from.size(), to);
  WriteFileAtomic(ply, text);
}

TEST(BadInputScannet, NonFiniteVertexIsAnErrorForBoxesAndExport) {
  for (const char* bad : {"nan", "inf"}) {
    SCOPED_TRACE(bad);
    TempDir dir;
    const fs::path scan = CopySampleScan(dir);
    ASSERT_NO_FATAL_FAILURE(EditScanPly(scan, "\n1 0.25 0 ", std::string("\n1 ") + bad + " 0 "));
    const std::string ply = (scan / "scene0000_00_vh_clean_2.ply").string();
    const std::string msg = ErrorOf([&] { ReadScannetScan(scan); });
    ExpectHas(msg, ply + ": vertex 1: y = ");
    EXPECT_EQ(Count(msg, ply), 1u) << msg;  // the path once, not "X.ply: X.ply: ..."
    auto r = RunGtforge("boxes " + Q(scan) + " -o " + Q(dir / "boxes") + " -q");
    EXPECT_EQ(r.exit_code, 1) << r.output;  // was SIGFPE (136)
    ExpectHas(r.output, "vertex 1: y = ");
    EXPECT_EQ(Count(r.output, ply), 1u) << r.output;
    r = RunGtforge("scannet export " + Q(scan) + " -o " + Q(dir / "exp") + " -q");
    EXPECT_EQ(r.exit_code, 1) << r.output;  // was 0 with NaN in _vert.npy
    ExpectHas(r.output, "vertex 1: y = ");
    EXPECT_EQ(CountFiles(dir / "exp"), 0);
  }
}

TEST(BadInputScannet, FaceIndexOutOfRangeIsAnError) {
  TempDir dir;
  const fs::path scan = CopySampleScan(dir);
  const std::string ply = ReadFileBytes(scan / "scene0000_00_vh_clean_2.ply");
  size_t face = ply.find("end_header\n") + 10;  // the '\n' before the first vertex line
  for (int line = 0; line < 30; ++line) face = ply.find('\n', face + 1);  // past the 30 vertices
  const size_t end = ply.find('\n', face + 1);
  ASSERT_NE(end, std::string::npos);
  ASSERT_EQ(ply.compare(face, 3, "\n3 "), 0) << ply.substr(face, 20);
  WriteFileAtomic(scan / "scene0000_00_vh_clean_2.ply", ply.substr(0, face) + "\n3 0 1 999" + ply.substr(end));
  const auto r = RunGtforge("scannet export " + Q(scan) + " -o " + Q(dir / "exp") + " -q");
  EXPECT_EQ(r.exit_code, 1) << r.output;
  ExpectHas(r.output, "face 0 indexes vertex 999 of 30 (expected 0..29)");
  EXPECT_EQ(CountFiles(dir / "exp"), 0);
}

TEST(BadInputScannet, SingularOrNonRigidAxisAlignmentIsAnError) {
  TempDir dir;
  const fs::path scan = CopySampleScan(dir);
  const fs::path meta = scan / "scene0000_00.txt";
  WriteFileAtomic(meta, "axisAlignment = 0 0 0 0 0 0 0 0 0 0 0 0 0 0 0 0\n");
  auto r = RunGtforge("scannet export " + Q(scan) + " -o " + Q(dir / "exp") + " -q");
  EXPECT_EQ(r.exit_code, 1) << r.output;
  ExpectHas(r.output, meta.string() + ": line 1: axisAlignment: last row is [0 0 0 0], expected [0 0 0 1]");
  WriteFileAtomic(meta, "axisAlignment = 0 0 0 0 0 0 0 0 0 0 0 0 0 0 0 1\n");
  std::array<double, 16> a{};
  std::string msg = ErrorOf([&] { ReadScannetAxisAlignment(meta, a); });
  ExpectHas(msg, meta.string() + ": line 1: axisAlignment: the top-left 3x3 is not a rotation (determinant 0");
  WriteFileAtomic(meta, "axisAlignment = 2 0 0 0 0 2 0 0 0 0 2 0 0 0 0 1\n");  // a scale
  msg = ErrorOf([&] { ReadScannetAxisAlignment(meta, a); });
  ExpectHas(msg, "is not a rotation");
  WriteFileAtomic(meta, "axisAlignment = 0.945519 0.325568 0 -5.38439 -0.325568 0.945519 0 -2.87178 0 0 1 -0.06435 0 0 0 1\n");
  EXPECT_EQ(ErrorOf([&] { ReadScannetAxisAlignment(meta, a); }), "");
}

// ---------------------------------------------------------------------------------------------
// .sens: header numbers, sizes, trailing bytes, JPEG payloads.

constexpr int kColorW = 20, kColorH = 16, kDepthW = 8, kDepthH = 6, kFrames = 3;

SensHeader TestHeader() {
  SensHeader h;
  h.sensor_name = "s";  // 1 byte: header field offsets below assume it
  h.intrinsic_color = {500, 0, 10, 0, 0, 500, 8, 0, 0, 0, 1, 0, 0, 0, 0, 1};
  h.intrinsic_depth = {250, 0, 4, 0, 0, 250, 3, 0, 0, 0, 1, 0, 0, 0, 0, 1};
  h.color_width = kColorW;
  h.color_height = kColorH;
  h.depth_width = kDepthW;
  h.depth_height = kDepthH;
  return h;
}

// Header field offsets for a 1-byte sensor name.
constexpr size_t kIntrinsicColorAt = 4 + 8 + 1, kDepthWidthAt = kIntrinsicColorAt + 256 + 8 + 8,
                 kDepthShiftAt = kDepthWidthAt + 8;

// A scan folder dir/scene0000_00 with a .sens of kFrames frames; `jpeg(i)` gives frame i's colour bytes.
template <typename JpegFn>
fs::path WriteSensScan(const TempDir& dir, JpegFn&& jpeg) {
  const fs::path scan = dir / "scene0000_00";
  SensWriter w(scan / "scene0000_00.sens", TestHeader());
  for (int i = 0; i < kFrames; ++i) {
    SensMatrix pose = SensIdentity();
    pose[3] = 0.1f * i;
    w.AddFrame(pose, i, i, jpeg(i), Image16(kDepthW, kDepthH, 1, 1000));
  }
  w.Close();
  WriteFileAtomic(scan / "scene0000_00.txt", "axisAlignment = 1 0 0 0 0 1 0 0 0 0 1 0 0 0 0 1\n");
  return scan;
}

fs::path GoodSensScan(const TempDir& dir) {
  return WriteSensScan(dir, [](int i) { return Jpeg(kColorW, kColorH, i); });
}

void Patch(const fs::path& file, size_t at, const void* bytes, size_t n) {
  std::string b = ReadFileBytes(file);
  b.replace(at, n, static_cast<const char*>(bytes), n);
  WriteFileAtomic(file, b);
}

TEST(BadInputSens, NonFiniteHeaderNumbersAreRejected) {
  TempDir dir;
  const fs::path scan = GoodSensScan(dir);
  const fs::path sens = scan / "scene0000_00.sens";
  ASSERT_EQ(ErrorOf([&] { SensReader r(sens); }), "");
  const std::string good = ReadFileBytes(sens);
  const float nan = std::numeric_limits<float>::quiet_NaN();
  Patch(sens, kDepthShiftAt, &nan, 4);
  std::string msg = ErrorOf([&] { SensReader r(sens); });
  EXPECT_EQ(msg.rfind(sens.string() + ": header: depthShift nan, expected a finite number in [0.001, 1e+06]", 0), 0u)
      << msg;
  auto r = RunGtforge("scannet images " + Q(scan) + " -o " + Q(dir / "out") + " -q");
  EXPECT_EQ(r.exit_code, 1) << r.output;  // was 0 with "depth_shift": null in index.json
  ExpectHas(r.output, "depthShift nan");
  EXPECT_FALSE(fs::exists(dir / "out"));

  WriteFileAtomic(sens, good);
  Patch(sens, kIntrinsicColorAt + 4 * 2, &nan, 4);  // cx of the colour intrinsic
  msg = ErrorOf([&] { SensReader r(sens); });
  EXPECT_EQ(msg, sens.string() + ": header: intrinsic_color[0][2] is nan, expected a finite number");
  r = RunGtforge("scannet images " + Q(scan) + " -o " + Q(dir / "out") + " -q");
  EXPECT_EQ(r.exit_code, 1) << r.output;  // was 0 with "nan" in intrinsic.txt
  EXPECT_FALSE(fs::exists(dir / "out"));
}

TEST(BadInputSens, HugeDepthSizeDoesNotOverflow) {
  TempDir dir;
  const fs::path sens = GoodSensScan(dir) / "scene0000_00.sens";
  const uint32_t big = 0xFFFFFFFFu;  // (2^32 - 1)^2 * 2 bytes used to wrap to "= 2 bytes"
  Patch(sens, kDepthWidthAt, &big, 4);
  Patch(sens, kDepthWidthAt + 4, &big, 4);
  const std::string msg = ErrorOf([&] { SensReader r(sens); });
  EXPECT_EQ(msg, sens.string() + ": header: depth size 4294967295x4294967295 (expected 1..16384)");
  SensHeader h = TestHeader();
  h.depth_width = h.depth_height = big;
  EXPECT_NE(ErrorOf([&] { DecodeSensDepth(h, "x", "f.sens: frame 0"); }).find("f.sens: frame 0: depth size 4294967295x"),
            std::string::npos);
}

TEST(BadInputSens, TrailingBytesAfterTheLastFrameAreAWarning) {
  TempDir dir;
  const fs::path scan = GoodSensScan(dir);
  const fs::path sens = scan / "scene0000_00.sens";
  {
    SensReader reader(sens);
    SensFrame f;
    while (reader.Next(f, SensPayload::kNone)) {
    }
    EXPECT_EQ(reader.trailing_bytes(), 0u);
  }
  WriteFileAtomic(sens, ReadFileBytes(sens) + std::string(123, 'x'));
  SensReader reader(sens);
  SensFrame f;
  while (reader.Next(f, SensPayload::kNone)) {
  }
  EXPECT_EQ(reader.trailing_bytes(), 123u);
  const auto r = RunGtforge("scannet images " + Q(scan) + " -o " + Q(dir / "out") + " --frames 0");
  EXPECT_EQ(r.exit_code, 0) << r.output;
  ExpectHas(r.output, "warning: " + sens.string() + ": 123 bytes after the last of the header's 3 frames are ignored");
}

TEST(BadInputSens, CorruptJpegPayloadsAreErrors) {
  const std::string good = Jpeg(kColorW, kColorH, 0);
  // Cut inside the scan data (no EOI): caught by the default structure walk.
  {
    TempDir dir;
    const fs::path scan = WriteSensScan(dir, [&](int i) { return i == 1 ? CutInScan(good, 0.5) : good; });
    const auto r = RunGtforge("scannet images " + Q(scan) + " -o " + Q(dir / "out") + " --frames 0 -q");
    EXPECT_EQ(r.exit_code, 1) << r.output;
    ExpectHas(r.output, "scene0000_00.sens: frame 1: colour JPEG is corrupt: truncated");
    EXPECT_FALSE(fs::exists(dir / "out"));
  }
  // A JPEG of another size than the header's colour size.
  {
    TempDir dir;
    const fs::path scan = WriteSensScan(dir, [&](int i) { return i == 2 ? Jpeg(kColorW * 2, kColorH, 2) : good; });
    const auto r = RunGtforge("scannet images " + Q(scan) + " -o " + Q(dir / "out") + " --frames 0 -q");
    EXPECT_EQ(r.exit_code, 1) << r.output;
    ExpectHas(r.output, "frame 2: colour JPEG is 40x16, the header says 20x16");
  }
  // Cut inside the scan data but closed with EOI: structurally complete, only a decode sees it.
  {
    TempDir dir;
    const std::string cut = CutInScan(good, 0.5) + "\xFF\xD9";
    ASSERT_EQ(JpegStructureProblem(cut), "");
    ASSERT_NE(JpegDecodeProblem(cut), "");
    const fs::path scan = WriteSensScan(dir, [&](int i) { return i == 0 ? cut : good; });
    auto r = RunGtforge("scannet images " + Q(scan) + " -o " + Q(dir / "out") + " --frames 0 -q --decode-jpeg");
    EXPECT_EQ(r.exit_code, 1) << r.output;
    ExpectHas(r.output, "frame 0: colour JPEG does not decode cleanly: libjpeg: ");
    EXPECT_EQ(Lines(r.output), 1) << r.output;
    EXPECT_FALSE(fs::exists(dir / "out"));
  }
}

TEST(BadInputImages, JpegAndPngStructureChecks) {
  const std::string jpeg = Jpeg(33, 17, 5);
  JpegInfo info;
  EXPECT_EQ(JpegStructureProblem(jpeg, &info), "");
  EXPECT_EQ(info.width, 33);
  EXPECT_EQ(info.height, 17);
  EXPECT_EQ(JpegDecodeProblem(jpeg), "");
  for (size_t cut : {size_t(1), size_t(3), size_t(20), jpeg.size() / 2, jpeg.size() - 2}) {
    SCOPED_TRACE(cut);
    EXPECT_NE(JpegStructureProblem(jpeg.substr(0, cut)), "");
  }
  std::vector<uchar> buf;
  cv::imencode(".png", cv::Mat(9, 7, CV_8UC3, cv::Scalar(1, 2, 3)), buf);
  const std::string png(buf.begin(), buf.end());
  EXPECT_EQ(PngStructureProblem(png), "");
  EXPECT_NE(PngStructureProblem(png.substr(0, png.size() - 5)), "");
  std::string flipped = png;
  flipped[18] ^= 0x55;  // inside IHDR's data (bytes 16..28)
  EXPECT_NE(PngStructureProblem(flipped).find("CRC mismatch"), std::string::npos);
}

TEST(BadInputImages, TruncatedImagesAreOneLineErrorsNamingTheFile) {
  TempDir dir;
  const std::string jpeg = Jpeg(40, 30, 1);
  WriteFileAtomic(dir / "cut.jpg", jpeg.substr(0, jpeg.size() / 2));
  std::string msg = ErrorOf([&] { ReadPng8(dir / "cut.jpg"); });
  EXPECT_EQ(msg.rfind((dir / "cut.jpg").string() + ": corrupt JPEG: truncated", 0), 0u) << msg;
  std::vector<uchar> buf;
  cv::imencode(".png", cv::Mat(30, 40, CV_8UC3, cv::Scalar(1, 2, 3)), buf);
  WriteFileAtomic(dir / "cut.png", std::string(buf.begin(), buf.begin() + buf.size() / 2));
  msg = ErrorOf([&] { ReadPng8(dir / "cut.png"); });
  EXPECT_EQ(msg.rfind((dir / "cut.png").string() + ": corrupt PNG: truncated", 0), 0u) << msg;
}

TEST(BadInputImages, ArucoTrackRejectsATruncatedJpeg) {
  TempDir dir;
  fs::create_directories(dir / "frames");
  const std::string jpeg = Jpeg(64, 48, 3);
  WriteFileAtomic(dir / "frames" / "000000.jpg", jpeg);
  WriteFileAtomic(dir / "frames" / "000001.jpg", jpeg.substr(0, jpeg.size() - 40));
  WriteFileAtomic(dir / "camera.json", R"({"K": [60, 0, 31.5, 0, 60, 23.5, 0, 0, 1], "width": 64, "height": 48})");
  const auto r = RunGtforge("aruco track " + Q(dir / "frames") + " --camera " + Q(dir / "camera.json") + " --board " +
                            Q(testing::SourceDir() / "samples" / "aruco" / "board.json") + " -o " + Q(dir / "t.json") +
                            " -q");
  EXPECT_EQ(r.exit_code, 1) << r.output;
  ExpectHas(r.output, (dir / "frames" / "000001.jpg").string() + ": corrupt JPEG: truncated");
  EXPECT_EQ(Lines(r.output), 1) << r.output;
  EXPECT_FALSE(fs::exists(dir / "t.json"));
}

TEST(BadInputImages, AVideoNoBackendCanOpenIsOneLineWithoutOpenCvOrFfmpegNoise) {
  TempDir dir;
  WriteFileAtomic(dir / "fake.mp4", "not a video\n");
  std::string noise(5000, '\0');
  for (size_t i = 0; i < noise.size(); ++i) noise[i] = static_cast<char>((i * 2654435761u) >> 13);
  WriteFileAtomic(dir / "noise.avi", noise);
  WriteFileAtomic(dir / "camera.json", R"({"K": [60, 0, 31.5, 0, 60, 23.5, 0, 0, 1], "width": 64, "height": 48})");
  for (const char* video : {"fake.mp4", "noise.avi"}) {
    SCOPED_TRACE(video);
    const auto r = RunGtforge("aruco track " + Q(dir / video) + " --camera " + Q(dir / "camera.json") + " --board " +
                              Q(testing::SourceDir() / "samples" / "aruco" / "board.json") + " -o " +
                              Q(dir / "t.json") + " -q");
    EXPECT_EQ(r.exit_code, 1) << r.output;
    ExpectHas(r.output, (dir / video).string() + ": cannot open as a video");
    EXPECT_EQ(Lines(r.output), 1) << r.output;  // was [ERROR:0@...] GStreamer / "moov atom not found" lines
  }
}

// ---------------------------------------------------------------------------------------------
// BOP pose results CSV: strtod reads "nan" and "inf", which are not poses.

TEST(BadInputBop, NonFiniteNumbersInPoseResultsAreRejected) {
  TempDir dir;
  WriteFileAtomic(dir / "r.csv", "scene_id,im_id,obj_id,score,R,t,time\n1,2,3,0.5,1 0 0 0 1 0 0 0 1,0 nan 100,-1\n");
  EXPECT_EQ(ErrorOf([&] { ReadBopResults(dir / "r.csv"); }),
            (dir / "r.csv").string() + ":2: t: \"nan\" is not a finite number");
  WriteFileAtomic(dir / "r.csv", "1,2,3,inf,1 0 0 0 1 0 0 0 1,0 0 100,-1\n");
  EXPECT_EQ(ErrorOf([&] { ReadBopResults(dir / "r.csv"); }),
            (dir / "r.csv").string() + ":1: score: \"inf\" is not a finite number");
}

TEST(BadInputBop, CameraNumbersAreRangeChecked) {
  TempDir dir;
  WriteFileAtomic(dir / "camera.json",
                  R"({"cx": 1e300, "cy": 240, "fx": 572, "fy": 572, "width": 640, "height": 480, "depth_scale": 0.1})");
  EXPECT_EQ(ErrorOf([&] { ReadBopCamera(dir / "camera.json"); }),
            (dir / "camera.json").string() + ": cx: expected a finite number in [-1e+06, 1e+06], got 1e+300");
  WriteFileAtomic(dir / "scene_camera.json", R"({"0": {"cam_K": [572, 0, 320, 0, 572, 240, 0, 0, 1], "depth_scale": 1e-300}})");
  EXPECT_EQ(ErrorOf([&] { ReadSceneCamera(dir / "scene_camera.json"); }),
            (dir / "scene_camera.json").string() + ": \"0\".depth_scale: expected a finite number in [0.001, 1000], got 1e-300");
  WriteFileAtomic(dir / "scene_camera.json", R"({"0": {"cam_K": [1e-20, 0, 320, 0, 572, 240, 0, 0, 1], "depth_scale": 1}})");
  EXPECT_EQ(ErrorOf([&] { ReadSceneCamera(dir / "scene_camera.json"); }),
            (dir / "scene_camera.json").string() + ": \"0\".cam_K[0]: expected a finite number in [0.01, 1e+07], got 1e-20");
}

// ---------------------------------------------------------------------------------------------
// NPY: shapes from the header do not overflow or allocate.

TEST(BadInputNpy, OverflowingShapeIsRejected) {
  const std::string b =
      testing::NpyHeaderV1("{'descr': '<f8', 'fortran_order': False, 'shape': (4294967296, 4294967296), }");
  const std::string msg = ErrorOf([&] { DecodeNpy(b, "x.npy"); });
  EXPECT_EQ(msg.rfind("x.npy: not a supported .npy file: shape (4294967296, 4294967296) has more elements than", 0), 0u)
      << msg;
  std::string neg = b;
  neg.replace(neg.find("4294967296, 4294967296"), 22, "-1, 7                 ");
  EXPECT_NE(ErrorOf([&] { DecodeNpy(neg, "y.npy"); }).find("y.npy: not a supported .npy file: shape"), std::string::npos);
}

TEST(BadInputNpy, NpzClaimingAnImpossibleUncompressedSizeIsRejectedBeforeAllocating) {
  const std::string npy = EncodeNpy(NpyDtype::kU1, {4}, "abcd", 4);
  std::string zip = EncodeNpz({{"a", npy}}, /*compress=*/true);
  ASSERT_EQ(DecodeNpz(zip, "x.npz").size(), 1u);
  const size_t cd = zip.find(std::string("PK\x01\x02", 4));
  ASSERT_NE(cd, std::string::npos);
  const uint32_t big = 0xFFFFFFF0u;  // 4 GB from a few deflate bytes
  std::memcpy(&zip[cd + 24], &big, 4);
  const std::string msg = ErrorOf([&] { DecodeNpz(zip, "x.npz"); });
  EXPECT_EQ(msg.rfind("x.npz: ", 0), 0u) << msg;
  ExpectHas(msg, "a.npy: uncompressed size 4294967280 is impossible for ");
}

// ---------------------------------------------------------------------------------------------
// eval det: `--iou ""` and unknown prediction keys.

const char* kGt = R"({"s1": [{"bbox": [0.5, 0.5, 0.5, 1, 1, 1], "label": "chair"}]})";

TEST(BadInputEvalDet, EmptyIouIsAUsageError) {
  TempDir dir;
  WriteFileAtomic(dir / "gt.json", kGt);
  WriteFileAtomic(dir / "pred.json", R"({"s1": [{"bbox": [0.5, 0.5, 0.5, 1, 1, 1], "label": 2, "score": 0.9}]})");
  // CLI11 reads an empty value as 0 (it ran at IoU 0 and exited 0); empty pieces between commas
  // ("0.25,,0.5") it drops, which is harmless.
  for (const char* iou : {"''", "' '"}) {
    SCOPED_TRACE(iou);
    const auto r = RunGtforge("eval det --gt " + Q(dir / "gt.json") + " --pred " + Q(dir / "pred.json") + " -o " +
                              Q(dir / "out") + " --iou " + iou);
    EXPECT_EQ(r.exit_code, 2) << r.output;
    ExpectHas(r.output, "--iou");
    if (std::string(iou) == "''") ExpectHas(r.output, "--iou: expected a threshold in [0, 1), got an empty value");
    EXPECT_FALSE(fs::exists(dir / "out"));
  }
}

TEST(BadInputEvalDet, UnknownPredictionKeysAreAWarningNamingThem) {
  TempDir dir;
  WriteFileAtomic(dir / "gt.json", kGt);
  WriteFileAtomic(dir / "pred.json", R"({"s1": [{"bbox": [0.5, 0.5, 0.5, 1, 1, 1], "label": 2, "score": 0.9, "yaw": 0},
    {"bbox": [5, 5, 5, 1, 1, 1], "label": 2, "score": 0.1, "yaw": 1, "scores": [0.1]}]})");
  std::vector<std::string> warnings;
  ReadDetPredictions(dir / "pred.json", DetIntLabels::kClassIndex, &warnings);
  ASSERT_EQ(warnings.size(), 1u);
  EXPECT_EQ(warnings[0], (dir / "pred.json").string() +
                             ": ignored unknown key(s) in prediction boxes: \"scores\" (1 box, first at s1[1].scores), "
                             "\"yaw\" (2 boxes, first at s1[0].yaw); expected only bbox, label, score");
  const auto r = RunGtforge("eval det --gt " + Q(dir / "gt.json") + " --pred " + Q(dir / "pred.json") + " -o " +
                            Q(dir / "out"));
  EXPECT_EQ(r.exit_code, 0) << r.output;
  ExpectHas(r.output, "warning: " + (dir / "pred.json").string() + ": ignored unknown key(s) in prediction boxes: \"scores\"");
}

}  // namespace
}  // namespace gtforge
