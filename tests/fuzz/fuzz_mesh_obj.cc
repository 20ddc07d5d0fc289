// libFuzzer target "mesh_obj": see fuzz_entries.h (MeshObj).
#include "tests/fuzz/fuzz_entries.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  return gtforge::fuzz::RunOrAbort(gtforge::fuzz::MeshObj, data, size);
}
