#include "formats/ply_writer.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>
#include <stdexcept>
#include <string>

#include "formats/atomic_file.h"

namespace gtforge {
namespace {

template <typename T>
void Put(std::string& out, T v) {  // little-endian hosts only (checked below)
  char b[sizeof(T)];
  std::memcpy(b, &v, sizeof(T));
  out.append(b, sizeof(T));
}

void PutText(std::string& out, float v) {
  char b[32];
  std::snprintf(b, sizeof(b), "%.9g", static_cast<double>(v));
  out += b;
}

bool LittleEndian() {
  const uint16_t one = 1;
  unsigned char c;
  std::memcpy(&c, &one, 1);
  return c == 1;
}

std::string EncodePng(const Image8& rgb, const std::filesystem::path& where) {
  cv::Mat m(rgb.height, rgb.width, CV_8UC3, const_cast<uint8_t*>(rgb.data.data()));
  cv::Mat bgr;
  cv::cvtColor(m, bgr, cv::COLOR_RGB2BGR);
  std::vector<uint8_t> buf;
  if (!cv::imencode(".png", bgr, buf)) throw std::runtime_error(where.string() + ": PNG encoding failed");
  return std::string(buf.begin(), buf.end());
}

}  // namespace

std::vector<Eigen::Vector3f> VertexNormals(const TriangleMesh& mesh) {
  std::vector<Eigen::Vector3d> acc(mesh.vertices.size(), Eigen::Vector3d::Zero());
  for (const auto& f : mesh.faces) {
    const Eigen::Vector3d a = mesh.vertices[f[0]].cast<double>(), b = mesh.vertices[f[1]].cast<double>(),
                          c = mesh.vertices[f[2]].cast<double>();
    const Eigen::Vector3d n = (b - a).cross(c - a);  // length = twice the area
    for (int k = 0; k < 3; ++k) acc[f[k]] += n;
  }
  std::vector<Eigen::Vector3f> out(acc.size(), Eigen::Vector3f::Zero());
  for (size_t i = 0; i < acc.size(); ++i) {
    const double len = acc[i].norm();
    if (len > 0) out[i] = (acc[i] / len).cast<float>();
  }
  return out;
}

void WritePly(const std::filesystem::path& path, const TriangleMesh& mesh, double scale, bool binary) {
  const std::string who = path.string();
  try {
    mesh.Check();
  } catch (const std::invalid_argument& e) {
    throw std::runtime_error(who + ": cannot write mesh: " + e.what());
  }
  if (!(std::isfinite(scale) && scale > 0)) throw std::runtime_error(who + ": scale must be positive");
  if (binary && !LittleEndian()) throw std::runtime_error(who + ": binary PLY needs a little-endian host");

  const bool colors = !mesh.vertex_colors.empty();
  const bool textured = !mesh.uvs.empty() && !mesh.texture.empty();
  std::string header = std::string("ply\nformat ") + (binary ? "binary_little_endian" : "ascii") + " 1.0\n";
  if (textured) {
    const std::filesystem::path tex = path.parent_path() / (path.stem().string() + ".png");
    WriteFileAtomic(tex, EncodePng(mesh.texture, tex));  // before the PLY that names it
    header += "comment TextureFile " + tex.filename().string() + "\n";
  }
  header += "element vertex " + std::to_string(mesh.vertices.size()) +
            "\nproperty float x\nproperty float y\nproperty float z\n"
            "property float nx\nproperty float ny\nproperty float nz\n";
  if (colors) header += "property uchar red\nproperty uchar green\nproperty uchar blue\n";
  if (textured) header += "property float texture_u\nproperty float texture_v\n";
  header += "element face " + std::to_string(mesh.faces.size()) +
            "\nproperty list uchar int vertex_indices\nend_header\n";

  const std::vector<Eigen::Vector3f> normals = VertexNormals(mesh);
  std::string out = header;
  out.reserve(header.size() + mesh.vertices.size() * 40 + mesh.faces.size() * 16);
  for (size_t i = 0; i < mesh.vertices.size(); ++i) {
    float f[8];
    int nf = 0;
    for (int k = 0; k < 3; ++k) f[nf++] = static_cast<float>(mesh.vertices[i][k] * scale);
    for (int k = 0; k < 3; ++k) f[nf++] = normals[i][k];
    uint8_t rgb[3] = {0, 0, 0};
    if (colors)
      for (int k = 0; k < 3; ++k)
        rgb[k] = static_cast<uint8_t>(std::lround(std::clamp(mesh.vertex_colors[i][k], 0.0f, 1.0f) * 255.0f));
    float uv[2] = {0, 0};
    if (textured) {
      uv[0] = mesh.uvs[i].x();
      uv[1] = 1.0f - mesh.uvs[i].y();
    }
    if (binary) {
      for (int k = 0; k < nf; ++k) Put(out, f[k]);
      if (colors) out.append(reinterpret_cast<const char*>(rgb), 3);
      if (textured) Put(out, uv[0]), Put(out, uv[1]);
    } else {
      for (int k = 0; k < nf; ++k) {
        if (k) out += ' ';
        PutText(out, f[k]);
      }
      if (colors)
        for (int k = 0; k < 3; ++k) out += ' ' + std::to_string(int(rgb[k]));
      if (textured)
        for (float v : uv) out += ' ', PutText(out, v);
      out += '\n';
    }
  }
  for (const auto& face : mesh.faces) {
    if (binary) {
      Put(out, uint8_t{3});
      for (int k = 0; k < 3; ++k) Put(out, int32_t{face[k]});
    } else {
      out += "3 " + std::to_string(face[0]) + ' ' + std::to_string(face[1]) + ' ' + std::to_string(face[2]) + '\n';
    }
  }
  WriteFileAtomic(path, out);
}

}  // namespace gtforge
