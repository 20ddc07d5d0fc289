// Runs every kept input of tests/fuzz/regressions/<target>/ (inputs that once crashed a fuzz
// target) and of tests/fuzz/corpus/<target>/ (the seeds) through the same entry function the
// fuzz target uses. In the normal build this checks the error contract (only std::runtime_error,
// naming the file); under -DGTFORGE_SANITIZE=ON it also catches the memory errors and UB.
#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <string>
#include <typeinfo>
#include <vector>

#include "tests/fuzz/fuzz_entries.h"

namespace gtforge::fuzz {
namespace {
namespace fs = std::filesystem;

std::vector<fs::path> Inputs(const std::string& kind, const std::string& target) {
  std::vector<fs::path> files;
  const fs::path dir = fs::path(GTFORGE_SOURCE_DIR) / "tests/fuzz" / kind / target;
  if (fs::is_directory(dir))
    for (const auto& e : fs::directory_iterator(dir))
      if (e.is_regular_file() && e.path().filename() != "README.md") files.push_back(e.path());
  std::sort(files.begin(), files.end());
  return files;
}

std::string ReadAll(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  return std::string(std::istreambuf_iterator<char>(in), {});
}

void RunAll(const std::string& kind, const std::string& target, size_t min_files) {
  const Entry entry = Entries().at(target);
  const std::vector<fs::path> files = Inputs(kind, target);
  EXPECT_GE(files.size(), min_files) << kind << "/" << target;
  for (const fs::path& f : files) {
    const std::string bytes = ReadAll(f);
    try {
      entry(reinterpret_cast<const uint8_t*>(bytes.data()), bytes.size());
    } catch (const std::exception& e) {
      ADD_FAILURE() << f << ": uncaught " << typeid(e).name() << ": " << e.what();
    }
  }
}

class FuzzInputs : public ::testing::TestWithParam<std::string> {};

TEST_P(FuzzInputs, RegressionsDoNotCrash) { RunAll("regressions", GetParam(), 0); }
TEST_P(FuzzInputs, SeedCorpusDoesNotCrash) { RunAll("corpus", GetParam(), 1); }

std::vector<std::string> TargetNames() {
  std::vector<std::string> names;
  for (const auto& [name, entry] : Entries()) names.push_back(name);
  return names;
}

INSTANTIATE_TEST_SUITE_P(Targets, FuzzInputs, ::testing::ValuesIn(TargetNames()),
                         [](const ::testing::TestParamInfo<std::string>& i) { return i.param; });

// Every folder under corpus/ and regressions/ belongs to a target (a typo would go unrun).
TEST(FuzzInputs, EveryFolderIsATarget) {
  for (const char* kind : {"corpus", "regressions"}) {
    const fs::path dir = fs::path(GTFORGE_SOURCE_DIR) / "tests/fuzz" / kind;
    if (!fs::is_directory(dir)) continue;
    for (const auto& e : fs::directory_iterator(dir))
      if (e.is_directory()) {
        EXPECT_TRUE(Entries().count(e.path().filename().string())) << e.path();
      }
  }
}

}  // namespace
}  // namespace gtforge::fuzz
