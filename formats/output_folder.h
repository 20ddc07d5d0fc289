// The one output policy (DESIGN.md §2), used by every command that writes files.
//
// - Paths: an empty path, "/", the working folder or one of its ancestors, and an existing
//   non-folder (for folder outputs) are refused before anything is written.
// - Manifest: every output folder holds `.gtforge-manifest.json`, the list of the files gtforge
//   wrote there. `--overwrite` replaces only what that list proves gtforge wrote: a folder (or a
//   part of one) holding a file the manifest does not list is refused, naming the file.
// - Staging: new output is written beside the old and swapped in only when complete, so a
//   failed, killed or refused run leaves the previous output as it was.
//
// Three shapes of output, one mechanism:
//   StagedFolder  a whole folder (`render -o OUT`, `export pvnet -o OUT`): staged in a hidden
//                 sibling, swapped in by one atomic rename exchange.
//   StagedParts   named parts (files or subfolders) of a folder shared with other outputs
//                 (`scannet export -o OUT` adds {scene}_*.npy, `fruxel DATASET` adds fruxel/):
//                 staged in a hidden folder inside it, each part moved into place on Commit.
//   StagedFile    one file named by the user (`aruco board -o board.png`): a StagedParts of one
//                 part in the file's folder.
// Nothing is published if Commit() is not reached: the destructor removes the staging.
#pragma once

#include <filesystem>
#include <set>
#include <string>
#include <utility>
#include <vector>

namespace gtforge {

inline constexpr char kManifestName[] = ".gtforge-manifest.json";

// Throws std::invalid_argument naming `path` when gtforge must not write a folder there: empty,
// the filesystem root, the working folder or one of its ancestors, or an existing non-folder.
void CheckOutputFolderPath(const std::filesystem::path& path);

// Throws std::invalid_argument naming `path` when gtforge must not write a file there: empty, a
// path ending in a separator, or an existing folder.
void CheckOutputFilePath(const std::filesystem::path& path);

// The files (relative to `folder`, '/'-separated) listed in folder's manifest; empty when there
// is none. Throws std::runtime_error naming the manifest when it is not a gtforge manifest.
std::set<std::string> ReadManifest(const std::filesystem::path& folder);

// Writes folder's manifest listing `files` (relative, '/'-separated), atomically.
void WriteManifest(const std::filesystem::path& folder, const std::set<std::string>& files);

// Every regular file (and link or special file) under `dir`, relative to `dir`, '/'-separated,
// sorted; the manifest itself and gtforge staging folders are left out.
std::vector<std::string> ListOutputFiles(const std::filesystem::path& dir);

// The checks StagedFolder makes on construction, for callers that must know before other work:
// the path (CheckOutputFolderPath); an existing non-empty target needs `overwrite` and must hold
// only files its manifest lists; with `resumable` and `resume`, a complete target is an error.
void CheckFolderWritable(const std::filesystem::path& target, bool overwrite, bool resumable = false,
                         bool resume = false);

// Throws std::runtime_error unless each part (relative to `root`) is absent, or `overwrite` and
// it holds only files root's manifest lists. StagedParts checks this on construction.
void CheckPartsWritable(const std::filesystem::path& root, const std::vector<std::filesystem::path>& parts,
                        bool overwrite);

class StagedFolder {
 public:
  struct Options {
    bool overwrite = false;  // replace an existing folder whose manifest lists all it holds
    // Stage in a stable sibling (.{name}.gtforge-partial) that outlives a failed or killed run,
    // so a later run can continue it (render --resume). Without `resume` such a leftover is an
    // error, unless `overwrite` (then it is discarded).
    bool resumable = false;
    bool resume = false;
  };
  // Checks the path and the overwrite policy, then creates (or, resuming, reopens) the staging
  // folder. Throws std::invalid_argument / std::runtime_error naming the folder and the reason.
  StagedFolder(std::filesystem::path target, Options options);
  ~StagedFolder();
  StagedFolder(const StagedFolder&) = delete;
  StagedFolder& operator=(const StagedFolder&) = delete;

  const std::filesystem::path& path() const { return staging_; }  // write here
  const std::filesystem::path& target() const { return target_; }
  bool resumed() const { return resumed_; }  // an interrupted run's partial output was reopened
  // Writes the manifest of everything staged and swaps the staging folder in for the target.
  void Commit();

 private:
  std::filesystem::path target_, staging_;
  bool resumable_ = false, resumed_ = false, committed_ = false;
};

class StagedParts {
 public:
  enum class RootCheck {
    kOutputFolder,  // root is an -o folder: CheckOutputFolderPath
    kAnyFolder,     // root is a dataset gtforge adds to (fruxel, keypoints) or a file's folder:
                    // it may be the working folder (only its parts are ever replaced)
  };
  // `parts`: the files or folders this run writes, relative to `root`. Each existing part needs
  // `overwrite` and must hold only files root's manifest lists. `root` is created when missing.
  StagedParts(std::filesystem::path root, std::vector<std::filesystem::path> parts, bool overwrite,
              RootCheck check = RootCheck::kOutputFolder);
  ~StagedParts();
  StagedParts(const StagedParts&) = delete;
  StagedParts& operator=(const StagedParts&) = delete;

  // Where to write `part` (one of the parts given, or a file inside a folder part).
  std::filesystem::path path(const std::filesystem::path& part) const { return staging_ / part; }
  const std::filesystem::path& root() const { return root_; }
  // Moves every staged part into place (replacing the old one) and records them in the manifest.
  void Commit();

 private:
  std::filesystem::path root_, staging_;
  std::vector<std::filesystem::path> parts_;
  bool created_root_ = false, committed_ = false;
};

class StagedFile {
 public:
  // Checks `target` with CheckOutputFilePath; an existing file needs `overwrite` and must be
  // listed in its folder's manifest.
  StagedFile(const std::filesystem::path& target, bool overwrite);
  const std::filesystem::path& target() const { return target_; }
  std::filesystem::path path() const { return parts_.path(target_.filename()); }  // write here
  void Commit() { parts_.Commit(); }

 private:
  std::filesystem::path target_;
  StagedParts parts_;
};

// Writes `files` (path relative to `root`, bytes) as the parts of one StagedParts.
void WriteOutputFiles(const std::filesystem::path& root,
                      const std::vector<std::pair<std::filesystem::path, std::string>>& files, bool overwrite);

}  // namespace gtforge
