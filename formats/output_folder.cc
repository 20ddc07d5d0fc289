#include "formats/output_folder.h"

#include <fcntl.h>
#include <signal.h>
#include <stdio.h>  // renameat2
#include <sys/file.h>
#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <cerrno>
#include <cstdlib>
#include <cstring>
#include <nlohmann/json.hpp>
#include <stdexcept>

#include "formats/atomic_file.h"

namespace gtforge {

namespace fs = std::filesystem;

namespace {

constexpr char kStagingTag[] = ".gtforge-staging-";
constexpr char kPartialTag[] = ".gtforge-partial";

// `p` without a trailing separator ("out/demo/" -> "out/demo"), lexically normal.
fs::path Stripped(const fs::path& p) {
  fs::path n = p.lexically_normal();
  while (n.has_relative_path() && n.filename().empty()) n = n.parent_path();
  return n;
}

// Absolute, with the symbolic links of its existing prefix resolved.
fs::path Resolved(const fs::path& p) { return Stripped(fs::weakly_canonical(fs::absolute(p))); }

bool IsSameOrAncestor(const fs::path& a, const fs::path& b) {  // a == b or a contains b
  const fs::path rel = b.lexically_relative(a);
  return !rel.empty() && (rel == "." || *rel.begin() != "..");
}

bool IsStagingName(const std::string& name) {
  return name.find(kStagingTag) != std::string::npos ||
         (name.size() > std::strlen(kPartialTag) && name.rfind(kPartialTag) == name.size() - std::strlen(kPartialTag));
}

bool Exists(const fs::path& p) {
  std::error_code ec;
  return fs::symlink_status(p, ec).type() != fs::file_type::not_found && !ec;
}

// Removes the staging folders in `dir` named `prefix` + "{pid}-{n}" whose process is gone (a
// killed run's leftovers); never one of a live process.
void RemoveStaleStaging(const fs::path& dir, const std::string& prefix) {
  std::error_code ec;
  if (!fs::is_directory(dir.empty() ? fs::path(".") : dir, ec)) return;
  for (const auto& e : fs::directory_iterator(dir.empty() ? fs::path(".") : dir, ec)) {
    const std::string name = e.path().filename().string();
    if (name.rfind(prefix, 0) != 0 || !e.is_directory()) continue;
    const long pid = std::strtol(name.c_str() + prefix.size(), nullptr, 10);
    if (pid > 0 && ::kill(static_cast<pid_t>(pid), 0) != 0 && errno == ESRCH) fs::remove_all(e.path(), ec);
  }
}

std::string ProcessTag() {
  static std::atomic<unsigned> counter{0};
  return std::to_string(::getpid()) + "-" + std::to_string(counter++);
}

// Throws unless every file under root/part is listed in root's manifest.
void CheckOwned(const fs::path& root, const fs::path& part_in, const std::string& what) {
  const fs::path part = part_in.lexically_normal();
  const fs::path dir = part.empty() ? root : root / part;
  std::vector<std::string> files;
  if (fs::is_directory(fs::symlink_status(dir))) {
    for (const std::string& f : ListOutputFiles(dir)) files.push_back(part.empty() ? f : (part / f).generic_string());
  } else {
    files.push_back(part.generic_string());
  }
  if (files.empty()) return;
  const std::set<std::string> manifest = ReadManifest(root);
  for (const std::string& f : files) {
    if (manifest.count(f)) continue;
    const std::string why = fs::exists(root / kManifestName)
                                ? (root / f).string() + " is not in " + (root / kManifestName).string()
                                : "it holds " + (root / f).string() + " and " + root.string() + " has no " +
                                      kManifestName;
    throw std::runtime_error(what + ": --overwrite refuses to replace it: " + why +
                             ", so gtforge did not write it (move it away or delete it yourself)");
  }
}

// Atomically swaps the two existing paths (Linux renameat2 RENAME_EXCHANGE); where the
// filesystem cannot, moves `old_path` aside first. Afterwards `new_path` holds the old entry.
void ExchangeInto(const fs::path& new_path, const fs::path& old_path) {
  if (::renameat2(AT_FDCWD, new_path.c_str(), AT_FDCWD, old_path.c_str(), RENAME_EXCHANGE) == 0) return;
  if (errno != EINVAL && errno != ENOSYS)
    throw std::runtime_error(old_path.string() + ": cannot replace it: " + std::strerror(errno));
  const fs::path aside = old_path.parent_path() / ("." + old_path.filename().string() + kStagingTag + "old-" + ProcessTag());
  fs::rename(old_path, aside);
  fs::rename(new_path, old_path);
  fs::rename(aside, new_path);
}

}  // namespace

void CheckOutputFolderPath(const fs::path& path) {
  if (path.empty()) throw std::invalid_argument("output folder: the path is empty");
  const fs::path abs = Resolved(path);
  if (abs == abs.root_path())
    throw std::invalid_argument(path.string() + ": refusing to write into the filesystem root");
  if (IsSameOrAncestor(abs, Resolved(fs::current_path())))
    throw std::invalid_argument(path.string() + ": refusing to write into the working folder or one of its "
                                "ancestors; name a new or gtforge-written folder");
  if (Exists(abs) && !fs::is_directory(abs))
    throw std::invalid_argument(path.string() + ": exists and is not a folder");
}

void CheckOutputFilePath(const fs::path& path) {
  if (path.empty()) throw std::invalid_argument("output file: the path is empty");
  if (path.filename().empty() || path.filename() == "." || path.filename() == "..")
    throw std::invalid_argument(path.string() + ": expected a file name, got a folder");
  const fs::path abs = Resolved(path);
  if (abs.parent_path() == abs.root_path())
    throw std::invalid_argument(path.string() + ": refusing to write into the filesystem root");
  if (fs::is_directory(abs)) throw std::invalid_argument(path.string() + ": is a folder, expected a file name");
}

std::set<std::string> ReadManifest(const fs::path& folder) {
  const fs::path p = folder / kManifestName;
  if (!Exists(p)) return {};
  std::set<std::string> files;
  try {
    const nlohmann::json j = nlohmann::json::parse(ReadFileBytes(p));
    if (j.at("gtforge_manifest").get<int>() != 1) throw std::runtime_error("unknown version");
    for (const auto& f : j.at("files")) files.insert(f.get<std::string>());
  } catch (const std::exception& e) {
    throw std::runtime_error(p.string() + ": not a gtforge manifest (" + e.what() + ")");
  }
  return files;
}

void WriteManifest(const fs::path& folder, const std::set<std::string>& files) {
  nlohmann::ordered_json j;
  j["gtforge_manifest"] = 1;
  j["note"] = "the files gtforge wrote here; --overwrite replaces this folder only while it holds nothing else";
  j["files"] = files;
  WriteFileAtomic(folder / kManifestName, j.dump(1) + "\n");
}

std::vector<std::string> ListOutputFiles(const fs::path& dir) {
  std::vector<std::string> out;
  for (auto it = fs::recursive_directory_iterator(dir); it != fs::recursive_directory_iterator(); ++it) {
    const std::string name = it->path().filename().string();
    if (it->symlink_status().type() == fs::file_type::directory) {
      if (IsStagingName(name)) it.disable_recursion_pending();
      continue;
    }
    if (it.depth() == 0 && name == kManifestName) continue;
    out.push_back(it->path().lexically_relative(dir).generic_string());
  }
  std::sort(out.begin(), out.end());
  return out;
}

// --- StagedFolder -----------------------------------------------------------------------------

namespace {
fs::path PartialPath(const fs::path& target) {
  return target.parent_path() / ("." + target.filename().string() + kPartialTag);
}
}  // namespace

void CheckFolderWritable(const fs::path& target_in, bool overwrite, bool resumable, bool resume) {
  const fs::path target = Stripped(target_in);
  CheckOutputFolderPath(target);
  const bool target_full = fs::is_directory(target) && !fs::is_empty(target);
  if (resumable && resume && !Exists(PartialPath(target)) && target_full)
    throw std::runtime_error(target.string() + ": --resume: no interrupted gtforge run to continue (" +
                             PartialPath(target).string() +
                             " is missing); the output is complete or was not written by gtforge");
  if (!target_full) return;
  if (!overwrite)
    throw std::runtime_error(target.string() + ": exists and is not empty (--overwrite replaces a folder gtforge " +
                             "wrote" + (resumable ? ", --resume continues an interrupted run" : "") + ")");
  CheckOwned(target, "", target.string());
}

StagedFolder::StagedFolder(fs::path target, Options o) : target_(Stripped(target)), resumable_(o.resumable) {
  CheckFolderWritable(target_, o.overwrite, o.resumable, o.resume);
  const std::string prefix = "." + target_.filename().string() + kStagingTag;
  RemoveStaleStaging(target_.parent_path(), prefix);
  staging_ = o.resumable ? PartialPath(target_) : target_.parent_path() / (prefix + ProcessTag());
  if (o.resumable && Exists(staging_)) {
    if (o.resume) {
      resumed_ = true;
      return;
    }
    if (!o.overwrite)
      throw std::runtime_error(target_.string() + ": an interrupted run left its partial output in " +
                               staging_.string() + "; pass --resume to continue it or --overwrite to discard it");
  }
  fs::remove_all(staging_);
  fs::create_directories(staging_);
}

StagedFolder::~StagedFolder() {
  if (committed_ || resumable_) return;
  std::error_code ec;
  fs::remove_all(staging_, ec);
}

void StagedFolder::Commit() {
  std::set<std::string> files;
  for (std::string& f : ListOutputFiles(staging_)) files.insert(std::move(f));
  WriteManifest(staging_, files);
  if (Exists(target_)) {
    // Checked again: something may have been put there while this run worked.
    CheckOwned(target_, "", target_.string());
    ExchangeInto(staging_, target_);
    fs::remove_all(staging_);
  } else {
    fs::rename(staging_, target_);
  }
  committed_ = true;
}

// --- StagedParts ------------------------------------------------------------------------------

void CheckPartsWritable(const fs::path& root, const std::vector<fs::path>& parts, bool overwrite) {
  for (const fs::path& part : parts) {
    const fs::path n = part.lexically_normal();
    if (n.empty() || n.is_absolute() || *n.begin() == ".." || n == ".")
      throw std::logic_error("output part " + part.string() + " is not a path inside the output folder");
    const fs::path target = root / part;
    if (!Exists(target)) continue;
    if (!overwrite) throw std::runtime_error(target.string() + ": exists (pass --overwrite to replace it)");
    CheckOwned(root, part, target.string());
  }
}

StagedParts::StagedParts(fs::path root, std::vector<fs::path> parts, bool overwrite, RootCheck check)
    : root_(Stripped(root)) {
  for (const fs::path& p : parts) parts_.push_back(p.lexically_normal());
  if (check == RootCheck::kAnyFolder) {
    if (root_.empty()) throw std::invalid_argument("output folder: the path is empty");
    if (Exists(root_) && !fs::is_directory(root_))
      throw std::invalid_argument(root_.string() + ": exists and is not a folder");
  } else {
    CheckOutputFolderPath(root_);
  }
  CheckPartsWritable(root_, parts_, overwrite);
  if (!Exists(root_)) {
    fs::create_directories(root_);
    created_root_ = true;
  }
  RemoveStaleStaging(root_, kStagingTag);
  staging_ = root_ / (kStagingTag + ProcessTag());
  fs::remove_all(staging_);
  fs::create_directories(staging_);
}

StagedParts::~StagedParts() {
  if (committed_) return;
  std::error_code ec;
  fs::remove_all(staging_, ec);
  if (created_root_ && fs::is_empty(root_, ec)) fs::remove(root_, ec);
}

namespace {

// An exclusive flock on a folder for the life of the object: the tasks of a sharded job that
// publish disjoint parts into one folder at once (fruxel --shard) take turns at its manifest.
class FolderLock {
 public:
  explicit FolderLock(const fs::path& folder) : fd_(open(folder.c_str(), O_RDONLY | O_DIRECTORY | O_CLOEXEC)) {
    if (fd_ < 0 || flock(fd_, LOCK_EX) != 0)
      throw std::runtime_error(folder.string() + ": cannot lock the folder to update its manifest: " +
                               std::strerror(errno));
  }
  ~FolderLock() { close(fd_); }  // releases the lock
  FolderLock(const FolderLock&) = delete;
  FolderLock& operator=(const FolderLock&) = delete;

