// gtforge bench codecs: the codecs formats/ writes by hand, each against the Debian library made
// for the job, measured in the same run (docs/architecture.md, "Own codecs, measured"):
// - 16-bit PNG (WritePng16) vs libspng and OpenCV's cv::imencode (libpng), same zlib level;
// - PLY (ReadPlyData, LoadMesh) vs assimp's importer on two 1M-vertex / 2M-face binary PLYs;
// - NPY (WriteNpy, ReadNpy) vs one fwrite / fread of the same bytes: Debian has no C++ library
//   for numpy's format, so the floor is the reference.
// Every gtforge file goes through WriteFileAtomic; the PNG references write their bytes the same way.
#include <spng.h>
#include <unistd.h>

#include <algorithm>
#include <assimp/Importer.hpp>
#include <assimp/scene.h>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <functional>
#include <memory>
#include <opencv2/core.hpp>
#include <opencv2/imgcodecs.hpp>
#include <stdexcept>
#include <string>
#include <vector>

#include "formats/atomic_file.h"
#include "formats/image_io.h"
#include "formats/mesh_io.h"
#include "formats/npy.h"
#include "formats/ply_reader.h"
#include "formats/ply_writer.h"
#include "libdata/mesh.h"
#include "tools/bench/bench_timing.h"
#include "tools/bench/benches.h"

