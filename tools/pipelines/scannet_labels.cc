#include "tools/pipelines/scannet_labels.h"

#include <stdexcept>
#include <string>
#include <vector>

namespace gtforge {

std::filesystem::path DefaultScannetLabelsTsv() {
  namespace fs = std::filesystem;
  constexpr const char* kLabelsTsvName = "scannetv2-labels.combined.tsv";
  std::vector<fs::path> candidates;
  std::error_code ec;
  const fs::path exe = fs::read_symlink("/proc/self/exe", ec);
  if (!ec) {
    fs::path dir = exe.parent_path();
    for (int up = 0; up < 4 && !dir.empty(); ++up, dir = dir.parent_path())
      candidates.push_back(dir / "samples" / "scannet" / kLabelsTsvName);
  }
  candidates.push_back(fs::path("samples") / "scannet" / kLabelsTsvName);
  for (const fs::path& c : candidates)
    if (fs::is_regular_file(c, ec)) return c;
  throw std::runtime_error(std::string("cannot find the repository's samples/scannet/") + kLabelsTsvName +
                           "; pass --labels PATH/scannetv2-labels.combined.tsv");
}

}  // namespace gtforge
