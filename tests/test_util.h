// Helpers shared by the tests: temporary folders, running the CLI, paths to test inputs.
#pragma once

#include <cstring>
#include <filesystem>
#include <gtest/gtest.h>
#include <map>
#include <nlohmann/json.hpp>
#include <stdexcept>
#include <string>
#include <vector>

#include "formats/npy.h"

namespace gtforge::testing {

// A fresh empty folder under the system temp dir, removed when the object dies.
class TempDir {
 public:
  TempDir();
  ~TempDir();
  TempDir(const TempDir&) = delete;
  TempDir& operator=(const TempDir&) = delete;
  const std::filesystem::path& path() const { return path_; }
  std::filesystem::path operator/(const std::string& name) const { return path_ / name; }

 private:
  std::filesystem::path path_;
};

struct CommandResult {
  int exit_code = -1;
  std::string output;  // stdout and stderr together
};

// `path` in single quotes, for the shell command lines given to RunGtforge.
inline std::string Q(const std::filesystem::path& path) { return "'" + path.string() + "'"; }

// Runs the built `gtforge` binary with `args` (a shell-quoted string).
CommandResult RunGtforge(const std::string& args);
// The same with `dir` as the working folder.
CommandResult RunGtforgeIn(const std::filesystem::path& dir, const std::string& args);

// Every regular file below `root` with its bytes, keyed by '/'-separated relative path; empty
// when `root` does not exist.
std::map<std::string, std::string> Snapshot(const std::filesystem::path& root);

std::filesystem::path SourceDir();        // the repository root
std::filesystem::path GtforgeBinary();    // the built gtforge binary
std::filesystem::path AssimpModelsDir();  // Debian's assimp-testmodels

// Runs `f`, expects it to throw, and returns the message (a test failure when nothing is thrown).
template <typename F>
std::string ErrorOf(F f) {
  try {
    f();
  } catch (const std::exception& e) {
    return e.what();
  }
  ADD_FAILURE() << "nothing was thrown";
  return "";
}

// Whether a temporary file of an atomic write (".name.tmpPID_N") was left below `dir`.
bool HasTempFiles(const std::filesystem::path& dir);

// A small BOP scene spec on the sample models: 128x96, 2 scenes x 3 frames, the three demo
// objects, a distractor, one light (edit fields for a variant).
nlohmann::json SmallSpec();

// The NPY v1.0 header for `dict` (a Python dict literal such as
// "{'descr': '<f8', 'fortran_order': False, 'shape': (2, 7), }"), padded with spaces and '\n' to a
// multiple of 64 bytes as numpy writes it. Written by hand, independent of formats/npy.h, so tests
// can build well-formed and corrupt files alike.
std::string NpyHeaderV1(std::string dict);

// Number of regular files below `dir` (recursively); 0 when it does not exist.
int CountFiles(const std::filesystem::path& dir);

// The values of an .npy file as T (whose size must match the file's dtype); throws otherwise.
template <typename T>
std::vector<T> NpyValues(const std::filesystem::path& path) {
  const NpyArray a = ReadNpy(path);
  std::vector<T> v(a.size());
  if (a.data.size() != v.size() * sizeof(T))
    throw std::runtime_error(path.string() + ": element size is not " + std::to_string(sizeof(T)));
  std::memcpy(v.data(), a.data.data(), a.data.size());
  return v;
}

}  // namespace gtforge::testing
