// glTF 2.0 (.gltf / .glb) through tinygltf: triangles of the default scene with node transforms.
#include <Eigen/Geometry>
#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstring>
#include <map>
#include <stdexcept>

#include "formats/atomic_file.h"
#include "formats/json_reader.h"
#include "formats/mesh_io_internal.h"

// Trap on this platform: Debian's libdraco.so.7 (loaded with assimp) exports its own, different
// build of tinygltf under the same names and comes first in the link order, so calls into
// libtinygltf.so bind to draco's copy (ABI mismatch: "one or more FS callback not set").
// gtforge therefore compiles tinygltf's implementation here under a private namespace; images
// are decoded by OpenCV through the image-loader callback, so stb is not needed.
#define tinygltf gtforge_tinygltf
#define TINYGLTF_IMPLEMENTATION
#define TINYGLTF_NO_STB_IMAGE
#define TINYGLTF_NO_STB_IMAGE_WRITE
#include <tiny_gltf.h>

namespace gtforge::mesh_io {
namespace {

// Decodes embedded or external images with OpenCV, so both reader paths give the same pixels.
bool DecodeGltfImage(tinygltf::Image* image, const int index, std::string* err, std::string*,
                     int, int, const unsigned char* bytes, int size, void*) {
  Image8 rgb = DecodeImageRgb(bytes, size > 0 ? static_cast<size_t>(size) : 0);
  if (rgb.empty()) {
    if (err) *err += "image " + std::to_string(index) + " cannot be decoded\n";
    return false;
  }
  image->width = rgb.width;
  image->height = rgb.height;
  image->component = 3;
  image->bits = 8;
  image->pixel_type = TINYGLTF_COMPONENT_TYPE_UNSIGNED_BYTE;
  image->image = std::move(rgb.data);
  return true;
}

class GltfReader {
 public:
  GltfReader(const tinygltf::Model& model, const std::string& who, std::vector<std::string>& warnings)
      : m_(model), who_(who), warnings_(warnings) {}

  std::vector<MeshPart> Read() {
    std::vector<int> roots;
    if (!m_.scenes.empty()) {
      const int s = (m_.defaultScene >= 0 && m_.defaultScene < int(m_.scenes.size())) ? m_.defaultScene : 0;
      roots = m_.scenes[s].nodes;
    } else {  // no scene: every node nobody lists as a child
      std::vector<bool> child(m_.nodes.size(), false);
      for (const auto& n : m_.nodes)
        for (int c : n.children)
          if (c >= 0 && c < int(child.size())) child[c] = true;
      for (size_t i = 0; i < child.size(); ++i)
        if (!child[i]) roots.push_back(int(i));
    }
    for (int r : roots) Visit(r, Eigen::Matrix4d::Identity(), 0);
    return std::move(parts_);
  }

 private:
  [[noreturn]] void Fail(const std::string& what) const { throw std::runtime_error(who_ + ": " + what); }

  static Eigen::Matrix4d LocalMatrix(const tinygltf::Node& n) {
    Eigen::Matrix4d m = Eigen::Matrix4d::Identity();
    if (n.matrix.size() == 16) {
      for (int k = 0; k < 16; ++k) m(k % 4, k / 4) = n.matrix[k];  // column-major
      return m;
    }
    Eigen::Affine3d a = Eigen::Affine3d::Identity();
    if (n.translation.size() == 3) a.translate(Eigen::Vector3d(n.translation[0], n.translation[1], n.translation[2]));
    if (n.rotation.size() == 4)
      a.rotate(Eigen::Quaterniond(n.rotation[3], n.rotation[0], n.rotation[1], n.rotation[2]).normalized());
    if (n.scale.size() == 3) a.scale(Eigen::Vector3d(n.scale[0], n.scale[1], n.scale[2]));
    return a.matrix();
  }

  void Visit(int index, const Eigen::Matrix4d& parent, int depth) {
    if (index < 0 || index >= int(m_.nodes.size())) Fail("node " + std::to_string(index) + " does not exist");
    if (depth > 128) Fail("node hierarchy deeper than 128 (a cycle?)");
    const tinygltf::Node& node = m_.nodes[index];
    const Eigen::Matrix4d world = parent * LocalMatrix(node);
    if (node.mesh >= 0) {
      if (node.mesh >= int(m_.meshes.size())) Fail("node " + std::to_string(index) + " names a missing mesh");
      for (const auto& prim : m_.meshes[node.mesh].primitives) AddPrimitive(prim, world);
    }
    for (int c : node.children) Visit(c, world, depth + 1);
  }

