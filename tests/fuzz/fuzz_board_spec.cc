// libFuzzer target "board_spec": see fuzz_entries.h (BoardSpec).
#include "tests/fuzz/fuzz_entries.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  return gtforge::fuzz::RunOrAbort(gtforge::fuzz::BoardSpec, data, size);
}
