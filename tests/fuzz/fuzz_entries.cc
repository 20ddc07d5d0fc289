#include "tests/fuzz/fuzz_entries.h"

#include <unistd.h>

#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <string_view>
#include <typeinfo>

#include "formats/aruco_io.h"
#include "formats/bop_io.h"
#include "formats/detection_io.h"
#include "formats/mesh_io.h"
#include "formats/npz.h"
#include "formats/ply_reader.h"
#include "formats/scannet_io.h"
#include "formats/scene_spec_json.h"
#include "formats/sens_io.h"

#ifndef GTFORGE_SOURCE_DIR
#error "GTFORGE_SOURCE_DIR must name the repository (for samples/)"
#endif

namespace gtforge::fuzz {
namespace fs = std::filesystem;

namespace {

// One temporary folder per process (libFuzzer -fork/-jobs workers are processes), removed at exit.
const fs::path& TempDir() {
  static const fs::path dir = [] {
    const fs::path d = fs::temp_directory_path() / ("gtforge-fuzz-" + std::to_string(::getpid()));
    fs::remove_all(d);
    fs::create_directories(d);
    std::atexit([] { std::error_code ec; fs::remove_all(TempDir(), ec); });
    return d;
  }();
  return dir;
}

fs::path Source(const std::string& rel) { return fs::path(GTFORGE_SOURCE_DIR) / rel; }

void WriteBytes(const fs::path& path, const uint8_t* data, size_t size) {
  fs::create_directories(path.parent_path());
  std::ofstream out(path, std::ios::binary | std::ios::trunc);
  out.write(reinterpret_cast<const char*>(data), static_cast<std::streamsize>(size));
  if (!out) throw std::logic_error("fuzz harness: cannot write " + path.string());
}

fs::path WriteInput(const std::string& name, const uint8_t* data, size_t size) {
  const fs::path p = TempDir() / name;
  WriteBytes(p, data, size);
  return p;
}

bool StartsWith(const uint8_t* data, size_t size, std::string_view magic) {
  return size >= magic.size() && std::string_view(reinterpret_cast<const char*>(data), magic.size()) == magic;
}

// Runs `read`; a std::runtime_error is the expected outcome of bad input, but its message
// must name `file` (DESIGN.md §2 "Errors"). Every other exception propagates.
template <typename F>
void Expect(const fs::path& file, F&& read) {
  try {
    read();
  } catch (const std::runtime_error& e) {
    const std::string what = e.what();
    if (what.find(file.filename().string()) == std::string::npos)
      throw ContractViolation("error message does not name the file " + file.filename().string() + ": " + what);
  }
}

}  // namespace

void SceneSpec(const uint8_t* data, size_t size) {
  // The spec's model paths resolve against its folder: give it the sample models.
  const fs::path models = TempDir() / "models";
  if (!fs::exists(models)) fs::create_directory_symlink(Source("samples/models"), models);
  const fs::path file = WriteInput("scene.json", data, size);
  Expect(file, [&] { (void)ParseSceneSpec(file); });
}

void Ply(const uint8_t* data, size_t size) {
  const fs::path file = WriteInput("input.ply", data, size);
  Expect(file, [&] { (void)ReadPlyData(file); });
  Expect(file, [&] { (void)LoadMesh(file); });
}

void MeshObj(const uint8_t* data, size_t size) {
  const fs::path file = WriteInput("input.obj", data, size);
  Expect(file, [&] { (void)LoadMesh(file); });
}

void MeshGltf(const uint8_t* data, size_t size) {
  // tinygltf picks the binary or text loader by extension; the magic decides here.
  const fs::path file = WriteInput(StartsWith(data, size, "glTF") ? "input.glb" : "input.gltf", data, size);
  Expect(file, [&] { (void)LoadMesh(file); });
}

void Sens(const uint8_t* data, size_t size) {
  const fs::path file = WriteInput("input.sens", data, size);
  Expect(file, [&] {
    SensReader reader(file);
    SensFrame frame;
    for (int i = 0; i < 64 && reader.Next(frame); ++i)
      (void)DecodeSensDepth(reader.header(), frame.depth_bytes, file.string() + ": frame " + std::to_string(i));
  });
}

void BopJson(const uint8_t* data, size_t size) {
  const fs::path file = WriteInput("bop.json", data, size);
  Expect(file, [&] { (void)ReadBopCamera(file); });
  Expect(file, [&] { (void)ReadSceneCamera(file); });
  Expect(file, [&] { (void)ReadSceneGt(file); });
  Expect(file, [&] { (void)ReadSceneGtInfo(file); });
  Expect(file, [&] { (void)ReadModelsInfo(file); });
  Expect(file, [&] { (void)ReadTestTargets(file); });
  const fs::path csv = WriteInput("results.csv", data, size);
  Expect(csv, [&] { (void)ReadBopResults(csv); });
}

void Scannet(const uint8_t* data, size_t size) {
  // First byte: which file of a scan gets the rest ('p' PLY, 's' segs, 'a' aggregation,
  // 'm' meta .txt, 'l' labels tsv, 't' split file); the other files are the sample scan's.
  static const char kinds[] = {'p', 's', 'a', 'm', 'l', 't'};
  if (size == 0) return;
  char kind = static_cast<char>(data[0]);
  if (std::string_view("psamlt").find(kind) == std::string_view::npos) kind = kinds[data[0] % 6];
  ++data, --size;
  const std::string scene = "scene0000_00";
  const fs::path folder = TempDir() / "scannet" / scene;
  fs::remove_all(folder);
  fs::create_directories(folder);
  for (const auto& e : fs::directory_iterator(Source("samples/scannet/" + scene)))
    fs::copy_file(e.path(), folder / e.path().filename());
  if (kind == 'l') {
    const fs::path file = WriteInput("labels.tsv", data, size);
    Expect(file, [&] { (void)ReadScannetLabelMap(file); });
    return;
  }
  if (kind == 't') {
    const fs::path file = WriteInput("split.txt", data, size);
    Expect(file, [&] { (void)ReadScannetSplit(file); });
    return;
  }
  const fs::path file = kind == 'p'   ? ScannetPlyPath(folder, scene)
                        : kind == 's' ? ScannetSegsPath(folder, scene)
                        : kind == 'a' ? ScannetAggregationPath(folder, scene)
                                      : ScannetMetaPath(folder, scene);
  WriteBytes(file, data, size);
  Expect(file, [&] { (void)ReadScannetScan(folder); });
}

void DetInputs(const uint8_t* data, size_t size) {
  if (StartsWith(data, size, "\x93NUMPY")) {
    // A VoteNet / mmdet3d layout folder with one scene.
    const fs::path folder = TempDir() / "det_gt";
    fs::remove_all(folder);
    const fs::path file = folder / "scene0000_00_bbox.npy";
    WriteBytes(file, data, size);
    Expect(file, [&] { (void)ReadDetGroundTruth(folder, DetIntLabels::kNyu40); });
    return;
  }
  const fs::path file = WriteInput("det.json", data, size);
  Expect(file, [&] { (void)ReadDetGroundTruth(file, DetIntLabels::kNyu40); });
  Expect(file, [&] { (void)ReadDetGroundTruth(file, DetIntLabels::kClassIndex); });
  Expect(file, [&] { (void)ReadDetPredictions(file, DetIntLabels::kNyu40); });
  Expect(file, [&] { (void)ReadDetPredictions(file, DetIntLabels::kClassIndex); });
}

void BoardSpec(const uint8_t* data, size_t size) {
  const fs::path file = WriteInput("board.json", data, size);
  Expect(file, [&] { (void)ReadBoardSpec(file); });
  Expect(file, [&] {
    double depth_scale = 0;
    (void)ReadCaptureCamera(file, &depth_scale);
  });
  Expect(file, [&] { (void)ReadTrackResult(file); });
  Expect(file, [&] { (void)ReadBoardObjects(file); });
}

void Npy(const uint8_t* data, size_t size) {
  const fs::path file = WriteInput(StartsWith(data, size, "PK") ? "input.npz" : "input.npy", data, size);
  Expect(file, [&] { (void)ReadNpyOrNpz(file); });
}

const std::map<std::string, Entry>& Entries() {
  static const std::map<std::string, Entry> entries = {
      {"scene_spec", SceneSpec}, {"ply", Ply},       {"mesh_obj", MeshObj},     {"mesh_gltf", MeshGltf},
      {"sens", Sens},            {"bop_json", BopJson}, {"scannet", Scannet},   {"det_inputs", DetInputs},
      {"board_spec", BoardSpec}, {"npy", Npy},
  };
  return entries;
}

int RunOrAbort(Entry entry, const uint8_t* data, size_t size) {
  try {
    entry(data, size);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "gtforge fuzz: uncaught %s: %s\n", typeid(e).name(), e.what());
    std::abort();
  } catch (...) {
    std::fprintf(stderr, "gtforge fuzz: uncaught non-std exception\n");
    std::abort();
  }
  return 0;
}

}  // namespace gtforge::fuzz
