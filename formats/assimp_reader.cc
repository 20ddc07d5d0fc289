// Every non-glTF mesh format through assimp: triangulated, node transforms baked in, merged.
#include <assimp/Importer.hpp>
#include <assimp/material.h>
#include <assimp/postprocess.h>
#include <assimp/scene.h>

#include <algorithm>
#include <cctype>
#include <cmath>
#include <initializer_list>
#include <map>
#include <stdexcept>

#include "formats/atomic_file.h"
#include "formats/mesh_io_internal.h"

namespace gtforge::mesh_io {
namespace {

// Metallic-roughness factors of `mat`: glTF-style factors when the file has them, else MTL's
// Ns (Blinn-Phong exponent n -> Beckmann alpha sqrt(2 / (n + 2)), roughness = sqrt(alpha)) and
// Ks (Blender's OBJ exporter writes its "specular" there), clamped to [0, 1].
void ReadPbrFactors(const aiMaterial& mat, MeshPart& part) {
  const auto unit = [](float v) { return std::isfinite(v) ? std::clamp(v, 0.0f, 1.0f) : 0.0f; };
  float v = 0;
  aiColor4D ks;
  if (mat.Get(AI_MATKEY_ROUGHNESS_FACTOR, v) == AI_SUCCESS) {
    part.roughness = unit(v);
  } else if (mat.Get(AI_MATKEY_SHININESS, v) == AI_SUCCESS && std::isfinite(v) && v >= 0) {
    part.roughness = unit(std::sqrt(std::sqrt(2.0f / (v + 2.0f))));
  }
  if (mat.Get(AI_MATKEY_METALLIC_FACTOR, v) == AI_SUCCESS) part.metallic = unit(v);
  if (mat.Get(AI_MATKEY_COLOR_SPECULAR, ks) == AI_SUCCESS) part.specular = unit(std::max({ks.r, ks.g, ks.b}));
}

Image8 FromTexels(const aiTexture& t) {  // uncompressed embedded texture, BGRA texels
  Image8 out(static_cast<int>(t.mWidth), static_cast<int>(t.mHeight), 3);
  for (unsigned y = 0; y < t.mHeight; ++y)
    for (unsigned x = 0; x < t.mWidth; ++x) {
      const aiTexel& p = t.pcData[y * t.mWidth + x];
      out.at(x, y, 0) = p.r;
      out.at(x, y, 1) = p.g;
      out.at(x, y, 2) = p.b;
    }
  return out;
}

// A bump (height) map as a tangent-space normal map, by central differences (wrapping, as the
// texture repeats): height = grey level (mean of RGB) x kBumpTexels texels, so a ramp from black
// to white over N texels tilts the normal by atan(kBumpTexels / N). n = normalize(-dh/dx,
// dh/dy, 1): image x is the tangent (+u), the image's top the bitangent.
constexpr float kBumpTexels = 10.0f;

Image8 NormalsFromHeight(const Image8& height) {
  const int w = height.width, h = height.height;
  const auto at = [&](int x, int y) {
    x = (x % w + w) % w, y = (y % h + h) % h;
    return (height.at(x, y, 0) + height.at(x, y, 1) + height.at(x, y, 2)) / (3 * 255.0f) * kBumpTexels;
  };
  Image8 out(w, h, 3);
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x) {
      const float dx = (at(x + 1, y) - at(x - 1, y)) / 2, dy = (at(x, y + 1) - at(x, y - 1)) / 2;
      const Eigen::Vector3f n = Eigen::Vector3f(-dx, dy, 1).normalized();
      for (int k = 0; k < 3; ++k) out.at(x, y, k) = static_cast<uint8_t>(std::lround((n[k] + 1) / 2 * 255));
    }
  return out;
}

class AssimpTextures {
 public:
  AssimpTextures(const aiScene& scene, const std::filesystem::path& model, std::vector<std::string>& warnings)
      : scene_(scene), dir_(model.parent_path()), who_(model.string()), warnings_(warnings) {}

  // The first texture of `mat` of one of `types`, or null; *key names it.
  std::shared_ptr<const Image8> Get(const aiMaterial& mat, std::initializer_list<aiTextureType> types, std::string* key) {
    aiString name;
    bool found = false;
    for (aiTextureType t : types) {
      if ((found = mat.GetTexture(t, 0, &name) == AI_SUCCESS)) break;
    }
    if (!found) return nullptr;
    *key = name.C_Str();
    if (key->empty()) return nullptr;
    auto it = cache_.find(*key);
    if (it != cache_.end()) return it->second;
    return cache_[*key] = Load(*key);
  }

 private:
  std::shared_ptr<const Image8> Load(const std::string& name) {
    Image8 img;
    if (const aiTexture* t = scene_.GetEmbeddedTexture(name.c_str())) {
      img = t->mHeight == 0 ? DecodeImageRgb(reinterpret_cast<const unsigned char*>(t->pcData), t->mWidth)
                            : FromTexels(*t);
      if (img.empty()) warnings_.push_back(who_ + ": embedded texture '" + name + "' cannot be decoded; ignored");
    } else {
      std::string rel = name;
      std::replace(rel.begin(), rel.end(), '\\', '/');
      std::filesystem::path file = dir_ / rel;
      std::error_code ec;
      if (!std::filesystem::is_regular_file(file, ec)) file = dir_ / std::filesystem::path(rel).filename();
      if (!std::filesystem::is_regular_file(file, ec)) {
        warnings_.push_back(who_ + ": texture file '" + name + "' not found; ignored");
        return nullptr;
      }
      const std::string bytes = ReadFileBytes(file);
      img = DecodeImageRgb(reinterpret_cast<const unsigned char*>(bytes.data()), bytes.size());
      if (img.empty()) warnings_.push_back(who_ + ": texture " + file.string() + " cannot be decoded; ignored");
    }
    if (img.empty()) return nullptr;
    return std::make_shared<Image8>(std::move(img));
  }

