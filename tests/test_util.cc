#include "tests/test_util.h"

#include <array>
#include <cstdio>
#include <fstream>
#include <iterator>
#include <random>
#include <stdexcept>

namespace gtforge::testing {

TempDir::TempDir() {
  std::random_device rd;
  for (int attempt = 0; attempt < 100; ++attempt) {
    auto p = std::filesystem::temp_directory_path() / ("gtforge_test_" + std::to_string(rd()));
    if (std::filesystem::create_directory(p)) {
      path_ = p;
      return;
    }
  }
  throw std::runtime_error("could not create a temporary folder");
}

TempDir::~TempDir() {
  std::error_code ec;
  std::filesystem::remove_all(path_, ec);
}

namespace {
CommandResult RunShell(const std::string& cmd) {
  CommandResult r;
  FILE* pipe = popen(cmd.c_str(), "r");
  if (!pipe) throw std::runtime_error("popen failed: " + cmd);
  std::array<char, 4096> buf;
  size_t n;
  while ((n = fread(buf.data(), 1, buf.size(), pipe)) > 0) r.output.append(buf.data(), n);
  const int status = pclose(pipe);
  r.exit_code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  return r;
}
}  // namespace

CommandResult RunGtforge(const std::string& args) {
  return RunShell(std::string("'") + GTFORGE_BINARY + "' " + args + " 2>&1");
}

CommandResult RunGtforgeIn(const std::filesystem::path& dir, const std::string& args) {
  return RunShell("cd " + Q(dir) + " && '" + GTFORGE_BINARY + "' " + args + " 2>&1");
}

std::map<std::string, std::string> Snapshot(const std::filesystem::path& root) {
  std::map<std::string, std::string> files;
  if (!std::filesystem::exists(root)) return files;
  for (const auto& e : std::filesystem::recursive_directory_iterator(root)) {
    if (!e.is_regular_file()) continue;
    std::ifstream in(e.path(), std::ios::binary);
    files[e.path().lexically_relative(root).generic_string()] =
        std::string(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>());
  }
  return files;
}

std::filesystem::path SourceDir() { return GTFORGE_SOURCE_DIR; }
std::filesystem::path GtforgeBinary() { return GTFORGE_BINARY; }
std::filesystem::path AssimpModelsDir() { return ASSIMP_TESTMODELS_DIR; }

std::string NpyHeaderV1(std::string dict) {
  while ((10 + dict.size() + 1) % 64) dict += ' ';
  dict += '\n';
  std::string b("\x93NUMPY\x01\x00", 8);
  b += static_cast<char>(dict.size() & 0xff);
  b += static_cast<char>(dict.size() >> 8);
  return b + dict;
}

bool HasTempFiles(const std::filesystem::path& dir) {
  for (const auto& e : std::filesystem::recursive_directory_iterator(dir))
    if (e.path().filename().string().find(".tmp") != std::string::npos) return true;
  return false;
}

nlohmann::json SmallSpec() {
  const std::string models = (SourceDir() / "samples" / "models").string();
  return nlohmann::json::parse(R"({
    "seed": 11, "scenes": 2, "frames_per_scene": 3,
    "camera": {"K": [150, 0, 63.5, 0, 150, 47.5, 0, 0, 1], "width": 128, "height": 96},
    "models": [{"obj_id": 1, "path": ")" + models + R"(/torus.ply"},
               {"obj_id": 2, "path": ")" + models + R"(/box.obj"},
               {"obj_id": 3, "path": ")" + models + R"(/sphere.ply"}],
    "distractors": [{"path": ")" + models + R"(/cone.ply"}],
    "placement": {"count": 4, "num_distractors": 1, "area": [0.35, 0.35]},
    "cameras": {"type": "hemisphere", "distance": [0.45, 0.7], "elevation_deg": [25, 70]},
    "lights": [{"position": [0.4, -0.3, 1.5], "intensity": 0.8}]
  })");
}

int CountFiles(const std::filesystem::path& dir) {
  if (!std::filesystem::exists(dir)) return 0;
  int n = 0;
  for (const auto& e : std::filesystem::recursive_directory_iterator(dir)) n += e.is_regular_file();
  return n;
}

}  // namespace gtforge::testing
