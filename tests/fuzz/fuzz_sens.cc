// libFuzzer target "sens": see fuzz_entries.h (Sens).
#include "tests/fuzz/fuzz_entries.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  return gtforge::fuzz::RunOrAbort(gtforge::fuzz::Sens, data, size);
}