  // Element `i` of accessor `a` as floats; integer types normalised when `normalized`.
  std::vector<float> ReadFloats(int index, bool force_normalized, int* components) const {
    if (index < 0 || index >= int(m_.accessors.size())) Fail("accessor " + std::to_string(index) + " does not exist");
    const tinygltf::Accessor& a = m_.accessors[index];
    const int nc = tinygltf::GetNumComponentsInType(a.type);
    const int cs = tinygltf::GetComponentSizeInBytes(a.componentType);
    if (nc <= 0 || cs <= 0) Fail("accessor " + std::to_string(index) + " has an unknown type");
    if (a.sparse.isSparse) Fail("accessor " + std::to_string(index) + " is sparse (not supported)");
    *components = nc;
    std::vector<float> out(a.count * nc, 0.0f);
    if (a.bufferView < 0) return out;  // all zeros by the spec
    const unsigned char* base = nullptr;
    size_t stride = 0;
    View(a, index, nc * cs, &base, &stride);
    const bool norm = a.normalized || force_normalized;
    for (size_t i = 0; i < a.count; ++i) {
      const unsigned char* e = base + i * stride;
      for (int c = 0; c < nc; ++c) out[i * nc + c] = Component(e + c * cs, a.componentType, norm);
    }
    return out;
  }

  std::vector<uint32_t> ReadIndices(int index) const {
    if (index < 0 || index >= int(m_.accessors.size())) Fail("accessor " + std::to_string(index) + " does not exist");
    const tinygltf::Accessor& a = m_.accessors[index];
    const int cs = tinygltf::GetComponentSizeInBytes(a.componentType);
    if (a.bufferView < 0 || a.sparse.isSparse || cs <= 0) Fail("index accessor " + std::to_string(index) + " is unsupported");
    const unsigned char* base = nullptr;
    size_t stride = 0;
    View(a, index, cs, &base, &stride);
    std::vector<uint32_t> out(a.count);
    for (size_t i = 0; i < a.count; ++i) {
      const unsigned char* e = base + i * stride;
      switch (a.componentType) {
        case TINYGLTF_COMPONENT_TYPE_UNSIGNED_BYTE: out[i] = *e; break;
        case TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT: { uint16_t v; std::memcpy(&v, e, 2); out[i] = v; break; }
        case TINYGLTF_COMPONENT_TYPE_UNSIGNED_INT: { uint32_t v; std::memcpy(&v, e, 4); out[i] = v; break; }
        default: Fail("index accessor " + std::to_string(index) + " has a non-unsigned component type");
      }
    }
    return out;
  }

  void View(const tinygltf::Accessor& a, int index, size_t elem, const unsigned char** base, size_t* stride) const {
    if (a.bufferView >= int(m_.bufferViews.size())) Fail("accessor " + std::to_string(index) + " names a missing bufferView");
    const tinygltf::BufferView& v = m_.bufferViews[a.bufferView];
    if (v.buffer < 0 || v.buffer >= int(m_.buffers.size())) Fail("bufferView of accessor " + std::to_string(index) + " names a missing buffer");
    const std::vector<unsigned char>& data = m_.buffers[v.buffer].data;
    *stride = v.byteStride > 0 ? v.byteStride : elem;
    const size_t start = v.byteOffset + a.byteOffset;
    const size_t need = a.count == 0 ? 0 : (a.count - 1) * *stride + elem;
    if (a.byteOffset + need > v.byteLength || start + need > data.size())
      Fail("accessor " + std::to_string(index) + " reads past the end of its buffer");
    *base = data.data() + start;
  }

