// The repository's copy of ScanNet's labels tsv, the default of every command's --labels option.
#pragma once

#include <filesystem>

namespace gtforge {

// samples/scannet/scannetv2-labels.combined.tsv, found from the binary's location
// (build*/tools/gtforge) or the working folder; throws std::runtime_error asking for --labels.
std::filesystem::path DefaultScannetLabelsTsv();

}  // namespace gtforge
