// BOP model PLY output (bop_toolkit inout.save_ply layout), e.g. models/obj_000001.ply.
#pragma once

#include <filesystem>
#include <vector>

#include "libdata/mesh.h"

namespace gtforge {

// Writes `mesh` to `path`: vertex x y z, nx ny nz (float; area-weighted vertex normals, zero for
// vertices in no face), red green blue (uchar) when the mesh has vertex colours, texture_u
// texture_v (float) when it has uvs and a texture; faces as "list uchar int vertex_indices".
// Coordinates are multiplied by `scale` (metres to file units; BOP models use 1000 for mm).
// texture_v is written OpenGL-style, v = 0 at the image bottom (texture_v = 1 - mesh v), as BOP
// models and bop_toolkit's renderers (which flip the image up-down) expect. The texture goes
// beside the PLY as <stem>.png, named in "comment TextureFile <stem>.png", written first.
// Binary little-endian by default, ASCII (9 significant digits) when `binary` is false. Every
// file is written atomically. Throws std::runtime_error naming the path on invalid input.
void WritePly(const std::filesystem::path& path, const TriangleMesh& mesh, double scale,
              bool binary = true);

// Area-weighted per-vertex normals (unit length; zero where no face touches a vertex).
std::vector<Eigen::Vector3f> VertexNormals(const TriangleMesh& mesh);

}  // namespace gtforge
