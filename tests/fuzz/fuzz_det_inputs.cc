// libFuzzer target "det_inputs": see fuzz_entries.h (DetInputs).
#include "tests/fuzz/fuzz_entries.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  return gtforge::fuzz::RunOrAbort(gtforge::fuzz::DetInputs, data, size);
}
