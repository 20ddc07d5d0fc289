// An output folder written in one piece (DESIGN.md §2): everything goes into a hidden sibling
// folder, which replaces the target only on Commit(); an exception before that removes it, so bad
// input or a failure leaves no partial output and never touches an existing one.
#pragma once

#include <filesystem>
#include <string>

namespace gtforge {

class StagedFolder {
 public:
  // Throws std::runtime_error when `target` exists and is not empty, unless `overwrite` and the
  // folder holds `marker` (a file that proves it is one of ours, e.g. "camera.json"), so a typo in
  // -o cannot wipe an unrelated folder; an empty marker skips that check.
  StagedFolder(std::filesystem::path target, bool overwrite, const std::string& marker);
  ~StagedFolder();
  StagedFolder(const StagedFolder&) = delete;
  StagedFolder& operator=(const StagedFolder&) = delete;
  const std::filesystem::path& path() const { return staging_; }  // write here
  const std::filesystem::path& target() const { return target_; }
  // Replaces the target with the staged folder.
  void Commit();

 private:
  std::filesystem::path target_, staging_;
  bool committed_ = false;
};

}  // namespace gtforge
