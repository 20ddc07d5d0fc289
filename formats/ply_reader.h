// A PLY reader of its own (ascii, binary little and big endian): assimp 5.2's binary PLY
// loader misreads large files (values across its internal buffer boundary come back as NaN),
// and ScanNet and BOP models are large binary PLYs. Reads vertex x y z, colours (red green
// blue as uchar or float, or diffuse_*), uvs (texture_u/texture_v, s/t or u/v; OpenGL v = 0
// at the bottom, flipped here to gtforge's v = 0 at the top), "comment TextureFile <name>",
// faces (vertex_indices or vertex_index lists of any integer type; polygons fan-triangulated).
#pragma once

#include <filesystem>
#include <map>
#include <string>
#include <vector>

#include "formats/mesh_io_internal.h"

namespace gtforge {

// Every element of a PLY file as parsed: scalar properties as columns of doubles, list
// properties as flattened values with per-row offsets.
struct PlyData {
  struct Element {
    std::string name;
    size_t count = 0;
    std::map<std::string, std::vector<double>> scalars;
    std::map<std::string, std::vector<long long>> lists;          // flattened values
    std::map<std::string, std::vector<size_t>> list_offsets;      // count + 1 offsets
  };
  std::vector<Element> elements;
  std::vector<std::string> comments;
  const Element* Find(const std::string& name) const;
};

// Parses any PLY file; throws std::runtime_error "<path>: <what>" (bad header, truncated data).
PlyData ReadPlyData(const std::filesystem::path& path);

namespace mesh_io {
// The mesh of a PLY file as one part (texture loaded when named by a TextureFile comment).
std::vector<MeshPart> ReadPlyParts(const std::filesystem::path& path, std::vector<std::string>& warnings);
}  // namespace mesh_io

}  // namespace gtforge
