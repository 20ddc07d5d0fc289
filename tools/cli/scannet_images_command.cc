// gtforge scannet images: options and summary of tools/pipelines/scannet_images.h.
#include <cstdio>
#include <memory>

#include "libdata/parallel.h"
#include "tools/cli/cli.h"
#include "tools/cli/progress_bar.h"
#include "tools/cli/scannet_scan_list.h"
#include "tools/pipelines/scannet_images.h"

namespace gtforge {

void AddScannetImagesCommand(CLI::App& scannet, int& exit_code) {
  auto* cmd = scannet.add_subcommand(
      "images", "Scan .sens streams -> posed images (mmdet3d / ImVoxelNet layout) with a JSON index per scene.");
  cmd->footer(
      "Each SCAN_DIR is a raw ScanNet scan folder named after its scene holding {scene}.sens (v4, jpeg colour,\n"
      "zlib depth) and {scene}.txt (its axisAlignment goes into the index; the identity, with a note, when absent).\n"
      "Output, per scene (the files of mmdet3d's data/scannet/extract_posed_images.py, which ImVoxelNet reads):\n"
      "  OUT/{scene}/{i:05d}.jpg    colour frame i, the .sens JPEG bytes as stored (not re-encoded)\n"
      "  OUT/{scene}/{i:05d}.txt    its camera_to_world 4x4 (world_from_cam, metres), rows of \"%f %f %f %f\"\n"
      "  OUT/{scene}/intrinsic.txt  the 4x4 colour intrinsic (K in the top-left 3x3), same text format\n"
      "  OUT/{scene}/{i:05d}.png    with --depth: 16-bit depth as stored (depth / depth_shift = metres)\n"
      "  OUT/{scene}/index.json     scene, sens, sens_frames, invalid_poses, selection, color/depth size,\n"
      "                             depth_shift, intrinsic_color, intrinsic_depth, axis_align_matrix (16 numbers,\n"
      "                             row-major), axis_align_note, images: [{image, pose, depth, sens_frame,\n"
      "                             timestamp_color, timestamp_depth, camera_to_world, world_to_camera}]\n"
      "Frames i = 0, 1, ... are the chosen frames in .sens order; sens_frame is the index in the .sens file.\n"
      "Frames with an invalid pose (any non-finite entry; ScanNet writes -inf) are dropped and counted.\n"
      "--frames N --seed S: a seeded random subset of N of the valid frames (all when fewer; 0 = all), drawn\n"
      "from (seed, scene) -- mmdet3d's unseeded --max-images-per-scene 300 made reproducible.\n"
      "--every K: the valid frames whose .sens index is a multiple of K.\n"
      "An existing OUT/{scene} is an error; --overwrite replaces the whole folder if gtforge wrote it. Bad input\n"
      "writes nothing.\n"
      "Example:\n"
      "  gtforge scannet images /data/scannet/scans/scene0000_00 -o posed_images --frames 300 --seed 0\n"
      "  gtforge scannet images --scans-root /data/scannet/scans --split scannetv2_val.txt -o posed_images --every 20\n"
      "  gtforge scannet images --scans-root /data/scannet/scans --split scannetv2_train.txt -o posed --shard 0/4\n"
      "Exit codes: 0 ok, 1 bad input (nothing is written), 2 usage error.");
  struct Args {
    ScannetScanArgs scans;
    std::string output, shard;
    ScannetFrameRule rule;
    bool depth = false, overwrite = false, quiet = false, decode_jpeg = false;
    int threads = DefaultThreadCount();
  };
  auto args = std::make_shared<Args>();
  AddScannetScanOptions(cmd, args->scans);
  cmd->add_option("-o,--output", args->output, "output folder (mmdet3d: data/scannet/posed_images)")->required();
  auto* frames = cmd->add_option("--frames", args->rule.frames, "frames per scene, a seeded subset (default 300; 0 = all)");
  auto* seed = cmd->add_option("--seed", args->rule.seed, "seed of the --frames subset (default 0)");
  cmd->add_option("--every", args->rule.every, "every K-th .sens frame instead of a subset")
      ->check(CLI::PositiveNumber)
      ->excludes(frames)
      ->excludes(seed);
  cmd->add_flag("--decode-jpeg", args->decode_jpeg,
                "decode every exported JPEG fully, any libjpeg warning an error (default: check each JPEG's "
                "marker structure through to EOI, which catches truncation but not damaged pixel data)");
  cmd->add_flag("--depth", args->depth, "also write {i:05d}.png depth (uint16, depth_shift units)");
  cmd->add_option("-j,--threads", args->threads, "worker threads (default: all cores)")->check(CLI::PositiveNumber);
  cmd->add_flag("--overwrite", args->overwrite, "replace scene folders gtforge wrote");
  AddScannetShardOption(cmd, args->shard);
  cmd->add_flag("-q,--quiet", args->quiet, "no progress");
  cmd->callback([args, &exit_code] {
    const Args& a = *args;
    ScannetImagesOptions o;
    if (!a.shard.empty()) {
      o.shard = ParseShard(a.shard);
      o.rerun_command = "gtforge scannet images " + ScannetScanArgsText(a.scans) +
                        (a.rule.every > 0 ? " --every " + std::to_string(a.rule.every)
                                          : " --frames " + std::to_string(a.rule.frames) + " --seed " +
                                                std::to_string(a.rule.seed)) +
                        (a.depth ? " --depth" : "") + (a.decode_jpeg ? " --decode-jpeg" : "");
    }
    o.scans = ResolveScannetScans("scannet images", a.scans);
    o.output = a.output;
    o.rule = a.rule;
    o.depth = a.depth;
    o.decode_jpeg = a.decode_jpeg;
    o.threads = a.threads;
    o.overwrite = a.overwrite;
    ProgressBar progress("scannet images", a.quiet);
    const std::vector<ScannetImagesScene> scenes = RunScannetImages(o, progress);

    uint64_t invalid = 0;
    size_t images = 0;
    for (const ScannetImagesScene& p : scenes) {
      invalid += p.invalid_poses;
      images += p.images;
    }
    const std::string written = o.shard ? "shard " + ShardText(*o.shard) + " into " + ShardFolder(o.output, *o.shard).string()
                                        : a.output;
    std::printf("wrote %s: %zu scene(s), %zu image(s)%s; %llu frame(s) with invalid poses dropped\n",
                written.c_str(), scenes.size(), images, a.depth ? " with depth" : "",
                static_cast<unsigned long long>(invalid));
    for (const ScannetImagesScene& p : scenes)
      if (p.invalid_poses > 0)
        std::printf("  %s: %llu of %llu frames have invalid poses\n", p.scene.c_str(),
                    static_cast<unsigned long long>(p.invalid_poses),
                    static_cast<unsigned long long>(p.sens_frames));
    exit_code = 0;
  });
}

}  // namespace gtforge
