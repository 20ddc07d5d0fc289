// gtforge aruco label: a tracked board sequence + objects on the board -> a BOP scene with
// propagated poses, rendered masks and gt_info (annotate/board_labels.h).
#include <algorithm>
#include <cstdio>
#include <map>
#include <memory>

#include "annotate/aruco.h"
#include "annotate/board_labels.h"
#include "annotate/model_info.h"
#include "formats/atomic_file.h"
#include "formats/bop_io.h"
#include "formats/dataset_paths.h"
#include "formats/image_io.h"
#include "formats/ply_writer.h"
#include "formats/output_folder.h"
#include "libdata/parallel.h"
#include "render/ray_scene.h"
#include "tools/aruco_commands.h"
#include "tools/board_objects.h"
#include "tools/cli.h"
#include "tools/progress.h"

namespace gtforge {

namespace fs = std::filesystem;

namespace {

std::string LowerExtension(const fs::path& p) {
  std::string e = p.extension().string();
  std::transform(e.begin(), e.end(), e.begin(), [](unsigned char c) { return std::tolower(c); });
  return e == ".jpeg" ? ".jpg" : e;
}

}  // namespace

void AddArucoLabelCommand(CLI::App& aruco, int& exit_code) {
  auto* cmd = aruco.add_subcommand("label", "A tracked board sequence + objects on the board -> a BOP scene with poses and masks.");
  cmd->footer(
      "--objects JSON: {\"objects\": [{\"obj_id\": 1, \"model\": \"box.obj\", \"scale\": 1.0,\n"
      "                  \"board_R_m2b\": [9], \"board_t_m2b\": [3 mm]}, ...]}  (board_from_model), or per object\n"
      "  \"frame\": i, \"cam_R_m2c\": [9], \"cam_t_m2c\": [3 mm] (its pose in accepted frame i of the track result).\n"
      "  Model paths are relative to the objects file; scale converts model units to metres.\n"
      "Per accepted frame: cam_from_model = cam_from_board * board_from_model. Written as BOP (DESIGN.md §3.1):\n"
      "  OUT/camera.json, OUT/models/obj_*.ply (mm, re-centred at the bbox centre; poses refer to them),\n"
      "  OUT/models/models_info.json, OUT/SPLIT/SCENE/{rgb,depth,mask,mask_visib}/, scene_camera.json\n"
      "  (cam_K, cam_R_w2c/cam_t_w2c with the board as world), scene_gt.json, scene_gt_info.json, and\n"
      "  tracking.json (every frame's verdict; rejected frames are left out of the scene and listed there).\n"
      "im_id = the frame's index in the sequence. rgb is the captured file (undistorted and re-encoded as PNG when\n"
      "the camera has distortion). Masks are rendered by Embree from the poses; mask_visib: with --depth, pixels\n"
      "where the model is not behind the captured depth by more than --delta-mm (or the capture has no depth,\n"
      "bop_toolkit's bop19 rule); without depth, the pixels where the object is the first labelled surface.\n"
      "Example:\n"
      "  gtforge aruco label --track out/track.json --objects samples/aruco/objects.json -o out/labelled \\\n"
      "      --depth out/capture/depth\n"
      "Exit codes: 0 ok, 1 bad input (nothing is written), 2 usage error.");
  struct Args {
    std::string track, objects, output, depth, split = "train_real";
    double depth_scale = 1.0, delta_mm = 15;
    int scene_id = 0;
    int threads = DefaultThreadCount();
    bool overwrite = false, quiet = false;
  };
  auto a = std::make_shared<Args>();
  cmd->add_option("--track", a->track, "track result JSON (from `gtforge aruco track`)")->required();
  cmd->add_option("--objects", a->objects, "objects on the board (JSON, see below)")->required();
  cmd->add_option("-o,--output", a->output, "BOP dataset folder to write")->required();
  cmd->add_option("--depth", a->depth, "folder of captured uint16 depth PNGs named like the colour frames");
  cmd->add_option("--depth-scale", a->depth_scale, "mm per depth PNG unit (default 1)")->check(CLI::PositiveNumber);
  cmd->add_option("--delta-mm", a->delta_mm, "visibility tolerance against captured depth in mm (default 15)")
      ->check(CLI::NonNegativeNumber);
  cmd->add_option("--split", a->split, "BOP split folder (default train_real)");
  cmd->add_option("--scene-id", a->scene_id, "BOP scene id (default 0)")->check(CLI::NonNegativeNumber);
  cmd->add_option("-j,--threads", a->threads, "worker threads (default: all cores)")->check(CLI::PositiveNumber);
  cmd->add_flag("--overwrite", a->overwrite, "replace a dataset gtforge wrote in OUT");
  cmd->add_flag("-q,--quiet", a->quiet, "no progress");
  cmd->callback([a, &exit_code] {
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
    Progress progress("label", static_cast<long long>(accepted.size()), a->quiet);
    for (int i : accepted) {
      const Rigid3& cam_from_board = *track.frames[i].cam_from_board;
      // Colour: the captured bytes when they can stay as they are, else an undistorted PNG.
      const std::string ext = sequence.is_video() ? "" : LowerExtension(sequence.Path(i));
      if (!distorted && (ext == ".png" || ext == ".jpg")) {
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
    std::printf("labelled %zu of %zu frames x %zu objects into %s (scene %d, split %s)\n", accepted.size(),
                track.frames.size(), objects.meshes.size(), a->output.c_str(), a->scene_id, a->split.c_str());
    for (size_t i = 0; i < track.frames.size(); ++i) {
      const FrameTrack& t = track.frames[i];
      if (!t.accepted())
        std::printf("  left out frame %zu (%s): %s: %s\n", i, t.image.c_str(), TrackVerdictName(t.verdict), t.reason.c_str());
    }
    exit_code = 0;
  });
}

}  // namespace gtforge
