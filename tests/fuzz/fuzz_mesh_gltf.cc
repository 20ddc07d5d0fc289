// libFuzzer target "mesh_gltf": see fuzz_entries.h (MeshGltf).
#include "tests/fuzz/fuzz_entries.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  return gtforge::fuzz::RunOrAbort(gtforge::fuzz::MeshGltf, data, size);
}
