// NumPy .npz archives: a ZIP file of .npy members, as numpy.savez / savez_compressed write them
// and numpy.load reads them (zipfile). Members are DEFLATE-compressed by zlib (method 8, raw
// deflate) or STORED (method 0); one local header + data per member, then the central directory
// and the end record; no ZIP64, so the archive must stay under 4 GiB. Timestamps are fixed
// (1980-01-01 00:00) so the same arrays give byte-identical files.
// zlib reaches gtforge_formats through OpenEXR::OpenEXR's link interface (ZLIB::ZLIB).
#pragma once

#include <filesystem>
#include <string>
#include <vector>

#include "formats/npy.h"

namespace gtforge {

struct NpzMember {
  std::string name;  // numpy's key: the member is stored as name + ".npy"
  std::string npy;   // a whole .npy file (EncodeNpy)
};

// The archive bytes; `compress` = deflate (zlib level 6), otherwise stored.
std::string EncodeNpz(const std::vector<NpzMember>& members, bool compress = true);
// Parses an archive written by EncodeNpz or numpy (stored or deflated members, no ZIP64);
// checks every CRC. Throws std::runtime_error naming `what`.
std::vector<NpzMember> DecodeNpz(const std::string& bytes, const std::string& what);

// One array as `name` in a new archive, through WriteFileAtomic.
void WriteNpz(const std::filesystem::path& path, const std::string& name, NpyDtype dtype,
              const std::vector<size_t>& shape, const void* data, size_t bytes, bool compress = true);

// A .npy file, or the only member (or the member `name` when given) of a .npz file, by the
// path's extension. Throws std::runtime_error naming the file.
NpyArray ReadNpyOrNpz(const std::filesystem::path& path, const std::string& name = "");

}  // namespace gtforge
