#include "tools/staged_folder.h"

#include <unistd.h>

#include <stdexcept>

namespace gtforge {

namespace fs = std::filesystem;

StagedFolder::StagedFolder(fs::path target, bool overwrite, const std::string& marker) : target_(std::move(target)) {
  if (target_.filename().empty()) target_ = target_.parent_path();
  std::error_code ec;
  if (fs::exists(target_, ec) && !(fs::is_directory(target_, ec) && fs::is_empty(target_, ec))) {
    if (!overwrite) throw std::runtime_error(target_.string() + ": exists and is not empty (use --overwrite to replace it)");
    if (!marker.empty() && !fs::exists(target_ / marker, ec))
      throw std::runtime_error(target_.string() + ": --overwrite refuses a folder without " + marker +
                               " (it does not look like gtforge output)");
  }
  staging_ = target_.parent_path() / ("." + target_.filename().string() + ".gtforge-staging-" + std::to_string(::getpid()));
  fs::remove_all(staging_, ec);
  fs::create_directories(staging_);
}

StagedFolder::~StagedFolder() {
  if (committed_) return;
  std::error_code ec;
  fs::remove_all(staging_, ec);
}

void StagedFolder::Commit() {
  std::error_code ec;
  fs::remove_all(target_, ec);
  fs::rename(staging_, target_);
  committed_ = true;
}

}  // namespace gtforge
