// The files gtforge writes for the sample specs (BOP + fruxels + Z-GAN, SIXD 2017, ScanNet
// scans) are byte-identical to the stored digests: refactors must not change a single byte.
// scripts/sample_digests.sh renders them; tests/data/sample_digests.txt holds the expected list.
#include <gtest/gtest.h>

#include <array>
#include <cstdio>
#include <sstream>

#include "formats/atomic_file.h"
#include "tests/test_util.h"

namespace gtforge {
namespace {

std::vector<std::string> Lines(const std::string& text) {
  std::vector<std::string> out;
  std::istringstream in(text);
  for (std::string line; std::getline(in, line);)
    if (!line.empty()) out.push_back(line);
  return out;
}

TEST(SampleDigests, EveryFileOfTheSampleRendersIsByteIdentical) {
  const std::string cmd = "bash " + testing::Q(testing::SourceDir() / "scripts" / "sample_digests.sh") + " " +
                          testing::Q(testing::GtforgeBinary()) + " 2>&1";
  FILE* pipe = popen(cmd.c_str(), "r");
  ASSERT_NE(pipe, nullptr);
  std::string got;
  std::array<char, 4096> buf;
  for (size_t n; (n = fread(buf.data(), 1, buf.size(), pipe)) > 0;) got.append(buf.data(), n);
  ASSERT_EQ(pclose(pipe), 0) << got;
  const std::vector<std::string> expected =
      Lines(ReadFileBytes(testing::SourceDir() / "tests" / "data" / "sample_digests.txt"));
  const std::vector<std::string> actual = Lines(got);
  ASSERT_GT(expected.size(), 100u);
  EXPECT_EQ(actual.size(), expected.size());
  for (size_t i = 0; i < std::min(actual.size(), expected.size()); ++i) {
    if (actual[i] != expected[i]) {
      ADD_FAILURE() << "first difference at line " << i + 1 << ":\n  expected " << expected[i] << "\n  actual   "
                    << actual[i];
      break;
    }
  }
}

}  // namespace
}  // namespace gtforge
