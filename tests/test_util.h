// Helpers shared by the tests: temporary folders, running the CLI, paths to test inputs.
#pragma once

#include <filesystem>
#include <string>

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

// Runs the built `gtforge` binary with `args` (a shell-quoted string).
CommandResult RunGtforge(const std::string& args);

std::filesystem::path SourceDir();        // the repository root
std::filesystem::path AssimpModelsDir();  // Debian's assimp-testmodels

// Number of regular files below `dir` (recursively); 0 when it does not exist.
int CountFiles(const std::filesystem::path& dir);

}  // namespace gtforge::testing
