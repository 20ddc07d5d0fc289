#include "tools/bench/sample_bop_bench.h"

#include <Eigen/Geometry>
#include <cstdio>
#include <functional>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "formats/atomic_file.h"
#include "formats/bop_io.h"
#include "formats/dataset_paths.h"
#include "formats/image_io.h"
#include "formats/npy.h"
#include "formats/ply_writer.h"
#include "formats/scene_fruxel_io.h"
#include "libdata/mesh.h"
#include "libdata/parallel.h"
#include "libdata/random.h"
#include "libdata/sampler.h"
#include "tools/bench/bench_timing.h"
#include "tools/pipelines/bop_training_dataset.h"

namespace gtforge {
namespace fs = std::filesystem;

namespace {

constexpr int kW = 640, kH = 480, kObjects = 5, kDown = 4, kSlices = 128;

// The dataset: boxes at random poses; masks are their projected corner boxes (timing only).
void WriteBenchDataset(const fs::path& root, int frames) {
  const DatasetPaths paths(root, DatasetLayout::kBop);
  const PinholeCamera cam = PinholeCamera::FromK((Eigen::Matrix3d() << 572.4, 0, 319.5, 0, 572.4, 239.5, 0, 0, 1).finished(), kW, kH);
  WriteBopCamera(paths.CameraPath(), {cam, 0.1});
  fs::create_directories(paths.ModelsDir());
  for (int id = 1; id <= 3; ++id)
    WritePly(paths.ModelPath(id), MakeSubdividedBox(Eigen::Vector3f(0.05f + 0.02f * id, 0.06f, 0.04f), 6), 1000.0);
  const fs::path scene = paths.SceneDir("train", 0);
  for (const char* d : {"rgb", "mask_visib", "fruxel"}) fs::create_directories(scene / d);
  std::map<int, FrameCamera> cameras;
  std::map<int, std::vector<GtPose>> gt;
  Random rng(7);
  for (int im = 0; im < frames; ++im) {
    Image8 rgb(kW, kH, 3);
    for (int y = 0; y < kH; ++y)
      for (int x = 0; x < kW; ++x)
        for (int c = 0; c < 3; ++c) rgb.at(x, y, c) = static_cast<uint8_t>((x / 5 + y / 3 + 50 * c + im * 9) % 200 + rng.Below(40));
    std::vector<uint8_t> occupancy(static_cast<size_t>(kW / kDown) * (kH / kDown) * kSlices, 0);
    for (int g = 0; g < kObjects; ++g) {
      const Eigen::Vector3d t(rng.Uniform(-0.2, 0.2), rng.Uniform(-0.15, 0.15), rng.Uniform(0.5, 0.9));
      const Eigen::Matrix3d r = Eigen::AngleAxisd(rng.Uniform(0, 6.28), Eigen::Vector3d(rng.Uniform(-1, 1), rng.Uniform(-1, 1), 1).normalized()).toRotationMatrix();
      gt[im].push_back({1 + g % 3, Rigid3(r, t)});
      const Eigen::Vector2d c = cam.Project(t);
      const int half = static_cast<int>(0.05 * cam.fx / t.z());
      Image8 mask(kW, kH, 1, 0);
      for (int y = std::max(0, int(c.y()) - half); y < std::min(kH, int(c.y()) + half); ++y)
        for (int x = std::max(0, int(c.x()) - half); x < std::min(kW, int(c.x()) + half); ++x) mask.at(x, y) = 1;
      WriteMaskPng(paths.MaskVisibPath(scene, im, g), mask);
      const int k0 = static_cast<int>((t.z() - 0.04 - 0.3) / (1.2 / kSlices)), k1 = k0 + 8;
      for (int y = 0; y < kH / kDown; ++y)
        for (int x = 0; x < kW / kDown; ++x)
          if (mask.at(x * kDown, y * kDown))
            for (int k = std::max(0, k0); k < std::min(kSlices, k1); ++k) occupancy[(static_cast<size_t>(y) * (kW / kDown) + x) * kSlices + k] = 1;
    }
    WritePng(paths.RgbPath(scene, im), rgb);
    WriteNpy(scene / "fruxel" / (PadId(im, 6) + ".npy"), NpyDtype::kU1, {size_t(kH / kDown), size_t(kW / kDown), size_t(kSlices)},
             occupancy.data(), occupancy.size());
    FrameCamera fc;
    fc.K = cam.K();
    fc.depth_scale = 0.1;
    cameras[im] = fc;
  }
  WriteSceneCamera(paths.SceneCameraPath(scene), cameras);
  WriteSceneGt(paths.SceneGtPath(scene), gt);
  const nlohmann::json sf = {{"z_near", 0.3}, {"z_far", 1.5}, {"slices", kSlices}, {"downsample", kDown},
                             {"width", kW / kDown}, {"height", kH / kDown}, {"labels", "occupancy"},
                             {"files", "fruxel/{im_id:06d}.npy"}};
  WriteFileAtomic(scene / "scene_fruxel.json", sf.dump(2));
}

struct Row {
  std::string what;
  std::function<void(int)> fn;
};

void TimeRows(const char* title, const std::vector<Row>& rows, int n, int threads, int repeats) {
  std::vector<std::vector<double>> t1(rows.size()), tn(rows.size());
  for (int rep = -1; rep < repeats; ++rep)  // rows in turn within each repeat, one warm-up pass
    for (size_t r = 0; r < rows.size(); ++r) {
      const double s1 = SecondsOf([&] { ParallelFor(n, 1, rows[r].fn); });
      const double sn = SecondsOf([&] { ParallelFor(n, threads, rows[r].fn); });
      if (rep >= 0) t1[r].push_back(s1), tn[r].push_back(sn);
    }
  std::printf("  %-30s %14s %14s\n", title, "1 thread", (std::to_string(threads) + " threads").c_str());
  std::vector<double> one(rows.size()), many(rows.size());
  for (size_t r = 0; r < rows.size(); ++r) {
    one[r] = n / Median(t1[r]);
    many[r] = n / Median(tn[r]);
    std::printf("  %-30s %14.1f %14.1f\n", rows[r].what.c_str(), one[r], many[r]);
  }
  // Time ratios: rate of the floor / rate of the row.
  std::printf("  augment+encode / read+decode floor (time): %.3f (1 thread), %.3f (%d threads): %s\n", one[1] / one[0],
              many[1] / many[0], threads,
              one[1] / one[0] < 1 ? "encoding costs less than decoding" : "encoding costs MORE than decoding");
  std::printf("  whole sample / read+decode floor (time): %.2f (1 thread)\n", one[1] / one[2]);
}

}  // namespace

void RunBopSampleBench(const fs::path& dir, int frames, int samples, int threads, int repeats, bool pose, bool fruxel) {
  const fs::path root = dir / "bop";
  WriteBenchDataset(root, frames);
  const DatasetPaths paths(root, DatasetLayout::kBop);
  const fs::path scene = paths.SceneDir("train", 0);
  std::printf("bench sample (BOP): %d frames 640x480 PNG, %d objects each, fruxel volumes 160x120x128 '|u1'\n", frames,
              kObjects);
  for (int which = 0; which < 2; ++which) {
    if ((which == 0 && !pose) || (which == 1 && !fruxel)) continue;
    BopTrainingOptions o;
    o.data.root = root;
    o.encoder = which == 0 ? BopEncoder::kPose : BopEncoder::kFruxel;
    o.augment.flip = 0.5;
    o.augment.brightness = o.augment.contrast = o.augment.saturation = 0.2;
    if (which == 0) o.augment.scale_min = 0.8, o.augment.scale_max = 1.2, o.augment.shift = 0.05;
    const BopTrainingDataset ds(o);
    std::vector<BopFrame> read(static_cast<size_t>(frames));
    for (int i = 0; i < frames; ++i) read[i] = ds.reader().Read(static_cast<size_t>(i), [&] {
      BopReadOptions r;
      r.masks_visib = which == 0;
      r.fruxel = which == 1;
      return r;
    }());
    std::map<int, ObjectModel> models;
    if (which == 0) models = ds.reader().ReadModels();
    auto floor = [&](int s) {
      const int im = s % frames;
      ReadPng8(paths.RgbPath(scene, im));
      if (which == 0)
        for (int g = 0; g < kObjects; ++g) ReadPng8(paths.MaskVisibPath(scene, im, g));
      else
        ReadNpy(scene / "fruxel" / (PadId(im, 6) + ".npy"));
    };
    auto encode = [&](int s) {
      BopFrame f = read[static_cast<size_t>(s % frames)];
      Random rng = SampleRandom(0, 1, static_cast<uint64_t>(s), kAugmentStream);
      ApplyAugment(DrawAugment(o.augment, f.width, f.height, rng), f);
      Batch b;
      if (which == 0)
        EncodePose(f, models, o.pose, b);
      else
        EncodeFruxel(f, o.fruxel, b);
    };
    auto whole = [&](int s) { ds.Get(static_cast<size_t>(s % frames), 1); };
    std::printf("%s encoder (%s):\n", which == 0 ? "pose" : "fruxel",
                which == 0 ? "5 crops 128x128, 1000 model points, flip/zoom/shift/jitter"
                           : "image + occupancy volume + front depth, flip/jitter");
    TimeRows("samples/s", {{"augment+encode alone", encode}, {"read+decode floor", floor}, {"whole sample", whole}},
             samples, threads, repeats);
  }
}

}  // namespace gtforge