  static float Component(const unsigned char* p, int type, bool norm) {
    switch (type) {
      case TINYGLTF_COMPONENT_TYPE_FLOAT: { float v; std::memcpy(&v, p, 4); return v; }
      case TINYGLTF_COMPONENT_TYPE_UNSIGNED_BYTE: return norm ? *p / 255.0f : *p;
      case TINYGLTF_COMPONENT_TYPE_BYTE: { int8_t v; std::memcpy(&v, p, 1); return norm ? std::max(v / 127.0f, -1.0f) : v; }
      case TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT: { uint16_t v; std::memcpy(&v, p, 2); return norm ? v / 65535.0f : v; }
      case TINYGLTF_COMPONENT_TYPE_SHORT: { int16_t v; std::memcpy(&v, p, 2); return norm ? std::max(v / 32767.0f, -1.0f) : v; }
      case TINYGLTF_COMPONENT_TYPE_UNSIGNED_INT: { uint32_t v; std::memcpy(&v, p, 4); return float(v); }
      default: return 0.0f;
    }
  }

  void AddPrimitive(const tinygltf::Primitive& prim, const Eigen::Matrix4d& world) {
    const int mode = prim.mode < 0 ? TINYGLTF_MODE_TRIANGLES : prim.mode;
    if (mode != TINYGLTF_MODE_TRIANGLES && mode != TINYGLTF_MODE_TRIANGLE_STRIP && mode != TINYGLTF_MODE_TRIANGLE_FAN)
      return;  // points and lines
    const auto pos_it = prim.attributes.find("POSITION");
    if (pos_it == prim.attributes.end()) return;
    MeshPart part;
    int nc = 0;
    const std::vector<float> pos = ReadFloats(pos_it->second, false, &nc);
    if (nc != 3) Fail("POSITION accessor is not VEC3");
    const size_t n = pos.size() / 3;
    const Eigen::Matrix3d lin = world.topLeftCorner<3, 3>();
    const Eigen::Vector3d t = world.topRightCorner<3, 1>();
    for (size_t i = 0; i < n; ++i) {
      const Eigen::Vector3f v = (lin * Eigen::Vector3d(pos[3 * i], pos[3 * i + 1], pos[3 * i + 2]) + t).cast<float>();
      if (!v.allFinite())  // NaN / Inf in the buffer, or a node transform that overflows float
        Fail("POSITION accessor " + std::to_string(pos_it->second) + ": vertex " + std::to_string(i) +
             " is not finite (NaN or Inf, after the node transform)");
      part.vertices.push_back(v);
    }

    std::vector<uint32_t> idx;
    if (prim.indices >= 0) idx = ReadIndices(prim.indices);
    else for (uint32_t i = 0; i < n; ++i) idx.push_back(i);
    for (uint32_t i : idx)
      if (i >= n) Fail("index " + std::to_string(i) + " out of range of " + std::to_string(n) + " vertices");
    const bool flip = lin.determinant() < 0;
    auto add = [&](uint32_t a, uint32_t b, uint32_t c) {
      if (flip) std::swap(b, c);
      part.faces.emplace_back(int(a), int(b), int(c));
    };
    if (mode == TINYGLTF_MODE_TRIANGLES) {
      for (size_t i = 0; i + 2 < idx.size(); i += 3) add(idx[i], idx[i + 1], idx[i + 2]);
    } else if (mode == TINYGLTF_MODE_TRIANGLE_STRIP) {
      for (size_t i = 0; i + 2 < idx.size(); ++i)
        (i % 2 == 0) ? add(idx[i], idx[i + 1], idx[i + 2]) : add(idx[i + 1], idx[i], idx[i + 2]);
    } else {
      for (size_t i = 1; i + 1 < idx.size(); ++i) add(idx[0], idx[i], idx[i + 1]);
    }

    Eigen::Vector3f factor = Eigen::Vector3f::Ones();
    const tinygltf::TextureInfo* base_tex = nullptr;
    const tinygltf::TextureInfo* mr_tex = nullptr;
    const tinygltf::NormalTextureInfo* normal_tex = nullptr;
    if (prim.material >= 0 && prim.material < int(m_.materials.size())) {
      const tinygltf::Material& mat = m_.materials[prim.material];
      const auto& pbr = mat.pbrMetallicRoughness;
      if (pbr.baseColorFactor.size() >= 3)
        factor = Eigen::Vector3f(float(pbr.baseColorFactor[0]), float(pbr.baseColorFactor[1]), float(pbr.baseColorFactor[2]));
      part.has_material = true;
      part.diffuse = factor;
      part.roughness = static_cast<float>(std::clamp(pbr.roughnessFactor, 0.0, 1.0));
      part.metallic = static_cast<float>(std::clamp(pbr.metallicFactor, 0.0, 1.0));
      if (pbr.baseColorTexture.index >= 0) base_tex = &pbr.baseColorTexture;
      if (pbr.metallicRoughnessTexture.index >= 0) mr_tex = &pbr.metallicRoughnessTexture;
      if (mat.normalTexture.index >= 0) normal_tex = &mat.normalTexture;
      if (normal_tex && !std::isfinite(normal_tex->scale)) Fail("material " + std::to_string(prim.material) + ": normalTexture.scale is not finite");
    }
    const auto col_it = prim.attributes.find("COLOR_0");
    if (col_it != prim.attributes.end()) {
      const std::vector<float> col = ReadFloats(col_it->second, true, &nc);
      if ((nc != 3 && nc != 4) || col.size() / nc != n) Fail("COLOR_0 is not VEC3/VEC4 per vertex");
      for (size_t i = 0; i < n; ++i)
        part.colors.push_back(Eigen::Vector3f(col[nc * i], col[nc * i + 1], col[nc * i + 2]).cwiseProduct(factor).cwiseMax(0.0f).cwiseMin(1.0f));
    }
    // Two uv sets per mesh: `uvs` is the base colour texture's TEXCOORD_n (else the
    // metallic-roughness or normal texture's), `uvs2` another set a map names; a map on a
    // third set, or whose TEXCOORD attribute is missing, is dropped with a warning.
    int first = base_tex ? base_tex->texCoord : mr_tex ? mr_tex->texCoord : normal_tex ? normal_tex->texCoord : -1;
    bool has_first = first >= 0 && ReadUvs(prim, first, n, &part.uvs);
    int second = -1;  // the first other set a map names that the primitive has
    for (const int set : {mr_tex ? mr_tex->texCoord : -1, normal_tex ? normal_tex->texCoord : -1})
      if (second < 0 && set >= 0 && set != first && prim.attributes.count("TEXCOORD_" + std::to_string(set))) second = set;
    bool has_second = second >= 0 && ReadUvs(prim, second, n, &part.uvs2);
    if (!has_first && has_second) {  // the only set there is becomes the first
      std::swap(first, second);
      part.uvs.swap(part.uvs2);
      std::swap(has_first, has_second);
    }
    // The mesh's uv set (1: uvs, 2: uvs2) a map on TEXCOORD_`set` samples; 0 (with a warning): none.
    const auto uv_set = [&](int set, const char* what) {
      if (set == first && has_first) return 1;
      if (set == second && has_second) return 2;
      warnings_.push_back(who_ + ": " + what + " uses TEXCOORD_" + std::to_string(set) +
                          (set == first || set == second ? ", which the primitive lacks" : ", a third uv set") + "; ignored");
      return 0;
    };
    if (base_tex && uv_set(base_tex->texCoord, "baseColorTexture")) {
      part.texture = Texture(base_tex->index, factor, &part.texture_key);
      part.texture_factor = factor;
    }
    if (const int set = mr_tex ? uv_set(mr_tex->texCoord, "metallicRoughnessTexture") : 0) {
      part.metallic_roughness_texture = Texture(mr_tex->index, Eigen::Vector3f::Ones(), &part.metallic_roughness_key);
      if (set == 2 && part.metallic_roughness_texture) part.uvs2_maps |= TriangleMesh::kMetallicRoughnessMap;
    }
    if (const int set = normal_tex ? uv_set(normal_tex->texCoord, "normalTexture") : 0) {
      part.normal_texture = Texture(normal_tex->index, Eigen::Vector3f::Ones(), &part.normal_key);
      part.normal_scale = static_cast<float>(normal_tex->scale);
      if (set == 2 && part.normal_texture) part.uvs2_maps |= TriangleMesh::kNormalMap;
    }
    if (!part.texture && !part.metallic_roughness_texture && !part.normal_texture) part.uvs.clear();
    if (part.uvs2_maps == 0) part.uvs2.clear();
    parts_.push_back(std::move(part));
  }

