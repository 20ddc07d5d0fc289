// NumPy .npy files, format version 1.0 (DESIGN.md §3.5): magic "\x93NUMPY", version 1.0, a
// little-endian uint16 header length, the header dict
// "{'descr': '<u2', 'fortran_order': False, 'shape': (H, W, D), }" padded with spaces and a final
// '\n' so that magic + length + dict is a multiple of 64 bytes, then the raw C-order data.
// Writers go through WriteFileAtomic; readers throw std::runtime_error naming the file.
#pragma once

#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <string>
#include <vector>

namespace gtforge {

enum class NpyDtype { kU1, kU2, kU4, kF4, kF8, kI4 };

// The descr string ('|u1', '<u2', '<u4', '<f4', '<f8', '<i4') and the element size in bytes.
const char* NpyDescr(NpyDtype dtype);
size_t NpyItemSize(NpyDtype dtype);

struct NpyArray {
  NpyDtype dtype = NpyDtype::kU1;
  std::vector<size_t> shape;
  std::string data;  // raw little-endian C-order bytes
  size_t size() const;  // element count (product of the shape)
};

// The whole file: header + data. `data` must hold size(shape) * itemsize bytes.
std::string EncodeNpy(NpyDtype dtype, const std::vector<size_t>& shape, const void* data, size_t bytes);
// Parses a version 1.0/2.0 file with one of the dtypes above, C order; throws naming `what`.
NpyArray DecodeNpy(const std::string& bytes, const std::string& what);

void WriteNpy(const std::filesystem::path& path, NpyDtype dtype, const std::vector<size_t>& shape,
              const void* data, size_t bytes);
NpyArray ReadNpy(const std::filesystem::path& path);

}  // namespace gtforge
