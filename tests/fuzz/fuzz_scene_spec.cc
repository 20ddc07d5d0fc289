// libFuzzer target "scene_spec": see fuzz_entries.h (SceneSpec).
#include "tests/fuzz/fuzz_entries.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  return gtforge::fuzz::RunOrAbort(gtforge::fuzz::SceneSpec, data, size);
}