 private:
  int fd_;
};

}  // namespace

void StagedParts::Commit() {
  const FolderLock lock(root_);  // read-modify-write of the manifest
  std::set<std::string> manifest = ReadManifest(root_);
  for (const fs::path& part : parts_) {
    const fs::path staged = staging_ / part, target = root_ / part;
    if (!Exists(staged)) continue;  // declared but not produced: the old part stays
    const std::string key = part.generic_string();
    if (Exists(target)) {
      CheckOwned(root_, part, target.string());
      ExchangeInto(staged, target);
      fs::remove_all(staged);
    } else {
      fs::create_directories(target.parent_path());
      fs::rename(staged, target);
    }
    for (auto it = manifest.begin(); it != manifest.end();)
      it = (*it == key || it->rfind(key + "/", 0) == 0) ? manifest.erase(it) : std::next(it);
    if (fs::is_directory(fs::symlink_status(target))) {
      for (const std::string& f : ListOutputFiles(target)) manifest.insert(key + "/" + f);
    } else {
      manifest.insert(key);
    }
  }
  WriteManifest(root_, manifest);
  fs::remove_all(staging_);
  committed_ = true;
}

// --- StagedFile -------------------------------------------------------------------------------

namespace {
fs::path CheckedFile(const fs::path& target) {
  CheckOutputFilePath(target);
  return target;
}
}  // namespace

StagedFile::StagedFile(const fs::path& target, bool overwrite)
    : target_(CheckedFile(target)),
      parts_(target_.has_parent_path() ? target_.parent_path() : fs::path("."), {target_.filename()}, overwrite,
             StagedParts::RootCheck::kAnyFolder) {}

void WriteOutputFiles(const fs::path& root, const std::vector<std::pair<fs::path, std::string>>& files,
                      bool overwrite) {
  std::vector<fs::path> parts;
  for (const auto& f : files) parts.push_back(f.first);
  StagedParts out(root, parts, overwrite);
  for (const auto& [part, bytes] : files) WriteFileAtomic(out.path(part), bytes);
  out.Commit();
}

}  // namespace gtforge