  // TEXCOORD_`set` of the primitive (VEC2 per vertex, v = 0 at the top as glTF) into *uvs; false
  // when the primitive has no such attribute.
  bool ReadUvs(const tinygltf::Primitive& prim, int set, size_t n, std::vector<Eigen::Vector2f>* uvs) {
    const auto it = prim.attributes.find("TEXCOORD_" + std::to_string(set));
    if (it == prim.attributes.end()) return false;
    int nc = 0;
    const std::vector<float> uv = ReadFloats(it->second, true, &nc);
    if (nc != 2 || uv.size() / 2 != n) Fail("TEXCOORD_" + std::to_string(set) + " accessor is not VEC2 per vertex");
    for (size_t i = 0; i < n; ++i) uvs->emplace_back(uv[2 * i], uv[2 * i + 1]);
    return true;
  }

  // The decoded image of texture `texture`, with the base colour factor multiplied in; cached per (image, factor).
  std::shared_ptr<const Image8> Texture(int texture, const Eigen::Vector3f& factor, std::string* key) {
    const int image = texture < int(m_.textures.size()) ? m_.textures[texture].source : -1;
    if (image < 0 || image >= int(m_.images.size())) {
      warnings_.push_back(who_ + ": texture " + std::to_string(texture) + " names no image; ignored");
      return nullptr;
    }
    const tinygltf::Image& im = m_.images[image];
    *key = (im.uri.empty() ? "image " + std::to_string(image) : im.uri);
    if (factor != Eigen::Vector3f::Ones())
      *key += " x (" + std::to_string(factor[0]) + "," + std::to_string(factor[1]) + "," + std::to_string(factor[2]) + ")";
    auto it = cache_.find(*key);
    if (it != cache_.end()) return it->second;
    if (im.image.empty() || im.component != 3 || im.bits != 8 ||
        im.image.size() != size_t(im.width) * im.height * 3) {
      warnings_.push_back(who_ + ": texture '" + *key + "' could not be loaded; part left untextured");
      return cache_[*key] = nullptr;
    }
    auto tex = std::make_shared<Image8>(im.width, im.height, 3);
    for (size_t k = 0; k < tex->data.size(); ++k)
      tex->data[k] = static_cast<uint8_t>(std::lround(std::clamp(im.image[k] * factor[k % 3], 0.0f, 255.0f)));
    return cache_[*key] = tex;
  }

