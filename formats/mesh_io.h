// Mesh input: glTF 2.0 (.gltf/.glb) through tinygltf, every other format through assimp, merged
// into one TriangleMesh in metres with v = 0 at the texture's top row.
//
// Merging a file's parts (glTF primitives / assimp meshes) into one TriangleMesh:
// - geometry: all triangles of all parts, node transforms applied, indices offset;
//   points and lines are dropped; a mirroring glTF node transform flips the winding back.
// - colours: if any part has vertex colours, every part gets them (a part without takes its
//   material's diffuse colour); if no part has them, the mesh is untextured and the parts'
//   diffuse colours differ, the per-part diffuse colours become vertex colours.
// - texture: the mesh keeps the texture of the first textured part. Parts using another
//   texture keep their uvs (sampled from the kept texture: wrong colours, a warning says so);
//   untextured parts of a textured mesh get uv (0, 0) and a warning. texture_factor: the
//   glTF baseColorFactor multiplied into its bytes (1 elsewhere).
// - colour spaces (mode `path` decodes them; TriangleMesh): textures are sRGB-encoded; vertex
//   colours are sRGB-encoded when read from PLY (vertex_colors_srgb), linear otherwise.
// - base_color: the diffuse colour of the first part that has a material (glTF:
//   baseColorFactor, which is also multiplied into the texture and COLOR_0; assimp: the
//   material's base or diffuse colour; assimp's generated "DefaultMaterial" is ignored).
// - glTF metallicRoughnessTexture / normalTexture (linear, factors not multiplied in): the mesh
//   keeps the first part's map of each kind; face_maps marks the faces of parts that use it
//   (another map: a warning, those faces unmapped). Two uv sets: `uvs` is the base colour
//   texture's TEXCOORD_n (else the first map's), `uvs2` the other set the metallic-roughness or
//   normal map names (uvs2_maps marks which); a map on a third set is dropped with a warning,
//   and so is a map that another part samples with its other set (those faces unmapped).
//   assimp: NORMALS textures (OBJ norm) as normal maps, HEIGHT (OBJ map_Bump / bump) turned
//   into normal maps by central differences (assimp_reader.cc, NormalsFromHeight).
// - uvs are kept only when the mesh is textured or has one of those maps; they are passed through unwrapped (glTF allows
//   repeat: BoxTextured has u up to 6). assimp's bottom-up v is flipped to v = 1 - v.
// Textures are decoded by OpenCV (cv::imdecode) on both paths, alpha dropped, RGB kept.
// assimp imports raw first (NaN check, then post-processing: joining would hide a NaN vertex);
// vertices split only by position, colour and uv (file normals are dropped). PLY files are
// checked structurally before assimp sees them (assimp 5.2.5 hangs on a header without
// end_header, crashes on a truncated binary body, drops out-of-range face indices).
#pragma once

#include <filesystem>
#include <string>
#include <vector>

#include "libdata/mesh.h"

namespace gtforge {

// Loads every triangle of the file at `path`, multiplying coordinates by `scale` (file units
// to metres). Throws std::runtime_error starting with the path: missing or unreadable file,
// no triangles, non-finite vertices. The result has passed TriangleMesh::Check().
TriangleMesh LoadMesh(const std::filesystem::path& path, double scale = 1.0);

// As above; appends non-fatal problems (missing texture files, mixed textures) to `warnings`.
TriangleMesh LoadMesh(const std::filesystem::path& path, double scale,
                      std::vector<std::string>* warnings);

}  // namespace gtforge
