// gtforge bench scannet: a ScanNet-sized synthetic scan (binary _vh_clean_2.ply with colours,
// segs, aggregation, meta with axisAlignment, and a .sens of 1296x968 JPEG / 640x480 zlib depth
// frames) built in a temporary folder; `scannet export` and `scannet images` timed end to end
// (in process, as the CLI runs them) next to the I/O floor measured in the same run: reading the
// same bytes sequentially, plus zlib decode alone for depth.
#include <fcntl.h>
#include <unistd.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <functional>
#include <limits>
#include <memory>
#include <nlohmann/json.hpp>
#include <stdexcept>
#include <string>
#include <vector>

#include "formats/atomic_file.h"
#include "formats/image_io.h"
#include "formats/json_reader.h"
#include "formats/scannet_io.h"
#include "formats/scannet_scan_writer.h"
#include "formats/sens_io.h"
#include "libdata/parallel.h"
#include "libdata/random.h"
#include "tools/bench/bench_timing.h"
#include "tools/bench/benches.h"
#include "tools/pipelines/scannet_export.h"
#include "tools/pipelines/scannet_images.h"
#include "tools/pipelines/scannet_labels.h"
#include "tools/pipelines/validate.h"

namespace gtforge {
namespace fs = std::filesystem;

namespace {

constexpr const char* kScene = "scene0000_00";

struct FrameSpan {
  uint64_t offset = 0, color = 0, depth = 0;  // frame start in the .sens; payload sizes
};

struct BenchScan {
  fs::path folder;
  std::vector<fs::path> export_inputs;  // the four files `scannet export` reads
  std::vector<FrameSpan> frames;
  std::vector<std::string> jpegs, depths;  // the distinct payloads, frame i uses [i % size]
  SensHeader header;
  size_t invalid = 0;
};

// A room of `vertices` points in segments of 200; 30 annotated objects of ScanNet raw categories.
void WriteMeshFiles(const fs::path& dir, int vertices, BenchScan& scan) {
  Random rng(20240613);
  const int seg_size = 200, segments = (vertices + seg_size - 1) / seg_size;
  std::vector<std::array<float, 3>> seg_centre(segments);
  for (auto& c : seg_centre) c = {float(rng.Uniform(0, 8)), float(rng.Uniform(0, 6)), float(rng.Uniform(0, 2.5))};
  ScannetMesh mesh;
  std::vector<int64_t> seg_indices;
  for (int i = 0; i < vertices; ++i) {
    const int s = i / seg_size;
    Eigen::Vector3f p;
    for (int k = 0; k < 3; ++k) p[k] = seg_centre[s][k] + float(rng.Uniform(-0.2, 0.2));
    std::array<uint8_t, 4> c{};
    for (int k = 0; k < 3; ++k) c[k] = static_cast<uint8_t>(rng.Below(256));
    c[3] = 255;
    mesh.vertices.push_back(p);
    mesh.colors.push_back(c);
    seg_indices.push_back(s);
  }
  for (int i = 0; i + 2 < vertices; i += 3) mesh.faces.emplace_back(i, i + 1, i + 2);
  const fs::path ply = ScannetPlyPath(dir, kScene), segs = ScannetSegsPath(dir, kScene);
  const fs::path agg = ScannetAggregationPath(dir, kScene), meta = ScannetMetaPath(dir, kScene);
  WriteScannetMeshPly(ply, mesh);
  WriteScannetSegs(segs, kScene, seg_indices);
  const char* labels[] = {"chair", "table", "door", "cabinet", "bed", "sofa", "window", "bookshelf", "picture",
                          "desk", "curtain", "sink", "toilet", "wall", "floor", "lamp"};
  std::vector<ScannetObjectRecord> objects;
  const int count = 30, per_object = std::max(1, segments / (2 * count));
  for (int o = 0; o < count; ++o) {
    ScannetObjectRecord r{o, labels[o % 16], {}};
    for (int k = 0; k < per_object; ++k) r.segments.push_back((o * per_object + k) % segments);
    objects.push_back(r);
  }
  WriteScannetAggregation(agg, kScene, objects);
  const std::array<double, 16> axis_alignment = {0.945519, 0.325568, 0, -5.38439, -0.325568, 0.945519, 0, -2.87178,
                                                 0, 0, 1, -0.06435, 0, 0, 0, 1};
  WriteScannetMeta(meta, axis_alignment, PinholeCamera::FromK((Eigen::Matrix3d() << 1170.19, 0, 647.75, 0, 1170.19, 483.75, 0, 0, 1).finished(), 1296, 968),
                   0, "Office");
  scan.export_inputs = {ply, segs, agg, meta};
}

// `distinct` JPEGs of 1296x968 (smooth shading, blocks, sensor-like noise) and 640x480 depths,
// encoded once and reused for every frame; poses on a circle looking inwards, every 100th (from 50)
// invalid.
void WriteSens(const fs::path& dir, int frames, int distinct, BenchScan& scan) {
  SensHeader& h = scan.header;
  h.sensor_name = "StructureSensor";
  h.intrinsic_color = {1169.621094f, 0, 646.295044f, 0, 0, 1167.105103f, 489.927032f, 0, 0, 0, 1, 0, 0, 0, 0, 1};
  h.intrinsic_depth = {577.590698f, 0, 318.905426f, 0, 0, 578.729797f, 242.683609f, 0, 0, 0, 1, 0, 0, 0, 0, 1};
  h.color_width = 1296;
  h.color_height = 968;
  h.depth_width = 640;
  h.depth_height = 480;
  Random rng(99);
  for (int v = 0; v < distinct; ++v) {
    Image8 img(1296, 968, 3);
    for (int y = 0; y < 968; ++y)
      for (int x = 0; x < 1296; ++x)
        for (int c = 0; c < 3; ++c) {
          const double shade = 120 + 80 * std::sin(0.004 * (x + 37 * v) + c) * std::cos(0.006 * y - v);
          const int block = ((x / 90 + y / 70 + v) % 5) * 12;
          img.at(x, y, c) = static_cast<uint8_t>(std::clamp(shade + block + rng.Uniform(-6, 6), 0.0, 255.0));
        }
    const fs::path tmp = dir / ("colour" + std::to_string(v) + ".jpg");
    WriteJpeg(tmp, img, 90);
    scan.jpegs.push_back(ReadFileBytes(tmp));
    fs::remove(tmp);
    Image16 d(640, 480, 1);
    for (int y = 0; y < 480; ++y)
      for (int x = 0; x < 640; ++x) {
        const double z = 1500 + 2 * x + 1.5 * y + 200 * std::sin(0.02 * x + v) + rng.Uniform(-3, 3);
        d.at(x, y) = (x + y * 3 + v * 7) % 97 == 0 ? 0 : static_cast<uint16_t>(z);
      }
    scan.depths.push_back(EncodeSensDepth(d));
  }
  const fs::path path = dir / (std::string(kScene) + ".sens");
  SensWriter w(path, h);
  uint64_t offset = 4 + 8 + h.sensor_name.size() + 4 * 64 + 2 * 4 + 4 * 4 + 4 + 8;
  for (int i = 0; i < frames; ++i) {
    SensFrame f;
    const double a = 2 * M_PI * i / frames;
    // Looking at the room's centre (z forward), image y down = world -z: a rotation (det +1).
    f.camera_to_world = {float(-std::sin(a)), 0, float(-std::cos(a)), float(4 + 2 * std::cos(a)),
                         float(std::cos(a)),  0, float(-std::sin(a)), float(3 + 2 * std::sin(a)),
                         0, -1, 0, 1.5f, 0, 0, 0, 1};
    if (i % 100 == 50) {
      f.camera_to_world[0] = -std::numeric_limits<float>::infinity();
      ++scan.invalid;
    }
    f.timestamp_color = f.timestamp_depth = 33333ull * i;
    f.color_bytes = scan.jpegs[i % distinct];
    f.depth_bytes = scan.depths[i % distinct];
    w.AddEncodedFrame(f);
    scan.frames.push_back({offset, f.color_bytes.size(), f.depth_bytes.size()});
    offset += 16 * 4 + 4 * 8 + f.color_bytes.size() + f.depth_bytes.size();
  }
  w.Close();
  h.num_frames = static_cast<uint64_t>(frames);
}

// Median seconds of `repeats` runs of fn writing into `out`, which is removed before each run
// (untimed), after one untimed warm-up run.
double MedianFreshSeconds(int repeats, const fs::path& out, const std::function<void()>& fn) {
  std::vector<double> t;
  for (int r = 0; r <= repeats; ++r) {
    fs::remove_all(out);
    const double s = SecondsOf(fn);
    if (r > 0) t.push_back(s);
  }
  return Median(t);
}


// Reads byte ranges of a file in order with pread, as one sequential pass would; returns the count.
uint64_t ReadRanges(const fs::path& path, const std::vector<std::pair<uint64_t, uint64_t>>& ranges) {
  const int fd = ::open(path.c_str(), O_RDONLY | O_CLOEXEC);
  if (fd < 0) throw std::runtime_error(path.string() + ": cannot open");
  std::vector<char> buf(1 << 20);
  uint64_t total = 0;
  for (const auto& [offset, bytes] : ranges)
    for (uint64_t done = 0; done < bytes;) {
      const size_t want = static_cast<size_t>(std::min<uint64_t>(buf.size(), bytes - done));
      const ssize_t n = ::pread(fd, buf.data(), want, static_cast<off_t>(offset + done));
      if (n <= 0) {
        ::close(fd);
        throw std::runtime_error(path.string() + ": read failed");
      }
      done += static_cast<uint64_t>(n);
      total += static_cast<uint64_t>(n);
    }
  ::close(fd);
  return total;
}

// The copy floor: each chosen frame's bytes read as in ReadRanges, its colour bytes written to
// dir/{i:05d}.jpg with plain open/write/close (no temporary name, no rename).
void CopyColourFloor(const fs::path& sens, const std::vector<FrameSpan>& frames, const std::vector<int>& chosen,
                     bool depth, const fs::path& dir) {
  fs::create_directories(dir);
  const int fd = ::open(sens.c_str(), O_RDONLY | O_CLOEXEC);
  if (fd < 0) throw std::runtime_error(sens.string() + ": cannot open");
  std::string buf;
  for (size_t i = 0; i < chosen.size(); ++i) {
    const FrameSpan& f = frames[chosen[i]];
    buf.resize(96 + f.color + (depth ? f.depth : 0));
    if (::pread(fd, buf.data(), buf.size(), static_cast<off_t>(f.offset)) != static_cast<ssize_t>(buf.size())) {
      ::close(fd);
      throw std::runtime_error(sens.string() + ": read failed");
    }
    char name[32];
    std::snprintf(name, sizeof(name), "%05zu.jpg", i);
    const int out = ::open((dir / name).c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0644);
    const bool ok = out >= 0 && ::write(out, buf.data() + 96, f.color) == static_cast<ssize_t>(f.color);
    if (out >= 0) ::close(out);
    if (!ok) {
      ::close(fd);
      throw std::runtime_error((dir / name).string() + ": write failed");
    }
  }
  ::close(fd);
}

std::vector<int> ExportedFrames(const fs::path& scene_dir) {
  const nlohmann::json j = ParseJsonFile(scene_dir / "index.json");
  std::vector<int> v;
  for (const auto& im : j["images"]) v.push_back(im["sens_frame"].get<int>());
  return v;
}

// `gtforge validate` of `folder` (every check, JPEGs fully decoded), against the pass that wrote it;
// false when it found a problem (the bench's own data is then wrong).
bool PrintValidate(const std::string& what, const fs::path& folder, int threads, int repeats, double wrote_s,
                   const char* writer) {
  ValidateOptions v;
  v.dataset = folder;
  v.threads = threads;
  long long errors = 0;
  const double s = MedianSeconds(repeats, [&] { errors = RunValidate(v).sink.errors(); });
  std::printf("%-37s %7.3f s/scan | ratio validate / %s %.2f%s\n", what.c_str(), s, writer, s / wrote_s,
              errors ? " (it found problems: a bug)" : "");
  return errors == 0;
}

int BenchScannet(int vertices, int frames, int images, int threads, int repeats, const std::string& keep_scan) {
  const fs::path tmp = fs::temp_directory_path() / ("gtforge_bench_scannet_" + std::to_string(::getpid()));
  struct Cleanup {
    fs::path p;
    ~Cleanup() {
      std::error_code ec;
      fs::remove_all(p, ec);
    }
  } cleanup{tmp};
  BenchScan scan;
  scan.folder = (keep_scan.empty() ? tmp / "scans" : fs::path(keep_scan)) / kScene;
  if (fs::exists(scan.folder)) throw std::runtime_error(scan.folder.string() + " exists; --keep-scan needs a new folder");
  const double setup = SecondsOf([&] {
    WriteMeshFiles(scan.folder, vertices, scan);
    WriteSens(scan.folder, frames, 8, scan);
  });
  const fs::path sens = scan.folder / (std::string(kScene) + ".sens");
  uint64_t mesh_bytes = 0;
  for (const fs::path& p : scan.export_inputs) mesh_bytes += fs::file_size(p);
  double jpeg_kb = 0, depth_kb = 0;
  for (const std::string& j : scan.jpegs) jpeg_kb += j.size() / 1e3 / scan.jpegs.size();
  for (const std::string& d : scan.depths) depth_kb += d.size() / 1e3 / scan.depths.size();
  std::printf("synthetic scan %s (set up in %.1f s): %d vertices, %.1f MB of mesh/segs/aggregation/meta;\n"
              "  .sens %d frames (%zu invalid poses), 1296x968 JPEG ~%.0f KB, 640x480 zlib depth ~%.0f KB, %.0f MB\n"
              "%d thread(s), median of %d; floors measured in this run, 1 thread: read = the same bytes read in file order,\n"
              "  copy = read + the JPEG bytes written to files with plain write(2); ratio = gtforge / floor (+ decode)\n",
              kScene, setup, vertices, mesh_bytes / 1e6, frames, scan.invalid, jpeg_kb, depth_kb,
              fs::file_size(sens) / 1e6, threads, repeats);
  const fs::path out = tmp / "out";
  bool validated = true;  // every output passed gtforge validate

  // The floor for export: the scan's four files read sequentially.
  const double mesh_floor = MedianSeconds(repeats, [&] {
    for (const fs::path& p : scan.export_inputs) ReadRanges(p, {{0, fs::file_size(p)}});
  });
  for (const char* layout : {"votenet", "mmdet3d"}) {
    ScannetExportOptions o;
    o.scans = {{kScene, scan.folder}};
    o.output = out;
    o.layout = std::string(layout) == "votenet" ? ScannetExportLayout::kVotenet : ScannetExportLayout::kMmdet3d;
    o.labels_tsv = DefaultScannetLabelsTsv();
    o.threads = threads;
    const double s = MedianFreshSeconds(repeats, out, [&] { RunScannetExport(o); });
    std::printf("scannet export --layout %-7s %8.3f s/scan | floor: read the 4 input files %8.4f s | ratio %6.1f\n",
                layout, s, mesh_floor, s / mesh_floor);
    validated &= PrintValidate("validate of that export", out, threads, repeats, s, "export");
  }

  bool identical = true;
  const size_t valid = static_cast<size_t>(frames) - scan.invalid;
  for (const int n : {images, 0}) {
    for (const bool depth : {false, true}) {
      ScannetImagesOptions o;
      o.scans = {{kScene, scan.folder}};
      o.output = out;
      o.rule.frames = static_cast<size_t>(n);
      o.depth = depth;
      o.threads = threads;
      const double s = MedianFreshSeconds(repeats, out, [&] { RunScannetImages(o); });
      // The same frames' bytes, read in .sens order (header, fixed fields, colour[, depth]).
      const std::vector<int> chosen = ExportedFrames(out / kScene);
      identical &= chosen.size() == (n == 0 ? valid : std::min<size_t>(n, valid));
      identical &= ReadFileBytes(out / kScene / "00000.jpg") == scan.jpegs[chosen.at(0) % scan.jpegs.size()];
      std::vector<std::pair<uint64_t, uint64_t>> ranges = {{0, scan.frames[0].offset}};
      for (int f : chosen) {
        const FrameSpan& fs_ = scan.frames[f];
        ranges.push_back({fs_.offset, 96 + fs_.color + (depth ? fs_.depth : 0)});
      }
      const double read_floor = MedianSeconds(repeats, [&] { ReadRanges(sens, ranges); });
      const double copy_floor = MedianFreshSeconds(
          repeats, tmp / "copy", [&] { CopyColourFloor(sens, scan.frames, chosen, depth, tmp / "copy"); });
      fs::remove_all(tmp / "copy");
      double decode = 0;
      if (depth)
        decode = MedianSeconds(repeats, [&] {
          ParallelFor(static_cast<int>(chosen.size()), threads, [&](int i) {
            DecodeSensDepth(scan.header, scan.depths[chosen[i] % scan.depths.size()], "bench");
          });
        });
      char what[64], floor_text[128];
      std::snprintf(what, sizeof(what), "scannet images --frames %d%s", n, depth ? " --depth" : "");
      if (depth)
        std::snprintf(floor_text, sizeof(floor_text), "read %.4f s, copy %.4f s, + zlib decode alone %.4f s",
                      read_floor, copy_floor, decode);
      else
        std::snprintf(floor_text, sizeof(floor_text), "read %.4f s, copy %.4f s", read_floor, copy_floor);
      std::printf("%-37s %7.3f s/scan (%4zu images, %5.2f ms each) | floor: %s | ratio %.1f to read, %.1f to copy\n",
                  what, s, chosen.size(), s / chosen.size() * 1e3, floor_text, s / (read_floor + decode),
                  s / (copy_floor + decode));
      if (depth && n == images)
        validated &= PrintValidate("validate of those posed images", out, threads, repeats, s, "images");
    }
  }
  std::printf("exported image counts and JPEG bytes as stored: %s\n", identical ? "yes" : "NO");
  return identical && validated ? 0 : 1;
}

}  // namespace

void AddScannetBench(CLI::App& bench, int& exit_code) {
  auto* cmd = bench.add_subcommand(
      "scannet", "scannet export and scannet images on a ScanNet-sized synthetic scan vs the I/O floor");
  cmd->footer(
      "Builds the scan in a temporary folder (removed afterwards; the .sens alone is ~0.5 GB at the defaults)\n"
      "or, with --keep-scan DIR, in DIR/scene0000_00 (a ScanNet scan folder every `gtforge scannet` command reads).\n"
      "The export and images pipelines (what the commands run) are called in this process, each into a fresh\n"
      "output folder.\n"
      "Example:\n  gtforge bench scannet --repeats 3\n  gtforge bench scannet --frames 100 --repeats 1 --keep-scan out/bench_scans");
  struct Args {
    int vertices = 150000, frames = 1000, images = 300, threads = DefaultThreadCount(), repeats = 3;
    std::string keep_scan;
  };
  auto a = std::make_shared<Args>();
  cmd->add_option("--vertices", a->vertices, "mesh vertices (default 150000)")->check(CLI::Range(1000, 100000000));
  cmd->add_option("--frames", a->frames, ".sens frames (default 1000)")->check(CLI::Range(2, 1000000));
  cmd->add_option("--images", a->images, "frames of the seeded posed-image subset (default 300)")->check(CLI::PositiveNumber);
  cmd->add_option("-j,--threads", a->threads, "threads for every command")->check(CLI::PositiveNumber);
  cmd->add_option("--repeats", a->repeats, "timed repetitions (the median is reported)")->check(CLI::PositiveNumber);
  cmd->add_option("--keep-scan", a->keep_scan,
                  "write the synthetic scan to DIR/scene0000_00 and keep it (default: a temporary folder)");
  cmd->callback([a, &exit_code] {
    exit_code = BenchScannet(a->vertices, a->frames, a->images, a->threads, a->repeats, a->keep_scan);
  });
}

}  // namespace gtforge