namespace gtforge {
namespace fs = std::filesystem;

namespace {

// A rendered-like 640x480 depth map in 0.1 mm (BOP depth_scale 0.1): a table seen from 0.7 m
// above at 45 degrees with three spheres on it, 0 where the table ends (beyond 1.5 m).
Image16 TableDepth() {
  const int w = 640, h = 480;
  const double f = 572.4, cx = 319.5, cy = 239.5, height = 0.7, far = 1.5, s = std::sqrt(0.5);
  const Eigen::Vector3d up(0, -s, -s);  // world up in the camera frame
  auto ray = [&](double x, double y) { return Eigen::Vector3d((x - cx) / f, (y - cy) / f, 1); };
  auto table_t = [&](const Eigen::Vector3d& r) { return -height / up.dot(r); };
  struct Ball { Eigen::Vector3d c; double radius; };
  std::vector<Ball> balls;
  for (const Eigen::Vector3d& b : {Eigen::Vector3d(200, 300, .08), Eigen::Vector3d(420, 260, .06),
                                   Eigen::Vector3d(330, 380, .05)})  // pixel the ball stands on, radius
    balls.push_back({table_t(ray(b.x(), b.y())) * ray(b.x(), b.y()) + b.z() * up, b.z()});
  ImageF depth(w, h, 1, 0.f);
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x) {
      const Eigen::Vector3d r = ray(x, y), d = r.normalized();
      double t = table_t(r) * r.norm();  // distance along d
      for (const Ball& b : balls) {
        const double m = d.dot(b.c), disc = m * m - b.c.squaredNorm() + b.radius * b.radius;
        if (disc >= 0) t = std::min(t, m - std::sqrt(disc));
      }
      const double z = t * d.z();
      if (z <= far) depth.at(x, y) = static_cast<float>(z);
    }
  return QuantizeDepth(depth, 0.1);
}

// libspng: level 1; `gtforge_filters` = filter Up on every row and zlib's default strategy (what
// WritePng16 does), otherwise libspng's defaults (adaptive filter choice, its strategy).
std::string SpngEncode(const Image16& im, bool gtforge_filters) {
  std::unique_ptr<spng_ctx, void (*)(spng_ctx*)> ctx(spng_ctx_new(SPNG_CTX_ENCODER), spng_ctx_free);
  spng_set_option(ctx.get(), SPNG_ENCODE_TO_BUFFER, 1);
  spng_set_option(ctx.get(), SPNG_IMG_COMPRESSION_LEVEL, 1);
  if (gtforge_filters) {
    spng_set_option(ctx.get(), SPNG_FILTER_CHOICE, SPNG_FILTER_CHOICE_UP);
    spng_set_option(ctx.get(), SPNG_IMG_COMPRESSION_STRATEGY, 0);  // Z_DEFAULT_STRATEGY
  }
  spng_ihdr ihdr{static_cast<uint32_t>(im.width), static_cast<uint32_t>(im.height), 16,
                 SPNG_COLOR_TYPE_GRAYSCALE, 0, 0, 0};
  spng_set_ihdr(ctx.get(), &ihdr);
  int rc = spng_encode_image(ctx.get(), im.data.data(), im.data.size() * 2, SPNG_FMT_PNG, SPNG_ENCODE_FINALIZE);
  size_t len = 0;
  void* png = rc ? nullptr : spng_get_png_buffer(ctx.get(), &len, &rc);
  if (!png) throw std::runtime_error(std::string("libspng: ") + spng_strerror(rc));
  std::string out(static_cast<const char*>(png), len);
  std::free(png);
  return out;
}

std::string OpenCvEncode(const Image16& im) {
  const cv::Mat m(im.height, im.width, CV_16UC1, const_cast<uint16_t*>(im.data.data()));
  std::vector<uchar> buf;
  cv::imencode(".png", m, buf, {cv::IMWRITE_PNG_COMPRESSION, 1});
  return std::string(buf.begin(), buf.end());
}

bool DecodesTo(const std::string& png, const Image16& im) {
  const cv::Mat m = cv::imdecode(cv::Mat(1, static_cast<int>(png.size()), CV_8UC1, const_cast<char*>(png.data())),
                                 cv::IMREAD_UNCHANGED);
  return m.type() == CV_16UC1 && m.cols == im.width && m.rows == im.height && m.isContinuous() &&
         std::memcmp(m.data, im.data.data(), im.data.size() * 2) == 0;
}

// The concatenated IDAT payloads: the zlib stream, however it is cut into chunks.
std::string ZlibStream(const std::string& png) {
  std::string z;
  for (size_t at = 8, n = 0; at + 12 <= png.size(); at += 12 + n) {
    n = 0;
    for (int i = 0; i < 4; ++i) n = n << 8 | static_cast<uint8_t>(png[at + i]);
    if (png.compare(at + 4, 4, "IDAT") == 0) z += png.substr(at + 8, n);
  }
  return z;
}

bool BenchPng(const fs::path& dir, int repeats) {
  const Image16 depth = TableDepth();
  const fs::path path = dir / "depth.png";
  WritePng16(path, depth, 1);
  const std::string ours = ReadFileBytes(path);
  std::printf("16-bit PNG, 640x480 table depth (0.1 mm, %.0f%% zeros), zlib level 1, file written atomically\n",
              100.0 * std::count(depth.data.begin(), depth.data.end(), 0) / depth.data.size());
  struct Coder { const char* name; std::function<std::string()> encode; };
  const std::vector<Coder> refs{{"libspng, filter Up, default strategy", [&] { return SpngEncode(depth, true); }},
                                {"libspng, its defaults (adaptive)", [&] { return SpngEncode(depth, false); }},
                                {"OpenCV cv::imencode (libpng)", [&] { return OpenCvEncode(depth); }}};
  // gtforge, refs, the file alone: interleaved; each sample the mean of 10 calls, so that a busy
  // machine's 4 ms scheduler slices do not quantise the figures.
  std::vector<std::vector<double>> t(refs.size() + 2);
  auto ten = [](const std::function<void()>& fn) { return SecondsOf([&] { for (int j = 0; j < 10; ++j) fn(); }) / 10; };
  for (int i = 0; i <= repeats; ++i) {  // i = 0 warms up
    std::vector<double> s{ten([&] { WritePng16(path, depth, 1); })};
    for (const Coder& ref : refs) s.push_back(ten([&] { WriteFileAtomic(path, ref.encode()); }));
    s.push_back(ten([&] { WriteFileAtomic(path, ours); }));
    for (size_t k = 0; i > 0 && k < s.size(); ++k) t[k].push_back(s[k]);
  }
  bool identical = DecodesTo(ours, depth);
  std::printf("  %-36s %8.2f ms  %8zu bytes  decodes identical: %s\n", "gtforge WritePng16 (Up, one IDAT)",
              Median(t[0]) * 1e3, ours.size(), identical ? "yes" : "NO");
  for (size_t k = 0; k < refs.size(); ++k) {
    const std::string png = refs[k].encode();
    const bool same = DecodesTo(png, depth);
    identical = identical && same;
    std::printf("  %-36s %8.2f ms  %8zu bytes  decodes identical: %s  gtforge %.2fx faster;"
                " bytes = gtforge's: %s, zlib stream = gtforge's: %s\n", refs[k].name, Median(t[k + 1]) * 1e3,
                png.size(), same ? "yes" : "NO", Median(t[k + 1]) / Median(t[0]), png == ours ? "yes" : "no",
                ZlibStream(png) == ZlibStream(ours) ? "yes" : "no");
  }
  std::printf("  %-36s %8.2f ms (in every figure above)\n", "writing the file alone", Median(t.back()) * 1e3);
  std::printf("  identical: %s\n", identical ? "yes" : "NO");
  return identical;
}

// The demo models' layout (samples/models/*.ply): x y z float, red green blue uchar; written by
// hand because WritePly always adds normals.
void WriteXyzRgbPly(const fs::path& path, const TriangleMesh& mesh) {
  std::string out = "ply\nformat binary_little_endian 1.0\nelement vertex " + std::to_string(mesh.vertices.size()) +
                    "\nproperty float x\nproperty float y\nproperty float z\nproperty uchar red\n"
                    "property uchar green\nproperty uchar blue\nelement face " + std::to_string(mesh.faces.size()) +
                    "\nproperty list uchar int vertex_indices\nend_header\n";
  for (size_t i = 0; i < mesh.vertices.size(); ++i) {
    out.append(reinterpret_cast<const char*>(mesh.vertices[i].data()), 12);
    for (float c : mesh.vertex_colors[i]) out += static_cast<char>(std::lround(c * 255));
  }
  for (const Eigen::Vector3i& f : mesh.faces) out.append(1, '\3').append(reinterpret_cast<const char*>(f.data()), 12);
  WriteFileAtomic(path, out);
}

bool BenchPlyFile(const fs::path& path, const char* layout, const TriangleMesh& mesh, int repeats) {
  std::printf("PLY, binary little endian, %zu vertices (%s), %zu faces, %.0f MB\n", mesh.vertices.size(), layout,
              mesh.faces.size(), fs::file_size(path) / 1e6);
  PlyData data;
  TriangleMesh loaded;
  Assimp::Importer importer;
  const aiScene* scene = nullptr;
  std::vector<double> t_data, t_mesh, t_assimp;  // interleaved, so drift hits all three alike
  for (int i = 0; i <= repeats; ++i) {
    const double a = SecondsOf([&] { data = ReadPlyData(path); });
    const double b = SecondsOf([&] { loaded = LoadMesh(path); });
    const double c = SecondsOf([&] { scene = importer.ReadFile(path.string(), 0); });
    if (i > 0) t_data.push_back(a), t_mesh.push_back(b), t_assimp.push_back(c);  // i = 0 warms up
  }
  const double assimp = Median(t_assimp);
  std::printf("  %-36s %8.1f ms\n", "gtforge ReadPlyData (parse)", Median(t_data) * 1e3);
  std::printf("  %-36s %8.1f ms\n", "gtforge LoadMesh (to TriangleMesh)", Median(t_mesh) * 1e3);
  std::printf("  %-36s %8.1f ms  gtforge parse %.2fx, LoadMesh %.2fx faster\n", "assimp ReadFile (no post-process)",
              assimp * 1e3, assimp / Median(t_data), assimp / Median(t_mesh));
  const bool ours_ok = loaded.vertices == mesh.vertices && loaded.faces == mesh.faces;
  size_t wrong = 0, nan = 0, n = 0;
  if (scene && scene->mNumMeshes == 1) {
    const aiMesh* m = scene->mMeshes[0];
    n = m->mNumVertices;
    for (size_t i = 0; i < n; ++i) {
      const aiVector3D& v = m->mVertices[i];
      nan += std::isnan(v.x) || std::isnan(v.y) || std::isnan(v.z);
      wrong += i >= mesh.vertices.size() || Eigen::Vector3f(v.x, v.y, v.z) != mesh.vertices[i];
    }
  }
  std::printf("  gtforge vertices and faces as written: %s; assimp: %zu vertices, %zu differ from the file, %zu NaN\n",
              ours_ok ? "yes" : "NO", n, wrong, nan);
  return ours_ok;
}

bool BenchPly(const fs::path& dir, int rings, int repeats) {
  auto coloured = [](TriangleMesh m) {
    for (const auto& v : m.vertices) m.vertex_colors.push_back(((v / 0.2f).array() + 0.5f).matrix());
    return m;
  };
  const TriangleMesh sphere = coloured(MakeUvSphere(0.1f, rings, 2 * rings));
  const TriangleMesh torus = coloured(MakeTorus(0.06f, 0.02f, 2 * rings, rings));  // as samples/models/torus.ply
  WritePly(dir / "sphere.ply", sphere, 1.0);
  WriteXyzRgbPly(dir / "torus.ply", torus);
  const bool bop = BenchPlyFile(dir / "sphere.ply", "sphere, WritePly: x y z nx ny nz red green blue", sphere, repeats);
  return BenchPlyFile(dir / "torus.ply", "torus, the demo models' x y z red green blue", torus, repeats) && bop;
}

bool BenchNpy(const fs::path& dir, int repeats) {
  const std::vector<size_t> shape{480, 640, 128};
  std::string cells(480 * 640 * 128, '\0');
  for (size_t i = 0; i < cells.size(); ++i) cells[i] = static_cast<char>((i / 128 + i % 128) % 7 == 0);
  const fs::path path = dir / "volume.npy", floor_path = dir / "floor.npy";
  const std::string file = EncodeNpy(NpyDtype::kU1, shape, cells.data(), cells.size());
  std::printf("NPY, (480, 640, 128) |u1, %.1f MB (page cache warm); Debian has no C++ library for .npy\n",
              file.size() / 1e6);
  auto fwrite_floor = [&] {
    std::FILE* f = std::fopen(floor_path.c_str(), "wb");
    if (!f || std::fwrite(file.data(), 1, file.size(), f) != file.size() || std::fclose(f) != 0)
      throw std::runtime_error("fwrite floor failed");
  };
  std::string back;
  auto fread_floor = [&] {
    std::FILE* f = std::fopen(floor_path.c_str(), "rb");
    back.assign(file.size(), '\0');
    if (!f || std::fread(back.data(), 1, back.size(), f) != back.size() || std::fclose(f) != 0)
      throw std::runtime_error("fread floor failed");
  };
  NpyArray read;
  const auto [t_write, t_fwrite] = MedianSecondsInterleaved(
      repeats, [&] { WriteNpy(path, NpyDtype::kU1, shape, cells.data(), cells.size()); }, fwrite_floor);
  const auto [t_read, t_fread] = MedianSecondsInterleaved(repeats, [&] { read = ReadNpy(path); }, fread_floor);
  std::printf("  %-36s %8.1f ms   one fwrite of the file's bytes %8.1f ms   floor / gtforge %.2f\n",
              "gtforge WriteNpy", t_write * 1e3, t_fwrite * 1e3, t_fwrite / t_write);
  std::printf("  %-36s %8.1f ms   one fread of the file's bytes  %8.1f ms   floor / gtforge %.2f\n",
              "gtforge ReadNpy", t_read * 1e3, t_fread * 1e3, t_fread / t_read);
  const bool same = read.data == cells && read.shape == shape && ReadFileBytes(path) == file && back == file;
  std::printf("  round trip identical: %s\n", same ? "yes" : "NO");
  return same;
}

int BenchCodecs(int repeats, int rings) {
  const fs::path dir = fs::temp_directory_path() / ("gtforge_bench_codecs_" + std::to_string(::getpid()));
  fs::create_directories(dir);
  std::printf("medians of %d repeats; ratios are reference time / gtforge time (> 1: gtforge faster)\n", repeats);
  bool ok = false;
  try {
    ok = BenchPng(dir, repeats);
    ok = BenchPly(dir, rings, repeats) && ok;
    ok = BenchNpy(dir, repeats) && ok;
  } catch (...) {
    fs::remove_all(dir);
    throw;
  }
  fs::remove_all(dir);
  return ok ? 0 : 1;
}

}  // namespace

void AddCodecsBench(CLI::App& bench, int& exit_code) {
  auto* cmd = bench.add_subcommand(
      "codecs", "gtforge's own 16-bit PNG encoder, PLY reader and NPY codec vs libspng / OpenCV, assimp, fwrite/fread");
  struct Args {
    int repeats = 5, rings = 708;
  };
  auto args = std::make_shared<Args>();
  cmd->add_option("--repeats", args->repeats, "timed repetitions (the median is reported)")->check(CLI::PositiveNumber);
  cmd->add_option("--rings", args->rings, "PLY meshes: 2 * rings^2 vertices each (708 gives 1.0M)")
      ->check(CLI::Range(3, 100000));
  cmd->callback([args, &exit_code] { exit_code = BenchCodecs(args->repeats, args->rings); });
}

}  // namespace gtforge
