// gtforge bench aruco: frames per second of `aruco track` and `aruco label` (with masks) on the
// 640x480 simulated capture, next to references measured in the same run: OpenCV's marker
// detection alone for track, raw Embree primary rays of the same frames for label. Then track on
// an unordered photo set (random views) and on 4000x3000 photos (downscaled detection + full-size
// corner refinement vs full-size detection), each against detectMarkers on the same images.
#include <algorithm>
#include <cstdio>
#include <memory>

#include "annotate/aruco.h"
#include "annotate/board_capture_sim.h"
#include "annotate/board_photo_sim.h"
#include "annotate/board_labels.h"
#include "formats/aruco_io.h"
#include "libdata/parallel.h"
#include "render/raw_trace.h"
#include "tools/bench/bench_timing.h"
#include "tools/bench/benches.h"
#include "tools/pipelines/board_objects.h"

namespace gtforge {

namespace {

struct ArucoBenchArgs {
  std::string board = "samples/aruco/board.json", objects = "samples/aruco/objects.json";
  int frames = 24, threads = DefaultThreadCount(), repeats = 5, photos = 24, large = 4;
};

// Track vs detectMarkers on photos of the board from random viewpoints (annotate/board_photo_sim.h).
void BenchPhotos(const ArucoBenchArgs& a, const ArucoBoardSpec& board, const PinholeCamera& pinhole, int count,
                 const char* label) {
  BoardPhotoOptions o;
  o.board = board;
  o.camera.pinhole = pinhole;
  const bool large = pinhole.width > 2000;
  if (large) o.supersample = 1, o.px_per_metre = 8000, o.blur_sigma_px = 1.2;
  const BoardPhotoSimulator sim(o);
  RandomViewOptions views;
  if (large) views.min_distance = 0.5, views.max_distance = 0.9;
  std::vector<Image8> photos(count);
  ParallelFor(count, a.threads, [&](int i) { photos[i] = sim.Render(RandomBoardView(board, views, 1, i), PhotoDefect::kNone, 1, i); });
  TrackOptions full_size;
  full_size.detect_max_side = 0;
  const BoardTracker tracker(board, o.camera, TrackOptions{}), full(board, o.camera, full_size);
  std::vector<int> accepted(count);
  auto track = [&](const BoardTracker& t) {
    ParallelFor(count, a.threads, [&](int i) { accepted[i] = t.Track(photos[i]).track.accepted(); });
  };
  auto detect = [&] { ParallelFor(count, a.threads, [&](int i) { tracker.DetectOnly(photos[i]); }); };
  const auto [track_s, detect_s] = MedianSecondsInterleaved(a.repeats, [&] { track(tracker); }, detect);
  int ok = 0;
  for (int v : accepted) ok += v;
  std::printf("%s, %d photos %dx%d, %d threads: track %.1f photos/s (%d accepted); detectMarkers alone %.1f "
              "photos/s; track / detection time %.2f\n", label, count, pinhole.width, pinhole.height, a.threads,
              count / track_s, ok, count / detect_s, track_s / detect_s);
  if (!large) return;
  const auto [full_s, detect2_s] = MedianSecondsInterleaved(a.repeats, [&] { track(full); }, detect);
  std::printf("%s, full-size detection (--detect-max-side 0): track %.1f photos/s; downscaled track is %.2fx faster; "
              "full-size track / detection time %.2f\n", label, count / full_s, full_s / track_s, full_s / detect2_s);
}

int BenchAruco(const ArucoBenchArgs& a) {
  BoardCaptureOptions o;
  o.board = ReadBoardSpec(a.board);
  o.frames = a.frames;
  o.threads = a.threads;
  const BoardObjects objects = LoadBoardObjects(a.objects, nullptr);
  std::vector<BoardCaptureObject> sim_objects;
  for (size_t i = 0; i < objects.meshes.size(); ++i) sim_objects.push_back({objects.meshes[i], objects.board_from_model[i]});
  const BoardCaptureSimulator simulator(o, sim_objects);
  std::vector<BoardCaptureFrame> frames(a.frames);
  const double sim_s = SecondsOf([&] {
    for (int i = 0; i < a.frames; ++i) frames[i] = simulator.Render(i);
  });
  std::printf("capture: %d simulated frames %dx%d (%zu objects), rendered in %.2f s; median of %d runs\n", a.frames,
              o.camera.width, o.camera.height, objects.meshes.size(), sim_s, a.repeats);

  CaptureCamera camera;
  camera.pinhole = o.camera;
  const BoardTracker tracker(o.board, camera, TrackOptions{});
  SetOpenCvThreads(1);  // as `aruco track`: frames run in parallel, OpenCV single-threaded
  std::vector<FrameTrack> tracks(a.frames);
  auto track_all = [&](int threads) {
    ParallelFor(a.frames, threads, [&](int i) { tracks[i] = tracker.Track(frames[i].rgb).track; });
  };
  auto detect_all = [&](int threads) { ParallelFor(a.frames, threads, [&](int i) { tracker.DetectOnly(frames[i].rgb); }); };
  const auto [track1, detect1] = MedianSecondsInterleaved(a.repeats, [&] { track_all(1); }, [&] { detect_all(1); });
  const auto [trackn, detectn] =
      MedianSecondsInterleaved(a.repeats, [&] { track_all(a.threads); }, [&] { detect_all(a.threads); });
  std::printf("track (detect + refine + PnP), 1 thread:   %8.1f frames/s\n", a.frames / track1);
  std::printf("track, %2d threads:                         %8.1f frames/s (scaling %.2fx)\n", a.threads,
              a.frames / trackn, track1 / trackn);
  std::printf("reference: cv::aruco::detectMarkers alone: %8.1f frames/s (1 thread), %.1f (%d threads)\n",
              a.frames / detect1, a.frames / detectn, a.threads);
  std::printf("track time / detection time:               %8.2f (1 thread), %.2f (%d threads)\n", track1 / detect1,
              trackn / detectn, a.threads);

  std::vector<MeshInstance> instances;
  for (size_t i = 0; i < objects.meshes.size(); ++i) instances.push_back({static_cast<int>(i), objects.board_from_model[i]});
  const MeshLibrary library(objects.meshes);
  const RayScene scene(library, instances);
  BoardLabelOptions lo;
  lo.threads = a.threads;
  auto label_all = [&] {
    for (int i = 0; i < a.frames; ++i) LabelBoardFrame(scene, objects.obj_ids, o.camera, frames[i].cam_from_board, &frames[i].depth, lo);
  };
  auto raw_all = [&] {
    for (int i = 0; i < a.frames; ++i) TraceRawPrimaryRays(scene, o.camera, frames[i].cam_from_board, a.threads);
  };
  const auto [label_s, raw_s] = MedianSecondsInterleaved(a.repeats, label_all, raw_all);
  std::printf("label (poses, %zu masks + mask_visib, gt_info), %d threads: %8.1f frames/s\n", objects.meshes.size(),
              a.threads, a.frames / label_s);
  std::printf("reference: raw Embree primary rays, same frames:  %8.1f frames/s\n", a.frames / raw_s);
  std::printf("label time / raw ray time:                        %8.2f (1 GT pass + %zu silhouettes per frame)\n",
              label_s / raw_s, objects.meshes.size());
  const int accepted = static_cast<int>(std::count_if(tracks.begin(), tracks.end(), [](const FrameTrack& t) { return t.accepted(); }));
  std::printf("frames accepted by track: %d of %d\n", accepted, a.frames);
  if (a.photos > 0) BenchPhotos(a, o.board, o.camera, a.photos, "unordered photo set");
  if (a.large > 0) BenchPhotos(a, o.board, {3000, 3000, 1999.5, 1499.5, 4000, 3000}, a.large, "large photos");
  return 0;
}

}  // namespace

void AddArucoBench(CLI::App& bench, int& exit_code) {
  auto* cmd = bench.add_subcommand("aruco",
                                   "aruco track and label frames/s on the simulated 640x480 capture vs OpenCV "
                                     "detection alone and raw Embree rays");
  auto args = std::make_shared<ArucoBenchArgs>();
  cmd->add_option("--board", args->board, "board spec JSON (default samples/aruco/board.json)")->check(CLI::ExistingFile);
  cmd->add_option("--objects", args->objects, "objects JSON (default samples/aruco/objects.json)")->check(CLI::ExistingFile);
  cmd->add_option("--frames", args->frames, "simulated frames (default 24)")->check(CLI::PositiveNumber);
  cmd->add_option("--photos", args->photos, "random-view 640x480 photos, 0 = skip (default 24)")->check(CLI::NonNegativeNumber);
  cmd->add_option("--large", args->large, "4000x3000 photos, 0 = skip (default 4)")->check(CLI::NonNegativeNumber);
  cmd->add_option("-j,--threads", args->threads, "threads for the all-threads figures")->check(CLI::PositiveNumber);
  cmd->add_option("--repeats", args->repeats, "timed repetitions (the median is reported)")->check(CLI::PositiveNumber);
  cmd->callback([args, &exit_code] { exit_code = BenchAruco(*args); });
}

}  // namespace gtforge
