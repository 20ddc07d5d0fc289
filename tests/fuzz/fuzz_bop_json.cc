// libFuzzer target "bop_json": see fuzz_entries.h (BopJson).
#include "tests/fuzz/fuzz_entries.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  return gtforge::fuzz::RunOrAbort(gtforge::fuzz::BopJson, data, size);
}
