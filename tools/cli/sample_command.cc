// gtforge sample: options and summary of tools/pipelines/sample_export.h.
#include <cstdio>
#include <memory>

#include "libdata/parallel.h"
#include "tools/cli/cli.h"
#include "tools/cli/progress_bar.h"
#include "tools/pipelines/sample_export.h"

namespace gtforge {

void AddSampleCommand(CLI::App& app, int& exit_code) {
  auto* cmd = app.add_subcommand(
      "sample", "Write training samples (ImVoxelNet, pose, fruxel) of a dataset as npy + a JSON index (and PNG sheets with --show).");
  cmd->footer(
      "DATASET for --encoder imvoxelnet: a folder of ScanNet posed-image scenes, as `gtforge scannet images`\n"
      "writes them (index.json per scene) or mmdet3d's posed_images (intrinsic.txt + {i:05d}.jpg/.txt; needs\n"
      "--boxes from `scannet export --layout mmdet3d` for its {scene}_axis_align_matrix.npy).\n"
      "--encoder imvoxelnet (ImVoxelNet / ImVoxelENet, DESIGN.md 4.7), per sample (one scene, --views drawn as\n"
      "MultiViewPipeline does, from (seed, epoch, index)):\n"
      "  images (n,480,640,3) u8 resized as ImVoxelNet (fit 640x480 keeping the ratio, zero pad), view_ids,\n"
      "  img_shape, ori_shape, intrinsic (4,4), extrinsic (n,4,4) = inv(axis_align @ camera_to_world),\n"
      "  projection (n,3,4) = intrinsic scaled to the stride-4 feature map @ extrinsic[:3], feature_size (H',W'),\n"
      "  points (3,Nx,Ny,Nz) = get_points (origin - n/2*s + i*s), pixel (n,Nx,Ny,Nz) i4 = v*W'+u of the feature\n"
      "  each voxel takes (round half to even, -1 invalid), valid_count (Nx,Ny,Nz) i4, rays (seed 000 4.3: --rays\n"
      "  of the (view, feature pixel) rays meeting >= 2 voxels, a ray meeting the voxels whose grid point\n"
      "  back-projects to its pixel): ray_view, ray_uv, ray_voxels_met, ray_voxel (first, last by depth), ray_ijk,\n"
      "  ray_xyz; boxes (M,6) f4 aligned cx,cy,cz,dx,dy,dz and labels (M) i4 class 0..17 (with --boxes).\n"
      "Output: OUT/{k:06d}/{array}.npy, OUT/index.json (arrays with dtype and shape per sample); --show adds\n"
      "OUT/show/{k:06d}_rays.png (rays on the views: own rays yellow, other views' rays as segments from first\n"
      "voxel, green, to last voxel, red) and {k:06d}_valid.png (valid-view counts per z slice, box footprints).\n"
      "Samples: every scene in the epoch's shuffled order, or the dataset indices given with --index.\n"
      "--encoder pose and --encoder fruxel read a BOP or SIXD 2017 dataset (DATASET/camera.json or camera.yml);\n"
      "one sample per annotated frame (scenes in split and id order), augmented from (seed, epoch, index):\n"
      "  --flip P (horizontal flip: the scene is mirrored, poses and model points with it; K keeps fx > 0),\n"
      "  --scale LO,HI and --shift F (zoom / shift with K updated; pose only), --jitter B,C,S (colour).\n"
      "--encoder pose (libdata/pose_encoder.h): per visible object a --crop-size square crop around its visible\n"
      "  box (side --padding x the box): rgb (N,S,S,3) u8, mask_visib (N,S,S) u8 (mask too with --full-masks,\n"
      "  depth (N,S,S) f4 mm with --depth),\n"
      "  K (N,3,3) the crop's camera, crop_from_image (N,2,3), box / box_image (N,4) x,y,w,h, pose (N,3,4)\n"
      "  [R|t] metres, obj_id, gt_id, visib_fract, model_points (N,--points,3) metres, keypoints_3d (N,K,3)\n"
      "  when models/keypoints.json exists (`gtforge keypoints DATASET`), frame_K, image_size.\n"
      "--encoder fruxel (libdata/fruxel_encoder.h; needs `gtforge fruxel DATASET` first): image (H,W,3) u8,\n"
      "  fruxel (H',W',D) u1 occupancy (--fruxel-target labels: u2 labels as written), front_depth (H',W'),\n"
      "  K, fruxel_K (the column grid's camera), fruxel_range (z_near, z_far, slice thickness).\n"
      "  --show writes {k:06d}_crops.png (crops, boxes, projected model points) or {k:06d}_fruxel.png (slices).\n"
      "Examples:\n"
      "  gtforge scannet images scans/scene0000_00 -o posed --frames 100\n"
      "  gtforge scannet export scans/scene0000_00 -o boxes --layout mmdet3d\n"
      "  gtforge sample posed --boxes boxes --encoder imvoxelnet -o samples --show\n"
      "  gtforge sample bop_dataset --encoder pose --flip 0.5 --jitter 0.2,0.2,0.2 -o pose_samples --show\n"
      "  gtforge fruxel bop_dataset && gtforge sample bop_dataset --encoder fruxel -o fruxel_samples --show\n"
      "Exit codes: 0 ok, 1 bad input (nothing is written), 2 usage error.");
  struct Args {
    SampleExportOptions o;
    std::string dataset, boxes, output, encoder = "imvoxelnet", fruxel_target = "occupancy";
    std::vector<std::string> splits;
    std::vector<double> scale{1, 1}, jitter{0, 0, 0};
    std::vector<int> voxels{40, 40, 16};
    std::vector<float> voxel_size{0.16f}, origin{0.0f, 0.0f, 0.5f};
    std::vector<size_t> index;
    bool quiet = false;
  };
  auto args = std::make_shared<Args>();
  args->o.dataset.threads = DefaultThreadCount();
  cmd->add_option("dataset", args->dataset, "folder of posed-image scenes (imvoxelnet) or a BOP / SIXD dataset")->required();
  cmd->add_option("-o,--output", args->output, "output folder")->required();
  cmd->add_option("--encoder", args->encoder, "imvoxelnet (default), pose or fruxel")
      ->check(CLI::IsMember({"imvoxelnet", "pose", "fruxel"}));
  BopTrainingOptions& bop = args->o.bop;
  cmd->add_option("--splits", args->splits, "pose/fruxel: only these split folders (default: all)")->delimiter(',');
  cmd->add_option("--crop-size", bop.pose.crop_size, "pose: crop side in pixels (default 128)")->check(CLI::Range(1, 4096));
  cmd->add_option("--padding", bop.pose.padding, "pose: crop side / visible box side (default 1.5)")->check(CLI::Range(0.1, 100.0));
  cmd->add_option("--points", bop.pose.points, "pose: model points per object (default 1000)")->check(CLI::Range(1, 1000000));
  cmd->add_option("--min-pixels", bop.pose.min_pixels, "pose: visible pixels an object needs (default 1)")->check(CLI::NonNegativeNumber);
  cmd->add_flag("--full-masks", bop.full_masks, "pose: also crop the full silhouettes (mask/)");
  cmd->add_flag("--depth", bop.depth, "pose: also crop the depth images (depth (N,S,S) f4, mm)");
  cmd->add_flag("--need-keypoints", bop.need_keypoints, "pose: refuse a dataset without models/keypoints.json");
  cmd->add_option("--fruxel-target", args->fruxel_target, "fruxel: occupancy (default) or labels")
      ->check(CLI::IsMember({"occupancy", "labels"}));
  cmd->add_option("--flip", bop.augment.flip, "pose/fruxel: probability of a horizontal flip (default 0)")->check(CLI::Range(0.0, 1.0));
  cmd->add_option("--scale", args->scale, "pose: zoom range LO,HI (default 1,1)")->delimiter(',')->expected(2);
  cmd->add_option("--shift", bop.augment.shift, "pose: largest shift, a fraction of the image size (default 0)")->check(CLI::Range(0.0, 1.0));
  cmd->add_option("--jitter", args->jitter, "pose/fruxel: brightness,contrast,saturation strengths in [0,1] (default 0,0,0)")
      ->delimiter(',')->expected(3);
  cmd->add_option("--boxes", args->boxes, "`gtforge scannet export` folder with the scenes' boxes");
  cmd->add_option("--scenes", args->o.dataset.data.scenes, "only these scene folders (default: all)")->delimiter(',');
  cmd->add_option("--views", args->o.dataset.views, "views per sample (default 20)")->check(CLI::PositiveNumber);
  cmd->add_option("--voxels", args->voxels, "Nx,Ny,Nz (default 40,40,16)")->delimiter(',')->expected(3);
  cmd->add_option("--voxel-size", args->voxel_size, "s or sx,sy,sz in metres (default 0.16)")->delimiter(',');
  cmd->add_option("--origin", args->origin, "grid origin x,y,z (default 0,0,0.5)")->delimiter(',')->expected(3);
  cmd->add_option("--rays", args->o.dataset.encoder.rays, "rays per sample (default 1000; 0 = none)");
  cmd->add_option("--seed", args->o.dataset.seed, "seed of the epoch order, views and rays (default 0)");
  cmd->add_option("--epoch", args->o.epoch, "epoch (default 0)");
  cmd->add_option("--index", args->index, "dataset indices to write (default: all, in the epoch's order)")->delimiter(',');
  cmd->add_flag("--show", args->o.show, "also write PNG sheets of the targets");
  cmd->add_option("-j,--threads", args->o.dataset.threads, "image decoding threads (default: all cores)")
      ->check(CLI::PositiveNumber);
  cmd->add_flag("--overwrite", args->o.overwrite, "replace an output folder gtforge wrote");
  cmd->add_flag("-q,--quiet", args->quiet, "no progress");
  cmd->callback([args, &exit_code] {
    Args& a = *args;
    if (a.voxel_size.size() != 1 && a.voxel_size.size() != 3) throw UsageError("--voxel-size: give 1 or 3 numbers");
    SampleExportOptions o = a.o;
    o.encoder = a.encoder == "pose" ? SampleEncoder::kPose : a.encoder == "fruxel" ? SampleEncoder::kFruxel : SampleEncoder::kImVoxel;
    o.bop.data.root = a.dataset;
    o.bop.data.splits = a.splits;
    o.bop.seed = o.dataset.seed;
    o.bop.augment.scale_min = a.scale[0];
    o.bop.augment.scale_max = a.scale[1];
    o.bop.augment.brightness = a.jitter[0];
    o.bop.augment.contrast = a.jitter[1];
    o.bop.augment.saturation = a.jitter[2];
    if (a.fruxel_target == "labels") o.bop.fruxel.target = FruxelEncoderOptions::Target::kLabels;
    try {
      o.bop.augment.Check();
    } catch (const std::invalid_argument& e) {
      throw UsageError(e.what());
    }
    if (o.encoder == SampleEncoder::kFruxel && (a.scale[0] != 1 || a.scale[1] != 1 || o.bop.augment.shift != 0))
      throw UsageError("--scale / --shift: not with --encoder fruxel (they would resample the volume's columns; "
                       "--flip and --jitter keep fruxel targets exact)");
    o.dataset.data.images = a.dataset;
    o.dataset.data.boxes = a.boxes;
    o.output = a.output;
    o.indices = a.index;
    VoxelGridSpec& g = o.dataset.encoder.grid;
    for (int k = 0; k < 3; ++k) {
      g.n[k] = a.voxels[k];
      g.voxel_size[k] = a.voxel_size[a.voxel_size.size() == 1 ? 0 : k];
      g.origin[k] = a.origin[k];
    }
    try {
      g.Check();
    } catch (const std::invalid_argument& e) {
      throw UsageError(e.what());
    }
    ProgressBar progress("sample", a.quiet);
    const SampleExportResult r = RunSampleExport(o, progress);
    std::printf("wrote %s: %zu sample(s), %zu array(s)%s\n", a.output.c_str(), r.samples, r.arrays,
                r.sheets ? (", " + std::to_string(r.sheets) + " PNG sheet(s) in show/").c_str() : "");
    exit_code = 0;
  });
}

}  // namespace gtforge
