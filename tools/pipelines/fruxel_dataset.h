// gtforge fruxel DATASET: fruxel volumes for every frame of a BOP dataset (DESIGN.md §3.1, §3.2).
//
// Input: camera.json (image size), models/obj_{id:06d}.ply (mm, loaded at scale 0.001),
// every {split}/{scene_id}/ folder with scene_camera.json (cam_K per frame) and scene_gt.json
// (cam_from_model poses; the scene is built in the camera frame, camera at the origin).
// Output (either or both):
// - scene folders: {scene}/fruxel/{im_id:06d}.npy, shape (H, W, D), '|u1' for occupancy and
//   fractions, '<u2' for instance (gt_id + 1) and class (obj_id) labels; {scene}/scene_fruxel.json
//   with the grid parameters; with npz, fruxel/{im_id:06d}.npz instead (a zip with one deflated
//   member 'fruxel.npy': numpy.load(f)['fruxel']).
// - Z-GAN layout in zgan_dir: ColorImages/<name>.<png|jpg> (the frame's rgb file, copied) and
//   FruxelModels/<name>.npy ('|u1', 0/1 occupancy, shape (H, W, D)); <name> is
//   {split}_{scene_id:06d}_{im_id:06d}.
// Everything is read and checked before the first file is written: camera, scenes, models
// (meshes that do not bound a volume are errors naming the file unless open_mesh_drop), every
// frame's grid (a downsample that does not divide the image size, near >= far, slices = 0),
// rgb files for Z-GAN, and existing outputs (refused without overwrite, and with it unless
// gtforge wrote them). Outputs are staged and swapped in at the end (formats/output_folder.h).
#pragma once

#include <filesystem>
#include <optional>
#include <string>

#include "render/fruxel_slicer.h"
#include "tools/pipelines/dataset_generator.h"
#include "tools/pipelines/progress.h"
#include "tools/pipelines/shards.h"

namespace gtforge {

struct FruxelDatasetOptions {
  std::filesystem::path dataset;
  double z_near = 0.3, z_far = 1.5;
  int slices = 128, downsample = 4;
  FruxelOptions slicer;               // rule, z test, labels, threads (instance_labels set per frame)
  bool scene_output = true;           // fruxel/ + scene_fruxel.json in the scene folders
  std::filesystem::path zgan_dir;     // empty: no Z-GAN layout
  bool overwrite = false;
  bool open_mesh_drop = false;        // slice open meshes anyway (unclosed intervals dropped)
  bool npz = false;                   // scene output as .npz (deflate) instead of .npy
  // Only the scenes at indices i mod N == I of the sorted ({split}, {scene}) list. Tasks of one
  // job write disjoint scene folders of the same dataset and take turns at its manifest, so the
  // dataset after all N is the unsharded run's; no merge step. Not with a Z-GAN folder.
  std::optional<Shard> shard;
};

struct FruxelDatasetSummary {
  int scenes = 0, frames = 0;
  long long rays = 0, unbalanced_rays = 0;
  double seconds = 0;
};

// Runs the whole dataset; throws std::runtime_error (a bad input file) or UsageError (an option the
// dataset cannot take), one line naming the file or option, before anything is written.
FruxelDatasetSummary RunFruxelDataset(const FruxelDatasetOptions& options,
                                      ProgressReporter& progress = SilentProgress());

// The grid for `image` (near, far, slices, downsample dividing the image size) and the slicer
// options (samples in [1, 16], fraction only with supersampled occupancy), without touching any
// file; throws UsageError naming the parameter. RunFruxelDataset checks them too.
void CheckFruxelDatasetOptions(const FruxelDatasetOptions& options, const PinholeCamera& image);

// Refuses (std::runtime_error) a Z-GAN folder whose FruxelModels/ or ColorImages/ may not be
// replaced (exists without overwrite, or holds files gtforge did not write); RunFruxelDataset
// checks it too. For callers that must know before other work (render --fruxel).
void CheckFruxelZganOutput(const FruxelDatasetOptions& options);

// For `render --fruxel`, before anything is rendered: the pass's options against the spec's
// camera (UsageError prefixed "--fruxel: "), the Z-GAN folder, and that every model of
// the spec bounds a volume (unless open_mesh_drop), naming the model file.
void CheckFruxelPassOfRender(const FruxelDatasetOptions& options, const DatasetGenerator& generator);

// The parameter names used on the command line and in scene_fruxel.json.
const char* LabelsName(FruxelLabels labels);

// Every option that shapes the volumes and files, as one line (for render --fruxel's fingerprint:
// --resume and merge must not join volumes made with other parameters).
std::string FruxelOptionsText(const FruxelDatasetOptions& options);

}  // namespace gtforge
