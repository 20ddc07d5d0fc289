#include "formats/mesh_io.h"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <limits>
#include <new>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>
#include <stdexcept>
#include <string_view>

#include "formats/image_check.h"
#include "formats/mesh_io_internal.h"
#include "formats/ply_reader.h"

namespace gtforge {
namespace mesh_io {

Image8 DecodeImageRgb(const unsigned char* bytes, size_t size) {
  Image8 out;
  if (bytes == nullptr || size == 0) return out;
  // A damaged texture is "cannot be decoded" (a warning of the caller), not a grey half-image
  // with libjpeg / libpng lines on stderr.
  const std::string_view view(reinterpret_cast<const char*>(bytes), size);
  if (LooksLikeJpeg(view) && !JpegStructureProblem(view).empty()) return out;
  if (LooksLikePng(view) && !PngStructureProblem(view).empty()) return out;
  if (size > static_cast<size_t>(std::numeric_limits<int>::max())) return out;
  QuietOpenCvLogging();
  const cv::Mat raw(1, static_cast<int>(size), CV_8U, const_cast<unsigned char*>(bytes));
  cv::Mat bgr;
  try {
    bgr = cv::imdecode(raw, cv::IMREAD_COLOR);  // 8-bit, 3 channels, alpha dropped
  } catch (const cv::Exception&) {
    return out;
  }
  if (bgr.empty()) return out;
  cv::Mat rgb;
  cv::cvtColor(bgr, rgb, cv::COLOR_BGR2RGB);
  out = Image8(rgb.cols, rgb.rows, 3);
  for (int y = 0; y < rgb.rows; ++y)
    std::copy_n(rgb.ptr<uint8_t>(y), static_cast<size_t>(rgb.cols) * 3, &out.at(0, y));
  return out;
}

namespace {

// One kind of texture of a part: the image and the key naming it among parts.
struct PartMap {
  std::shared_ptr<const Image8> MeshPart::*texture;
  std::string MeshPart::*key;
  const char* what;
  uint8_t bit;  // TriangleMesh's map bit (0: the base colour texture, always on `uvs`)
};
constexpr PartMap kBaseMap{&MeshPart::texture, &MeshPart::texture_key, "texture", 0};
constexpr PartMap kMetallicRoughnessMap{&MeshPart::metallic_roughness_texture, &MeshPart::metallic_roughness_key,
                                        "metallic-roughness texture", TriangleMesh::kMetallicRoughnessMap};
constexpr PartMap kNormalMap{&MeshPart::normal_texture, &MeshPart::normal_key, "normal texture", TriangleMesh::kNormalMap};

// The first part with a map of this kind (a texture and uvs to sample it); null if none.
const MeshPart* FirstWithMap(const std::vector<MeshPart>& parts, const PartMap& map) {
  for (const MeshPart& p : parts)
    if (!p.faces.empty() && p.*map.texture && !p.uvs.empty()) return &p;
  return nullptr;
}

// Whether `part` samples the kept map of this kind (the same texture, on the same of its two uv
// sets); a warning when it has another one, which is not kept.
bool UsesKeptMap(const MeshPart& part, size_t index, const MeshPart* kept, const PartMap& map,
                 std::vector<std::string>& warnings) {
  if (!kept || !(part.*map.texture) || part.uvs.empty()) return false;
  if (part.*map.key != kept->*map.key) {
    warnings.push_back("part " + std::to_string(index) + " uses " + map.what + " '" + part.*map.key + "'; only '" +
                       kept->*map.key + "' is kept");
    return false;
  }
  if ((part.uvs2_maps & map.bit) == (kept->uvs2_maps & map.bit)) return true;
  warnings.push_back("part " + std::to_string(index) + " samples " + map.what + " '" + part.*map.key +
                     "' with another uv set than the part it is kept from; left out there");
  return false;
}

}  // namespace

TriangleMesh MergeParts(const std::vector<MeshPart>& parts, std::vector<std::string>& warnings) {
  TriangleMesh mesh;
  const MeshPart* textured = FirstWithMap(parts, kBaseMap);
  const MeshPart* mr = FirstWithMap(parts, kMetallicRoughnessMap);
  const MeshPart* normal = FirstWithMap(parts, kNormalMap);
  const MeshPart* with_material = nullptr;
  bool any_colors = false, diffuse_differs = false;
  for (const MeshPart& p : parts) {
    if (p.faces.empty()) continue;
    if (!p.colors.empty()) any_colors = true;
    if (!p.colors.empty() && p.colors_srgb) mesh.vertex_colors_srgb = true;
    if (p.has_material) {
      if (!with_material) with_material = &p;
      else if (p.diffuse != with_material->diffuse) diffuse_differs = true;
    }
  }
  const bool textured_mesh = textured != nullptr;
  const bool mapped_mesh = textured_mesh || mr || normal;  // keeps uvs
  const bool colored = any_colors || (!textured_mesh && diffuse_differs);
  if (textured_mesh) {
    mesh.texture = *textured->texture;
    mesh.texture_factor = textured->texture_factor;
  }
  if (mr) mesh.metallic_roughness_texture = *mr->metallic_roughness_texture;
  if (normal) {
    mesh.normal_texture = *normal->normal_texture;
    mesh.normal_scale = normal->normal_scale;
  }
  mesh.uvs2_maps = static_cast<uint8_t>((mr ? mr->uvs2_maps & TriangleMesh::kMetallicRoughnessMap : 0) |
                                        (normal ? normal->uvs2_maps & TriangleMesh::kNormalMap : 0));
  if (with_material) {
    mesh.base_color = with_material->diffuse;
    mesh.roughness = with_material->roughness;
    mesh.metallic = with_material->metallic;
    mesh.specular = with_material->specular;
  }

  for (size_t i = 0; i < parts.size(); ++i) {
    const MeshPart& p = parts[i];
    if (p.faces.empty()) continue;
    const int offset = static_cast<int>(mesh.vertices.size());
    mesh.vertices.insert(mesh.vertices.end(), p.vertices.begin(), p.vertices.end());
    for (const auto& f : p.faces) mesh.faces.push_back(f + Eigen::Vector3i::Constant(offset));
    if (colored) {
      if (!p.colors.empty()) mesh.vertex_colors.insert(mesh.vertex_colors.end(), p.colors.begin(), p.colors.end());
      else mesh.vertex_colors.resize(mesh.vertices.size(), p.diffuse);
    }
    // A base texture other than the kept one stays sampled (wrong colours, the warning says so).
    UsesKeptMap(p, i, textured, kBaseMap, warnings);
    const uint8_t maps =
        (UsesKeptMap(p, i, mr, kMetallicRoughnessMap, warnings) ? TriangleMesh::kMetallicRoughnessMap : 0) |
        (UsesKeptMap(p, i, normal, kNormalMap, warnings) ? TriangleMesh::kNormalMap : 0);
    mesh.face_maps.resize(mesh.faces.size(), maps);
    if (mapped_mesh) {
      if (!p.uvs.empty()) {
        mesh.uvs.insert(mesh.uvs.end(), p.uvs.begin(), p.uvs.end());
      } else {
        if (textured_mesh) warnings.push_back("part " + std::to_string(i) + " has no texture coordinates; uv (0, 0) used");
        mesh.uvs.resize(mesh.vertices.size(), Eigen::Vector2f::Zero());
      }
    }
    if (mesh.uvs2_maps != 0) {  // parts without a second set sample no map on it (UsesKeptMap)
      const std::vector<Eigen::Vector2f>& second = p.uvs2.empty() ? p.uvs : p.uvs2;
      mesh.uvs2.insert(mesh.uvs2.end(), second.begin(), second.end());
      mesh.uvs2.resize(mesh.vertices.size(), Eigen::Vector2f::Zero());
    }
  }
  const uint8_t all = (mr ? TriangleMesh::kMetallicRoughnessMap : 0) | (normal ? TriangleMesh::kNormalMap : 0);
  if (std::all_of(mesh.face_maps.begin(), mesh.face_maps.end(), [&](uint8_t m) { return m == all; }))
    mesh.face_maps.clear();  // every face uses every map (or there are none)
  return mesh;
}

}  // namespace mesh_io

namespace {

std::string LowerExtension(const std::filesystem::path& path) {
  std::string ext = path.extension().string();
  std::transform(ext.begin(), ext.end(), ext.begin(),
                 [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  return ext;
}

}  // namespace

namespace {

TriangleMesh LoadMeshUnguarded(const std::filesystem::path& path, double scale, std::vector<std::string>* warnings) {
  const std::string who = path.string();
  if (!(std::isfinite(scale) && scale > 0))
    throw std::runtime_error(who + ": scale must be a positive number, got " + std::to_string(scale));
  std::error_code ec;
  if (!std::filesystem::exists(path, ec)) throw std::runtime_error(who + ": file not found");
  if (!std::filesystem::is_regular_file(path, ec)) throw std::runtime_error(who + ": not a regular file");

  std::vector<std::string> local;
  std::vector<std::string>& warn = warnings ? *warnings : local;
  const std::string ext = LowerExtension(path);
  // PLY has a reader of its own (formats/ply_reader.h: assimp 5.2 misreads large binary PLYs).
  const std::vector<mesh_io::MeshPart> parts =
      (ext == ".gltf" || ext == ".glb") ? mesh_io::ReadGltfParts(path, warn)
      : ext == ".ply"                   ? mesh_io::ReadPlyParts(path, warn)
                                        : mesh_io::ReadAssimpParts(path, warn);
  TriangleMesh mesh = mesh_io::MergeParts(parts, warn);
  mesh.name = who;
  if (mesh.faces.empty()) throw std::runtime_error(who + ": no triangles in the file (points or lines only?)");
  for (size_t i = 0; i < mesh.vertices.size(); ++i) {
    if (!mesh.vertices[i].allFinite())
      throw std::runtime_error(who + ": vertex " + std::to_string(i) + " is not finite (NaN or Inf)");
  }
  if (scale != 1.0) {
    for (size_t i = 0; i < mesh.vertices.size(); ++i) {
      Eigen::Vector3f& v = mesh.vertices[i];
      v = (v.cast<double>() * scale).cast<float>();
      if (!v.allFinite())
        throw std::runtime_error(who + ": vertex " + std::to_string(i) + " times scale " + std::to_string(scale) +
                                 " is not finite (overflows float)");
    }
  }
  try {
    mesh.Check();
  } catch (const std::invalid_argument& e) {
    throw std::runtime_error(e.what());  // Check() names the mesh by `who` already
  }
  return mesh;
}

}  // namespace

TriangleMesh LoadMesh(const std::filesystem::path& path, double scale, std::vector<std::string>* warnings) {
  try {
    return LoadMeshUnguarded(path, scale, warnings);
  } catch (const std::bad_alloc&) {
    throw std::runtime_error(path.string() + ": out of memory loading the mesh (corrupt sizes in the file?)");
  } catch (const std::length_error& e) {
    throw std::runtime_error(path.string() + ": out of memory loading the mesh (" + std::string(e.what()) + ")");
  }
}

TriangleMesh LoadMesh(const std::filesystem::path& path, double scale) {
  return LoadMesh(path, scale, nullptr);
}

}  // namespace gtforge
