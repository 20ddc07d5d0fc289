// Entry functions of the libFuzzer targets in tests/fuzz, shared with the regression test
// (fuzz_regression_test.cc) so that a kept input runs the very same code in the normal build.
//
// Each entry writes the input bytes where the parser expects a file (a per-process temporary
// folder) and calls the real readers. The contract it checks, beyond "no memory error, no UB,
// no hang, no huge allocation" (the sanitizers and libFuzzer check those):
//   - bad input may only throw std::runtime_error, and its message must name the file;
//   - anything else escaping a reader (std::bad_alloc, std::length_error, std::invalid_argument
//     from a bare std::stoi, nlohmann::json exceptions, ...) is a bug: the entry lets it through.
#pragma once

#include <cstddef>
#include <cstdint>
#include <map>
#include <stdexcept>
#include <string>

namespace gtforge::fuzz {

using Entry = void (*)(const uint8_t* data, size_t size);

// Thrown by an entry when a reader's error message does not name the file it read.
struct ContractViolation : std::logic_error {
  using std::logic_error::logic_error;
};

void SceneSpec(const uint8_t* data, size_t size);  // formats/scene_spec_json: ParseSceneSpec
void Ply(const uint8_t* data, size_t size);        // formats/ply_reader: ReadPlyData, LoadMesh(.ply)
void MeshObj(const uint8_t* data, size_t size);    // formats/mesh_io: LoadMesh(.obj) (assimp)
void MeshGltf(const uint8_t* data, size_t size);   // formats/mesh_io: LoadMesh(.gltf / .glb) (tinygltf)
void Sens(const uint8_t* data, size_t size);       // formats/sens_io: SensReader, DecodeSensDepth
void BopJson(const uint8_t* data, size_t size);    // formats/bop_io: every Read* (JSON and results CSV)
void Scannet(const uint8_t* data, size_t size);    // formats/scannet_io: ReadScannetScan, labels tsv
void DetInputs(const uint8_t* data, size_t size);  // formats/detection_io: eval det GT / predictions
void BoardSpec(const uint8_t* data, size_t size);  // formats/aruco_io: board spec, camera, track, objects
void Npy(const uint8_t* data, size_t size);        // formats/npy (+ npz): ReadNpyOrNpz

// Target name (the folder name under corpus/ and regressions/) -> entry.
const std::map<std::string, Entry>& Entries();

// For LLVMFuzzerTestOneInput: runs `entry`; anything it throws is printed and abort()s, which
// libFuzzer reports as a crash and saves the input.
int RunOrAbort(Entry entry, const uint8_t* data, size_t size);

}  // namespace gtforge::fuzz
