#include "tools/pipelines/aruco_capture.h"

#include <algorithm>
#include <cctype>
#include <map>
#include <memory>
#include <nlohmann/json.hpp>
#include <sstream>
#include <stdexcept>

#include "annotate/board_labels.h"
#include "annotate/model_info.h"
#include "formats/atomic_file.h"
#include "formats/bop_io.h"
#include "formats/dataset_paths.h"
#include "formats/image_io.h"
#include "formats/output_folder.h"
#include "formats/ply_writer.h"
#include "render/ray_scene.h"
#include "tools/pipelines/board_objects.h"
#include "tools/pipelines/usage_error.h"

namespace gtforge {

namespace fs = std::filesystem;

namespace {

std::string LowerExtension(const fs::path& p) {
  std::string e = p.extension().string();
  std::transform(e.begin(), e.end(), e.begin(), [](unsigned char c) { return std::tolower(c); });
  return e == ".jpeg" ? ".jpg" : e;
}

}  // namespace

std::string FrameWhere(const ImageSequence& sequence, int i) {
  return sequence.is_video() ? sequence.source().string() + ": " + sequence.Name(i) : sequence.Path(i).string();
}

void ForEachFrameBatch(const ImageSequence& sequence, int threads, const std::function<void(int, const Image8&)>& fn) {
  const int n = sequence.size(), batch = std::max(1, 4 * threads);
  for (int begin = 0; begin < n; begin += batch) {
    const int count = std::min(batch, n - begin);
    std::vector<Image8> images(count);
    if (sequence.is_video())
      for (int k = 0; k < count; ++k) images[k] = sequence.Read(begin + k);
    ParallelFor(count, threads, [&](int k) {
      if (!sequence.is_video()) images[k] = sequence.Read(begin + k);
      fn(begin + k, images[k]);
    });
  }
}

ImageSetInfo CheckImageSet(const ImageSequence& sequence) {
  ImageSetInfo set;
  if (sequence.is_video()) return set;
  for (int i = 0; i < sequence.size(); ++i) {
    const ImageSequence::StoredInfo info = sequence.Info(i);
    if (i == 0) {
      set.width = info.width, set.height = info.height;
    } else if (info.width != set.width || info.height != set.height) {
      throw std::runtime_error(sequence.Path(i).string() + ": image is " + std::to_string(info.width) + "x" +
                               std::to_string(info.height) + ", but " + sequence.Name(0) + " (the first image) is " +
                               std::to_string(set.width) + "x" + std::to_string(set.height) +
                               "; one camera needs one image size (sort photos of other cameras or zoom settings "
                               "into their own folders)");
    }
    if (info.exif_orientation != 1 && set.exif_rotated++ == 0) set.first_rotated = sequence.Name(i);
  }
  return set;
}

TrackResult RunArucoTrack(const ArucoTrackOptions& options, ProgressReporter& reporter) {
  const ArucoTrackOptions* a = &options;
  TrackOptions track_options = a->track;
  track_options.refinement = CornerRefinementFromName(a->refine);
  TrackResult result;
  result.board = ReadBoardSpec(a->board);
  CheckBoard(result.board);
  result.camera = ReadCaptureCamera(a->camera);
  StagedFile output(a->output, a->overwrite);  // checked now, published at the end
  const ImageSequence sequence{fs::path(a->source)};
  result.source = {sequence.is_video() ? "video" : "folder", fs::absolute(a->source).lexically_normal()};
  const FrameOrder order = FrameOrderFromName(a->order);
  const ImageSetInfo set = CheckImageSet(sequence);
  const PinholeCamera& cam = result.camera.pinhole;
  if (!sequence.is_video() && (set.width != cam.width || set.height != cam.height)) {
    const bool swapped = set.width == cam.height && set.height == cam.width;
    throw std::runtime_error(sequence.Path(0).string() + ": image is " + std::to_string(set.width) + "x" +
                             std::to_string(set.height) + ", the camera " + a->camera + " says " +
                             std::to_string(cam.width) + "x" + std::to_string(cam.height) +
                             (swapped ? " (the same size turned: gtforge reads pixels as stored, without the EXIF "
                                        "orientation, and needs K of the stored pixels)"
                                      : ""));
  }
  if (set.exif_rotated > 0)
    reporter.Note(std::to_string(set.exif_rotated) + " JPEG(s), first " + set.first_rotated +
                  ", carry an EXIF orientation: tracked as stored (unrotated), for which the camera's K holds");
  std::ostringstream opts;
  opts << "refine=" << a->refine << " refine_window=" << track_options.refinement_window
       << " min_markers=" << a->track.min_markers << " max_rms_px=" << a->track.max_rms_px
       << " max_jump_deg=" << a->max_jump_deg << " max_jump_mm=" << a->max_jump_mm << " order=" << a->order
       << " flip_ratio=" << a->track.ambiguity_ratio << " detect_max_side=" << a->track.detect_max_side;
  result.options = opts.str();
  const BoardTracker tracker(result.board, result.camera, track_options);
  SetOpenCvThreads(1);  // frames run in parallel instead
  std::unique_ptr<StagedFolder> overlays;
  if (!a->overlays.empty()) overlays = std::make_unique<StagedFolder>(a->overlays, StagedFolder::Options{a->overwrite});

  const int n = sequence.size();
  std::vector<BoardDetection> detections(n);
  ProgressTask progress(reporter, "track", n);
  ForEachFrameBatch(sequence, a->threads, [&](int i, const Image8& image) {
    if (image.width != result.camera.pinhole.width || image.height != result.camera.pinhole.height)
      throw std::runtime_error(FrameWhere(sequence, i) + ": image is " + std::to_string(image.width) + "x" +
                               std::to_string(image.height) + ", the camera " + a->camera + " says " +
                               std::to_string(result.camera.pinhole.width) + "x" +
                               std::to_string(result.camera.pinhole.height));
    detections[i] = tracker.Track(image);
    detections[i].track.image = sequence.Name(i);
    progress.Advance();
  });
  progress.Finish();
  for (const BoardDetection& d : detections) result.frames.push_back(d.track);
  const bool any_marker = std::any_of(result.frames.begin(), result.frames.end(),
                                      [](const FrameTrack& f) { return f.markers > 0; });
  if (!any_marker)
    throw std::runtime_error(a->source + ": no frame shows a marker of the board in " + a->board + " (" +
                             result.board.dictionary + ", ids " + std::to_string(result.board.first_id) + ".." +
                             std::to_string(result.board.first_id + result.board.MarkerCount() - 1) +
                             "); check the dictionary and first_id");
  const FrameOrderDecision decision = DecideFrameOrder(result.frames, sequence.is_video(), order);
  result.order = FrameOrderName(decision.order);
  result.order_why = decision.why;
  if (decision.order == FrameOrder::kSequence) {
    PoseJumpOptions jump;
    jump.max_rotation_deg = a->max_jump_deg;
    jump.max_translation_m = a->max_jump_mm / 1000;
    result.motion_judged = RejectPoseJumps(result.frames, jump).judged;
  }
  if (overlays) {
    ForEachFrameBatch(sequence, a->threads, [&](int i, const Image8& image) {
      detections[i].track = result.frames[i];
      const std::string stem = sequence.is_video() ? PadId(i, 6) : fs::path(sequence.Name(i)).stem().string();
      WritePng(overlays->path() / (stem + ".png"),
               DrawTrackOverlay(image, detections[i], result.board, result.camera), 1);
    });
  }
  WriteTrackResult(output.path(), result);
  if (overlays) overlays->Commit();
  output.Commit();
  return result;
}

ArucoLabelSummary RunArucoLabel(const ArucoLabelOptions& options, ProgressReporter& reporter) {
  const ArucoLabelOptions* a = &options;
  const TrackResult track = ReadTrackResult(a->track);
  const BoardObjects objects = LoadBoardObjects(a->objects, &track);
  const ImageSequence sequence(track.source.path);
  if (sequence.size() != static_cast<int>(track.frames.size()))
    throw std::runtime_error(track.source.path.string() + ": " + std::to_string(sequence.size()) +
                             " frames, but " + a->track + " lists " + std::to_string(track.frames.size()));
  std::vector<int> accepted;
  for (int i = 0; i < sequence.size(); ++i) {
    if (!track.frames[i].accepted()) continue;
    if (sequence.Name(i) != track.frames[i].image)
      throw std::runtime_error(a->track + ": frame " + std::to_string(i) + " is " + track.frames[i].image +
                               " but the source now has " + sequence.Name(i) + " there");
    accepted.push_back(i);
  }
  if (accepted.empty()) throw std::runtime_error(a->track + ": no accepted frame to label");
  auto depth_path = [&](int i) {
    const std::string stem = sequence.is_video() ? PadId(i, 6) : fs::path(sequence.Name(i)).stem().string();
    return fs::path(a->depth) / (stem + ".png");
  };
  if (!a->depth.empty())
    for (int i : accepted)
      if (!fs::is_regular_file(depth_path(i)))
        throw std::runtime_error(depth_path(i).string() + ": missing depth frame for " + sequence.Name(i));

  StagedFolder out(a->output, {a->overwrite});
  const DatasetPaths paths(out.path(), DatasetLayout::kBop);
  const fs::path scene_dir = paths.SceneDir(a->split, a->scene_id);
  std::vector<MeshInstance> instances;
  for (size_t i = 0; i < objects.meshes.size(); ++i) instances.push_back({static_cast<int>(i), objects.board_from_model[i]});
  const MeshLibrary library(objects.meshes);
  const RayScene scene(library, instances);
  const PinholeCamera& camera = track.camera.pinhole;
  const bool distorted = !track.camera.distortion.empty();
  BoardLabelOptions lo;
  lo.visib_delta_m = a->delta_mm / 1000;
  lo.threads = a->threads;
  BopScene bop;
  bop.scene_id = a->scene_id;
  std::vector<TestTarget> targets;
  ProgressTask progress(reporter, "label", static_cast<long long>(accepted.size()));
  for (int i : accepted) {
    const Rigid3& cam_from_board = *track.frames[i].cam_from_board;
    // Colour: the captured bytes when they can stay as they are, else an undistorted PNG.
    const std::string ext = sequence.is_video() ? "" : LowerExtension(sequence.Path(i));
    // A JPEG with an EXIF orientation is re-encoded: readers that apply the flag (cv2.imread,
    // most viewers) would otherwise turn it away from the K and masks of its stored pixels.
    if (!distorted && (ext == ".png" || ext == ".jpg") && sequence.Info(i).exif_orientation == 1) {
      WriteFileAtomic(paths.RgbPath(scene_dir, i, ext.substr(1)), ReadFileBytes(sequence.Path(i)));
    } else {
      WritePng(paths.RgbPath(scene_dir, i, "png"), UndistortColor(sequence.Read(i), track.camera), 1);
    }
    ImageF depth_m;
    if (!a->depth.empty()) {
      const Image16 raw = UndistortDepth(ReadPng16(depth_path(i)), track.camera);
      if (raw.width != camera.width || raw.height != camera.height)
        throw std::runtime_error(depth_path(i).string() + ": depth is " + std::to_string(raw.width) + "x" +
                                 std::to_string(raw.height) + ", the camera " + std::to_string(camera.width) +
                                 "x" + std::to_string(camera.height));
      WritePng16(paths.DepthPath(scene_dir, i), raw, 1);
      depth_m = ImageF(raw.width, raw.height, 1);
      for (size_t p = 0; p < raw.data.size(); ++p) depth_m.data[p] = static_cast<float>(raw.data[p] * a->depth_scale / 1000);
    }
    const BoardLabelFrame f =
        LabelBoardFrame(scene, objects.obj_ids, camera, cam_from_board, depth_m.empty() ? nullptr : &depth_m, lo);
    ParallelFor(static_cast<int>(f.masks.size()), a->threads, [&](int g) {
      WriteMaskPng(paths.MaskPath(scene_dir, i, g), f.masks[g]);
      WriteMaskPng(paths.MaskVisibPath(scene_dir, i, g), f.masks_visib[g]);
    });
    bop.camera[i] = {camera.K(), a->depth_scale, cam_from_board};
    bop.gt[i] = f.gt;
    bop.gt_info[i] = f.gt_info;
    std::map<int, int> visible;
    for (size_t g = 0; g < f.gt.size(); ++g)
      if (f.gt_info[g].visib_fract >= 0.1) ++visible[f.gt[g].obj_id];
    for (const auto& [obj_id, count] : visible) targets.push_back({a->scene_id, i, obj_id, count});
    progress.Advance();
  }
  progress.Finish();
  WriteSceneFiles(paths, scene_dir, bop);
  std::map<int, ModelInfo> infos;
  for (size_t k = 0; k < objects.meshes.size(); ++k) {
    infos[objects.obj_ids[k]] = ComputeModelInfo(objects.meshes[k]);
    WritePly(paths.ModelPath(objects.obj_ids[k]), objects.meshes[k], 1000.0);
  }
  WriteDatasetFiles(paths, BopCamera{camera, a->depth_scale}, infos, targets);
  // Which frames made it, and why the others did not.
  nlohmann::json report = nlohmann::json::array();
  for (size_t i = 0; i < track.frames.size(); ++i) {
    const FrameTrack& t = track.frames[i];
    report.push_back({{"index", i}, {"image", t.image}, {"verdict", TrackVerdictName(t.verdict)}, {"reason", t.reason}});
  }
  WriteFileAtomic(scene_dir / "tracking.json", report.dump(1) + "\n");
  out.Commit();
  return {track, accepted.size(), objects.meshes.size()};
}

BoardCaptureOptions RunArucoSimulate(const ArucoSimulateOptions& options, ProgressReporter& reporter) {
  const ArucoSimulateOptions* a = &options;
  BoardCaptureOptions o = a->sim;
  o.board = ReadBoardSpec(a->board);
  CheckBoard(o.board);
  o.occluded_frames = a->occluded;
  for (int f : o.occluded_frames)
    if (f < 0 || f >= o.frames)
      throw UsageError("--occluded: frame " + std::to_string(f) + " is not in 0.." + std::to_string(o.frames - 1));
  if (o.min_distance > o.max_distance) throw UsageError("--min-distance is larger than --max-distance");
  o.camera.fx = o.camera.fy = a->fx;
  o.camera.cx = (o.camera.width - 1) / 2.0;
  o.camera.cy = (o.camera.height - 1) / 2.0;
  for (const BoardObjectSpec& s : ReadBoardObjects(a->objects))
    if (!s.board_from_model)
      throw std::runtime_error(a->objects + ": obj_id " + std::to_string(s.obj_id) +
                               ": simulate needs its pose on the board (board_R_m2b, board_t_m2b)");
  const BoardObjects objects = LoadBoardObjects(a->objects, nullptr);
  std::vector<BoardCaptureObject> sim_objects;
  for (size_t i = 0; i < objects.meshes.size(); ++i) sim_objects.push_back({objects.meshes[i], objects.board_from_model[i]});
  const BoardCaptureSimulator simulator(o, std::move(sim_objects));

  StagedFolder out(a->output, {a->overwrite});
  TrackResult truth;
  truth.board = o.board;
  truth.camera.pinhole = o.camera;
  truth.source = {"folder", fs::absolute(a->output).lexically_normal() / "rgb"};
  truth.options = "ground truth of gtforge aruco simulate";
  ProgressTask progress(reporter, "simulate", o.frames);
  for (int i = 0; i < o.frames; ++i) {
    const BoardCaptureFrame f = simulator.Render(i);
    const std::string name = PadId(i, 6) + ".png";
    WritePng(out.path() / "rgb" / name, f.rgb, 1);
    WritePng16(out.path() / "depth" / name, QuantizeDepth(f.depth, 1.0), 1);
    FrameTrack t;
    t.image = name;
    t.verdict = TrackVerdict::kAccepted;
    t.cam_from_board = f.cam_from_board;
    t.reason = f.occluded ? "occluded (the board is mostly hidden)" : "";
    truth.frames.push_back(t);
    progress.Advance();
  }
  progress.Finish();
  WriteBopCamera(out.path() / "camera.json", BopCamera{o.camera, 1.0});
  WriteTrackResult(out.path() / "truth.json", truth);
  out.Commit();
  return o;
}

}  // namespace gtforge
