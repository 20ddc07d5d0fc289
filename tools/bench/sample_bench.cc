// gtforge bench sample: ImVoxelNet samples/s on a ScanNet-sized synthetic scene (1296x968 JPEG
// frames, index.json as `scannet images` writes it, a non-identity axis alignment), in the same run
// as its references: the read+decode floor of the same images (and decode+resize), and a
// straightforward numpy implementation of the same encoder (get_points, back-projection index of
// the views into the grid, valid counts, ray first/last voxels; Debian's /usr/bin/python3).
#include <unistd.h>

#include <Eigen/Geometry>
#include <cmath>
#include <cstdio>
#include <exception>
#include <filesystem>
#include <functional>
#include <memory>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "formats/atomic_file.h"
#include "formats/image_io.h"
#include "formats/multiview_io.h"
#include "libdata/imvoxel_encoder.h"
#include "libdata/parallel.h"
#include "libdata/random.h"
#include "libdata/sampler.h"
#include "tools/bench/bench_timing.h"
#include "tools/bench/benches.h"
#include "tools/bench/sample_bop_bench.h"
#include "tools/pipelines/imvoxel_dataset.h"

namespace gtforge {
namespace fs = std::filesystem;

namespace {

constexpr char kNumpyEncoder[] = R"PY(
import json, sys, time
import numpy as np
cfg = json.load(open(sys.argv[1]))
P = np.asarray(cfg['projections'], dtype=np.float32).reshape(-1, 3, 4)
W, H, n_rays = cfg['width'], cfg['height'], cfg['rays']
def encode(rng):
    n = np.array(cfg['n']); s = np.float32(cfg['s']); o = np.asarray(cfg['o'], np.float32)
    idx = np.stack(np.meshgrid(*[np.arange(k) for k in n], indexing='ij')).reshape(3, -1).astype(np.float32)
    pts = idx * s + (o - (n / 2.).astype(np.float32) * s)[:, None]
    pts = np.concatenate([pts, np.ones_like(pts[:1])])
    xyz = P @ pts
    with np.errstate(divide='ignore', invalid='ignore'):
        u = np.round(xyz[:, 0] / xyz[:, 2]); v = np.round(xyz[:, 1] / xyz[:, 2])
        valid = (u >= 0) & (v >= 0) & (u < W) & (v < H) & (xyz[:, 2] > 0)
    pixel = np.where(valid, v * W + u, -1).astype(np.int64)
    count = valid.sum(0)
    cand_first, cand_last = [], []
    for view in range(P.shape[0]):
        sel = np.nonzero(pixel[view] >= 0)[0]
        order = np.lexsort((xyz[view, 2, sel], pixel[view, sel]))
        p = pixel[view, sel][order]
        starts = np.r_[0, np.nonzero(np.diff(p))[0] + 1]
        ends = np.r_[starts[1:], len(p)]
        keep = ends - starts >= 2
        cand_first.append(sel[order][starts[keep]]); cand_last.append(sel[order][ends[keep] - 1])
    first = np.concatenate(cand_first); last = np.concatenate(cand_last)
    pick = rng.choice(len(first), n_rays, replace=len(first) < n_rays)
    return pixel, count, first[pick], last[pick], pts[:3, first[pick]], pts[:3, last[pick]]
rng = np.random.default_rng(0)
encode(rng)
times = []
for _ in range(cfg['repeats']):
    t = time.perf_counter(); encode(rng); times.append(time.perf_counter() - t)
print(sorted(times)[len(times) // 2])
)PY";

Eigen::Matrix4d LookAt(const Eigen::Vector3d& eye, const Eigen::Vector3d& target) {
  const Eigen::Vector3d z = (target - eye).normalized(), x = z.cross(Eigen::Vector3d::UnitZ()).normalized();
  Eigen::Matrix4d m = Eigen::Matrix4d::Identity();
  m.block<3, 1>(0, 0) = x;
  m.block<3, 1>(0, 1) = z.cross(x);
  m.block<3, 1>(0, 2) = z;
  m.block<3, 1>(0, 3) = eye;
  return m;
}

// A scene folder `dir`/scene0000_00 in the `scannet images` layout, `frames` 1296x968 JPEGs.
void WriteBenchScene(const fs::path& scene, int frames) {
  fs::create_directories(scene);
  Eigen::Matrix4d align = Eigen::Matrix4d::Identity();
  align.block<3, 3>(0, 0) = Eigen::AngleAxisd(0.6, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  align.block<3, 1>(0, 3) = Eigen::Vector3d(1.6, -1.0, 0.4);
  const std::vector<double> k = {1169.6, 0, 646.3, 0, 0, 1167.1, 489.9, 0, 0, 0, 1, 0, 0, 0, 0, 1};
  nlohmann::json images = nlohmann::json::array();
  Random rng(3);
  for (int i = 0; i < frames; ++i) {
    Image8 im(1296, 968, 3);
    for (int y = 0; y < im.height; ++y)
      for (int x = 0; x < im.width; ++x)
        for (int c = 0; c < 3; ++c)
          im.at(x, y, c) = static_cast<uint8_t>((x / 7 + y / 5 + 40 * c + i * 11) % 256 / 2 + rng.Below(64));
    char name[32];
    std::snprintf(name, sizeof name, "%05d.jpg", i);
    WriteJpeg(scene / name, im, 90);
    const double t = 2 * M_PI * i / frames;
    const Eigen::Matrix4d c2w = align.inverse() * LookAt({2.8 * std::cos(t), 2.8 * std::sin(t), 1.5}, {0, 0, 0.6});
    std::vector<double> row_major(16);
    for (int r = 0; r < 16; ++r) row_major[r] = c2w(r / 4, r % 4);
    images.push_back({{"image", name}, {"camera_to_world", row_major}});
  }
  std::vector<double> a(16);
  for (int r = 0; r < 16; ++r) a[r] = align(r / 4, r % 4);
  const nlohmann::json index = {{"format", "gtforge scannet images 1"}, {"color_width", 1296}, {"color_height", 968},
                                {"intrinsic_color", k}, {"axis_align_matrix", a}, {"images", images}};
  WriteFileAtomic(scene / "index.json", index.dump());
}

double NumpySeconds(const fs::path& dir, const Batch& b, const ImVoxelEncoderOptions& enc, int repeats) {
  const auto& proj = b.Get<float>("projection");
  const auto& fs_hw = b.Get<int32_t>("feature_size");
  const nlohmann::json cfg = {{"projections", std::vector<double>(proj.begin(), proj.end())},
                              {"n", enc.grid.n}, {"s", enc.grid.voxel_size[0]}, {"o", enc.grid.origin},
                              {"width", fs_hw[1]}, {"height", fs_hw[0]}, {"rays", enc.rays}, {"repeats", repeats}};
  WriteFileAtomic(dir / "numpy_in.json", cfg.dump());
  WriteFileAtomic(dir / "numpy_encoder.py", kNumpyEncoder);
  const std::string cmd = "/usr/bin/python3 '" + (dir / "numpy_encoder.py").string() + "' '" +
                          (dir / "numpy_in.json").string() + "' 2>&1";
  std::unique_ptr<FILE, int (*)(FILE*)> pipe(popen(cmd.c_str(), "r"), pclose);
  if (!pipe) return -1;
  char line[256] = {0};
  std::string out;
  while (std::fgets(line, sizeof line, pipe.get())) out += line;
  try {
    return std::stod(out);
  } catch (const std::exception&) {
    std::printf("  numpy reference failed: %s\n", out.c_str());
    return -1;
  }
}

}  // namespace

void AddSampleBench(CLI::App& bench, int& exit_code) {
  auto* cmd = bench.add_subcommand("sample", "Training samples/s per encoder (ImVoxelNet, pose, fruxel) against the read+decode floor");
  cmd->footer(
      "Builds a ScanNet-sized synthetic scene (1296x968 JPEG frames) in a temporary folder; per sample --views\n"
      "views are drawn and encoded into a 40x40x16 grid at 0.16 m with 1000 rays. Prints samples/s of: the\n"
      "read+decode floor of the same images (and decode+resize to 640x480), the encoder alone, and whole samples\n"
      "(decode + resize + encode), on 1 thread and on --threads over samples; and the numpy implementation of the\n"
      "same encoder (median seconds per sample) as a ratio. Rows are timed in turn within each repeat (medians).\n"
      "Pose and fruxel (tools/bench/sample_bop_bench.h): a synthetic BOP dataset of --bop-frames 640x480 PNG frames\n"
      "with 5 objects and 160x120x128 fruxel volumes; augment+encode alone, the read+decode floor of the same files\n"
      "(rgb + the masks / the fruxel npy) and whole samples. --encoder picks one (default all).");
  struct Args {
    int views = 20, frames = 40, samples = 8, threads = DefaultThreadCount(), repeats = 5, bop_frames = 8;
    std::string encoder = "all";
  };
  auto args = std::make_shared<Args>();
  cmd->add_option("--views", args->views, "views per sample (default 20)")->check(CLI::PositiveNumber);
  cmd->add_option("--frames", args->frames, "frames of the synthetic scene (default 40)")->check(CLI::PositiveNumber);
  cmd->add_option("--samples", args->samples, "samples per timing (default 8)")->check(CLI::PositiveNumber);
  cmd->add_option("--repeats", args->repeats, "timed repeats, median (default 5)")->check(CLI::PositiveNumber);
  cmd->add_option("-j,--threads", args->threads, "threads for the parallel figures (default: all cores)")
      ->check(CLI::PositiveNumber);
  cmd->add_option("--encoder", args->encoder, "imvoxelnet, pose, fruxel or all (default)")
      ->check(CLI::IsMember({"imvoxelnet", "pose", "fruxel", "all"}));
  cmd->add_option("--bop-frames", args->bop_frames, "pose/fruxel: frames of the synthetic BOP dataset (default 8)")
      ->check(CLI::PositiveNumber);
  cmd->callback([args, &exit_code] {
    const Args& a = *args;
    const fs::path dir = fs::temp_directory_path() / ("gtforge_bench_sample_" + std::to_string(::getpid()));
    fs::remove_all(dir);
    struct Cleanup {
      fs::path d;
      ~Cleanup() { fs::remove_all(d); }
    } cleanup{dir};
    if (a.encoder != "imvoxelnet")
      RunBopSampleBench(dir, a.bop_frames, a.samples, a.threads, a.repeats, a.encoder != "fruxel", a.encoder != "pose");
    exit_code = 0;
    if (a.encoder != "imvoxelnet" && a.encoder != "all") return;
    WriteBenchScene(dir / "scenes" / "scene0000_00", a.frames);
    ImVoxelDatasetOptions o;
    o.data.images = dir / "scenes";
    o.views = static_cast<size_t>(a.views);
    o.threads = 1;
    const ImVoxelDataset ds(o);
    const MultiViewScene& scene = ds.scenes()[0];
    const int n = a.samples;
    std::printf("bench sample: %d frames 1296x968 JPEG, %d views per sample, grid 40x40x16, %zu rays, %d threads\n",
                a.frames, a.views, o.encoder.rays, a.threads);
    auto views_of = [&](int s) {
      Random rng = SampleRandom(o.seed, 0, static_cast<uint64_t>(s), kViewStream);
      return DrawViews(scene.images.size(), o.views, rng);
    };
    auto decode = [&](int s) {
      for (uint32_t id : views_of(s)) ReadPng8(scene.images[id]);
    };
    auto decode_resize = [&](int s) {
      for (uint32_t id : views_of(s)) ReadResizedImage(scene.images[id], 640, 480, 640, 480);
    };
    auto encode = [&](int s) {
      ImVoxelCameras c;
      c.intrinsic = scene.intrinsic;
      c.axis_align = scene.axis_align;
      for (uint32_t id : views_of(s)) c.camera_to_world.push_back(scene.camera_to_world[id]);
      c.ori_height = 968;
      c.img_width = 640;
      c.img_height = 478;
      Random rng = SampleRandom(o.seed, 0, static_cast<uint64_t>(s), kRayStream);
      Batch b;
      EncodeImVoxel(c, o.encoder, rng, b);
    };
    auto whole = [&](int s) { ds.Get(static_cast<size_t>(s) % ds.size(), static_cast<uint64_t>(s)); };
    struct Row {
      const char* what;
      std::function<void(int)> fn;
    };
    const std::vector<Row> rows = {{"read+decode floor", decode}, {"decode+resize", decode_resize},
                                   {"encoder alone", encode}, {"whole sample", whole}};
    std::printf("  %-20s %14s %14s\n", "samples/s", "1 thread", (std::to_string(a.threads) + " threads").c_str());
    // Rows timed in turn within each repeat (after one warm-up pass), so load drift hits all alike.
    std::vector<std::vector<double>> t1(rows.size()), tn(rows.size());
    for (int rep = -1; rep < a.repeats; ++rep)
      for (size_t r = 0; r < rows.size(); ++r) {
        const double s1 = SecondsOf([&] { ParallelFor(n, 1, rows[r].fn); });
        const double sn = SecondsOf([&] { ParallelFor(n, a.threads, rows[r].fn); });
        if (rep >= 0) t1[r].push_back(s1), tn[r].push_back(sn);
      }
    std::vector<double> one(rows.size()), many(rows.size());
    for (size_t r = 0; r < rows.size(); ++r) {
      one[r] = n / Median(t1[r]);
      many[r] = n / Median(tn[r]);
      std::printf("  %-20s %14.2f %14.2f\n", rows[r].what, one[r], many[r]);
    }
    std::printf("  encoder / decode floor (time): %.3f (1 thread), %.3f (%d threads): %s\n", one[0] / one[2],
                many[0] / many[2], a.threads,
                one[0] / one[2] < 1 ? "encoding costs less than decoding" : "encoding costs MORE than decoding");
    std::printf("  whole sample / decode floor (time): %.2f (1 thread)\n", one[0] / one[3]);
    const Batch b = ds.Get(0, 0);
    const double numpy = NumpySeconds(dir, b, o.encoder, a.repeats);
    if (numpy > 0)
      std::printf("  numpy encoder: %.4f s per sample; gtforge encoder (1 thread) %.4f s: %.1fx faster\n", numpy,
                  1 / one[2], numpy * one[2]);
    exit_code = 0;
  });
}

}  // namespace gtforge