  const aiScene& scene_;
  const std::filesystem::path dir_;
  const std::string who_;
  std::vector<std::string>& warnings_;
  std::map<std::string, std::shared_ptr<const Image8>> cache_;
};

}  // namespace

std::vector<MeshPart> ReadAssimpParts(const std::filesystem::path& path, std::vector<std::string>& warnings) {
  const std::string who = path.string();
  Assimp::Importer importer;
  // Normals and tangents go before joining, so vertices split only by position, colour or uv.
  importer.SetPropertyInteger(AI_CONFIG_PP_RVC_FLAGS,
                              aiComponent_NORMALS | aiComponent_TANGENTS_AND_BITANGENTS |
                                  aiComponent_BONEWEIGHTS | aiComponent_ANIMATIONS |
                                  aiComponent_LIGHTS | aiComponent_CAMERAS);
  const unsigned flags = aiProcess_RemoveComponent | aiProcess_Triangulate |
                         aiProcess_JoinIdenticalVertices | aiProcess_PreTransformVertices |
                         aiProcess_SortByPType;  // points and lines split off, skipped below
  std::string ext = path.extension().string();
  for (char& c : ext) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  if (ext == ".ply") CheckPlyStructure(path);
  // Import raw first: joining vertices would silently merge a NaN vertex into another.
  const aiScene* scene = importer.ReadFile(who, 0);
  if (scene == nullptr) throw std::runtime_error(who + ": cannot read mesh: " + importer.GetErrorString());
  bool polygons = false;
  for (unsigned m = 0; m < scene->mNumMeshes; ++m) {
    const aiMesh& in = *scene->mMeshes[m];
    for (unsigned i = 0; i < in.mNumVertices; ++i) {
      const aiVector3D& v = in.mVertices[i];
      if (!(std::isfinite(v.x) && std::isfinite(v.y) && std::isfinite(v.z)))
        throw std::runtime_error(who + ": vertex " + std::to_string(i) + " of mesh " + std::to_string(m) +
                                 " is not finite (NaN or Inf)");
    }
    for (unsigned f = 0; f < in.mNumFaces && !polygons; ++f) polygons = in.mFaces[f].mNumIndices >= 3;
  }
  if (!polygons) throw std::runtime_error(who + ": no triangles in the file (points or lines only?)");
  scene = importer.ApplyPostProcessing(flags);
  if (scene == nullptr) throw std::runtime_error(who + ": cannot process mesh: " + importer.GetErrorString());

  AssimpTextures textures(*scene, path, warnings);
  std::vector<MeshPart> parts;
  for (unsigned m = 0; m < scene->mNumMeshes; ++m) {
    const aiMesh& in = *scene->mMeshes[m];
    MeshPart part;
    for (unsigned f = 0; f < in.mNumFaces; ++f) {
      const aiFace& face = in.mFaces[f];
      if (face.mNumIndices == 3)
        part.faces.emplace_back(int(face.mIndices[0]), int(face.mIndices[1]), int(face.mIndices[2]));
    }
    if (part.faces.empty()) continue;
    for (unsigned i = 0; i < in.mNumVertices; ++i)
      part.vertices.emplace_back(in.mVertices[i].x, in.mVertices[i].y, in.mVertices[i].z);
    if (in.HasVertexColors(0)) {
      for (unsigned i = 0; i < in.mNumVertices; ++i) {
        const aiColor4D& c = in.mColors[0][i];
        part.colors.push_back(Eigen::Vector3f(c.r, c.g, c.b).cwiseMax(0.0f).cwiseMin(1.0f));
      }
    }
    if (in.mMaterialIndex < scene->mNumMaterials) {
      const aiMaterial& mat = *scene->mMaterials[in.mMaterialIndex];
      aiString name;
      mat.Get(AI_MATKEY_NAME, name);
      aiColor4D c;
      if (std::string(name.C_Str()) != AI_DEFAULT_MATERIAL_NAME &&
          (mat.Get(AI_MATKEY_COLOR_DIFFUSE, c) == AI_SUCCESS || mat.Get(AI_MATKEY_BASE_COLOR, c) == AI_SUCCESS)) {
        part.has_material = true;
        part.diffuse = Eigen::Vector3f(c.r, c.g, c.b).cwiseMax(0.0f).cwiseMin(1.0f);
        ReadPbrFactors(mat, part);
      }
      if (in.HasTextureCoords(0)) {
        part.texture = textures.Get(mat, {aiTextureType_DIFFUSE, aiTextureType_BASE_COLOR}, &part.texture_key);
        // OBJ/MTL: norm -> NORMALS (a normal map), map_Bump / bump -> HEIGHT (a bump map).
        part.normal_texture = textures.Get(mat, {aiTextureType_NORMALS}, &part.normal_key);
        if (!part.normal_texture) {
          if (auto height = textures.Get(mat, {aiTextureType_HEIGHT}, &part.normal_key)) {
            part.normal_texture = std::make_shared<Image8>(NormalsFromHeight(*height));
            part.normal_key += " (bump)";
          }
        }
        if (part.texture || part.normal_texture) {
          for (unsigned i = 0; i < in.mNumVertices; ++i)  // assimp: v = 0 at the bottom
            part.uvs.emplace_back(in.mTextureCoords[0][i].x, 1.0f - in.mTextureCoords[0][i].y);
        }
      }
    }
    parts.push_back(std::move(part));
  }
  return parts;
}

}  // namespace gtforge::mesh_io