  const tinygltf::Model& m_;
  const std::string who_;
  std::vector<std::string>& warnings_;
  std::vector<MeshPart> parts_;
  std::map<std::string, std::shared_ptr<const Image8>> cache_;
};

// tinygltf parses the JSON with its own copy of nlohmann, which keeps the last of duplicate keys:
// the JSON goes through gtforge's strict parser first (duplicate keys, number overflow). A .glb's
// JSON is its first chunk (12-byte header, then chunk length, type "JSON", data). Syntax errors and
// other structure are left to tinygltf's own messages.
void CheckGltfJson(const std::filesystem::path& path, bool binary) {
  const std::string bytes = ReadFileBytes(path);
  std::string_view json_text = bytes;
  if (binary) {
    if (bytes.size() < 20 || bytes.compare(0, 4, "glTF") != 0 || bytes.compare(16, 4, "JSON") != 0) return;
    uint32_t len = 0;
    std::memcpy(&len, bytes.data() + 12, 4);
    if (len > bytes.size() - 20) return;
    json_text = std::string_view(bytes).substr(20, len);
  }
  try {
    ParseJsonStrict(json_text, path.string());
  } catch (const nlohmann::json::parse_error&) {
    // tinygltf reports syntax errors
  }
}

}  // namespace

std::vector<MeshPart> ReadGltfParts(const std::filesystem::path& path, std::vector<std::string>& warnings) {
  const std::string who = path.string();
  tinygltf::TinyGLTF loader;
  loader.SetImageLoader(&DecodeGltfImage, nullptr);
  tinygltf::Model model;
  std::string err, warn;
  std::string ext = path.extension().string();
  for (char& c : ext) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  CheckGltfJson(path, ext == ".glb");
  const bool ok = ext == ".glb" ? loader.LoadBinaryFromFile(&model, &err, &warn, who)
                                : loader.LoadASCIIFromFile(&model, &err, &warn, who);
  if (!ok) {
    while (!err.empty() && (err.back() == '\n' || err.back() == '\r')) err.pop_back();
    throw std::runtime_error(who + ": cannot read glTF: " + (err.empty() ? "unknown error" : err));
  }
  if (!warn.empty()) warnings.push_back(who + ": " + warn);
  return GltfReader(model, who, warnings).Read();
}

}  // namespace gtforge::mesh_io
