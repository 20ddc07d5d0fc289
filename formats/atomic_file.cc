#include "formats/atomic_file.h"

#include <fcntl.h>
#include <unistd.h>

#include <atomic>
#include <cerrno>
#include <cstring>
#include <fstream>
#include <new>
#include <regex>
#include <sstream>
#include <stdexcept>
#include <vector>

namespace gtforge {

namespace fs = std::filesystem;

fs::path TempPathBeside(const fs::path& path) {
  static std::atomic<unsigned> counter{0};
  return path.parent_path() /
         ("." + path.filename().string() + ".tmp" + std::to_string(getpid()) + "_" + std::to_string(counter++));
}

void RemoveStaleTempFiles(const fs::path& dir) {
  static const std::regex kTempName(R"(\..+\.tmp[0-9]+_[0-9]+)");
  std::vector<fs::path> stale;
  for (const auto& e : fs::recursive_directory_iterator(dir)) {
    if (!e.is_directory() && std::regex_match(e.path().filename().string(), kTempName)) stale.push_back(e.path());
  }
  for (const fs::path& p : stale) fs::remove(p);
}

void WriteFileAtomic(const fs::path& path, std::string_view bytes) {
  if (path.has_parent_path()) fs::create_directories(path.parent_path());
  const fs::path tmp = TempPathBeside(path);
  const int fd = ::open(tmp.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0644);
  if (fd < 0) throw std::runtime_error(path.string() + ": cannot create: " + std::strerror(errno));
  size_t done = 0;
  while (done < bytes.size()) {
    const ssize_t n = ::write(fd, bytes.data() + done, bytes.size() - done);
    if (n < 0) {
      if (errno == EINTR) continue;
      const std::string why = std::strerror(errno);
      ::close(fd);
      ::unlink(tmp.c_str());
      throw std::runtime_error(path.string() + ": write failed: " + why);
    }
    done += static_cast<size_t>(n);
  }
  if (::close(fd) != 0 || std::rename(tmp.c_str(), path.c_str()) != 0) {
    const std::string why = std::strerror(errno);
    ::unlink(tmp.c_str());
    throw std::runtime_error(path.string() + ": cannot write: " + why);
  }
}

std::string ReadFileBytes(const fs::path& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw std::runtime_error(path.string() + ": cannot open for reading");
  try {
    std::ostringstream ss;
    ss << in.rdbuf();
    if (in.bad()) throw std::runtime_error(path.string() + ": read failed");
    return ss.str();
  } catch (const std::bad_alloc&) {
    throw std::runtime_error(path.string() + ": out of memory reading the file");
  } catch (const std::length_error&) {
    throw std::runtime_error(path.string() + ": too large to read into memory");
  }
}

}  // namespace gtforge
