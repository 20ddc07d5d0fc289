#include "tools/bench/render_stages.h"

#include <unistd.h>

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <map>
#include <memory>
#include <string>
#include <vector>

#include "annotate/gt_info.h"
#include "formats/atomic_file.h"
#include "formats/bop_io.h"
#include "tools/bench/bench_timing.h"
#include "tools/pipelines/frame_files.h"

namespace gtforge {

namespace fs = std::filesystem;

namespace {

// Per-stage wall and CPU seconds of each repeat, in the order stages were first seen; repeat 0
// is a warm-up.
class StageTimes {
 public:
  struct Seconds {
    double wall = 0, cpu = 0;
  };
  void Add(const std::string& stage, Seconds s) {
    if (!index_.count(stage)) {
      index_[stage] = names_.size();
      names_.push_back(stage);
      times_.emplace_back();
    }
    auto& t = times_[index_[stage]];
    t.resize(std::max(t.size(), repeat_ + 1));
    t[repeat_].wall += s.wall;
    t[repeat_].cpu += s.cpu;
  }
  template <typename F>
  Seconds Time(const std::string& stage, F&& f) {
    const double cpu0 = ProcessCpuSeconds();
    const double wall = SecondsOf(f);
    const Seconds s{wall, ProcessCpuSeconds() - cpu0};
    Add(stage, s);
    return s;
  }
  void NextRepeat() { ++repeat_; }
  const std::vector<std::string>& names() const { return names_; }
  Seconds MedianOf(const std::string& stage) const {
    std::vector<Seconds> t = times_.at(index_.at(stage));
    t.resize(repeat_);
    std::vector<double> wall, cpu;
    for (size_t r = 1; r < t.size(); ++r) wall.push_back(t[r].wall), cpu.push_back(t[r].cpu);
    return {Median(wall), Median(cpu)};
  }

 private:
  std::map<std::string, size_t> index_;
  std::vector<std::string> names_;
  std::vector<std::vector<Seconds>> times_;
  size_t repeat_ = 0;
};

constexpr char kNotInSum[] = " *";  // stages that end so are references, not part of a frame

}  // namespace

long PeakRssKib() {
  std::ifstream status("/proc/self/status");
  for (std::string line; std::getline(status, line);) {
    if (line.rfind("VmHWM:", 0) == 0) return std::stol(line.substr(6));
  }
  return -1;
}

StageSums PrintFrameStages(const DatasetGenerator& gen, int threads, int repeats) {
  const SceneSpec& spec = gen.spec();
  const ScenePlan plan = gen.PlanScene(0);
  const double scene_build_s = SecondsOf([&] { SceneRays(gen.library(), plan); });  // per scene
  const SceneRays rays(gen.library(), plan);
  const fs::path dir = fs::temp_directory_path() / ("gtforge_bench_stages_" + std::to_string(::getpid()));
  const DatasetPaths paths(dir, DatasetLayout::kBop);
  const fs::path scene_dir = paths.SceneDir(spec.split, 0);
  RenderOptions gt_only;
  gt_only.rgb = false;
  gt_only.threads = threads;
  const int frames = static_cast<int>(plan.cam_from_world.size());
  BopScene bop;
  std::vector<TestTarget> targets;
  StageTimes st;
  for (int r = 0; r <= repeats; ++r) {  // repeat 0 warms up
    const int im = r % frames;
    const Rigid3& pose = plan.cam_from_world[im];
    const auto primary = st.Time("primary rays (depth + instance)",
                                 [&] { RenderFrame(rays.all, spec.camera, pose, gt_only); });
    auto f = std::make_shared<RenderedFrame>();
    StageTimes scratch;
    const auto images = scratch.Time("", [&] { f->buffers = gen.RenderImages(plan, rays.all, im, threads); });
    st.Add("shading + shadow rays (RGB, = all images - primary)",
           {std::max(0.0, images.wall - primary.wall), std::max(0.0, images.cpu - primary.cpu)});
    std::vector<Silhouette> full(plan.annotated.size());
    st.Time(std::string("masks as before (Only() per frame, every ray traced)") + kNotInSum, [&] {
      for (size_t g = 0; g < full.size(); ++g)
        RenderSilhouette(rays.all.Only(plan.annotated[g]), spec.camera, pose, threads);
    });
    st.Time("masks (silhouettes, not re-tracing first hits)", [&] {
      for (size_t g = 0; g < full.size(); ++g)
        full[g] = RenderSilhouette(rays.alone[g], spec.camera, pose, threads, &f->buffers.instance);
    });
    st.Time("gt_info (visible masks, counts, boxes)", [&] {
      for (size_t g = 0; g < full.size(); ++g) {
        Image8 visible = VisibleMask(f->buffers.instance, plan.annotated[g]);
        f->gt_info.push_back(ComputeGtInfo(full[g], visible, f->buffers.depth));
        f->masks_visib.push_back(std::move(visible));
      }
    });
    for (Silhouette& s : full) f->masks.push_back(std::move(s.mask));
    std::vector<std::pair<fs::path, std::string>> bytes;
    for (RgbFormat format : {RgbFormat::kPng, RgbFormat::kJpg}) {
      for (const FrameFile& file : FrameImageFiles(paths, scene_dir, im, f, format, spec.render, spec.depth_scale)) {
        const bool rgb = std::string(file.kind) == "rgb";
        if (format == RgbFormat::kJpg && !rgb) continue;  // the other files were timed with PNG
        std::string b;
        st.Time(std::string("encode ") + file.kind +
                    (format == RgbFormat::kJpg ? std::string(" JPEG (--rgb-format jpg)") + kNotInSum : " PNG"),
                [&] { b = file.encode(); });
        if (format == RgbFormat::kPng) bytes.emplace_back(file.path, std::move(b));
      }
    }
    const fs::path record = dir / ".gtforge_partial" / (std::to_string(im) + ".json");
    st.Time("JSON frame record", [&] { WriteSceneGtInfo(record, {{im, f->gt_info}}); });
    gen.AddFrame(plan, im, f->gt_info, bop, targets);
    st.Time("file writes (rename into place)", [&] {
      for (const auto& [path, b] : bytes) WriteFileAtomic(path, b);
    });
    st.NextRepeat();
  }
  // scene_camera, scene_gt and scene_gt_info are written once per scene: their share per frame.
  StageTimes once;
  const auto scene_json = once.Time("", [&] { WriteSceneFiles(paths, scene_dir, bop); });
  const double n = static_cast<double>(bop.gt.size());
  fs::remove_all(dir);
  std::vector<std::pair<std::string, StageTimes::Seconds>> rows;
  for (const std::string& s : st.names()) {
    rows.emplace_back(s, st.MedianOf(s));
    if (s.rfind("JSON frame record", 0) == 0)
      rows.push_back({"JSON scene files (share of one frame)", {scene_json.wall / n, scene_json.cpu / n}});
  }
  StageTimes::Seconds sum;
  for (const auto& [name, t] : rows) {
    if (name.find(kNotInSum) != std::string::npos) continue;
    sum.wall += t.wall;
    sum.cpu += t.cpu;
  }
  std::printf("stages of one full frame (BOP, %zu objects, PNG rgb), rays on %d thread(s), each encoder on 1; "
              "medians of %d frames (%s: a reference, not in the sum). CPU time is all threads' and hardly "
              "moves with other load; shares are of CPU time:\n",
              plan.annotated.size(), threads, repeats, kNotInSum + 1);
  std::printf("  %-58s %9s %9s %7s\n", "stage", "CPU ms", "wall ms", "share");
  for (const auto& [name, t] : rows) {
    std::printf("  %-58s %9.2f %9.2f %6.1f%%\n", name.c_str(), t.cpu * 1e3, t.wall * 1e3, 100 * t.cpu / sum.cpu);
  }
  std::printf("  %-58s %9.2f %9.2f  (one stage after another: %.1f frames/s wall; %.1f frames/s on %d idle "
              "cores if CPU-bound)\n", "sum", sum.cpu * 1e3, sum.wall * 1e3, 1 / sum.wall, threads / sum.cpu, threads);
  std::printf("  per scene, not per frame: Embree scenes (all + %zu objects alone) %.2f ms\n", plan.annotated.size(),
              scene_build_s * 1e3);
  return {sum.wall, sum.cpu};
}

}  // namespace gtforge
