// `gtforge render`: a scene spec in, a complete BOP (or SIXD 2017) dataset out.
//
// Models are re-centred at their 3D bbox centre (BOP requires models/obj_*.ply with the origin
// there): every pose in scene_gt refers to the centred model, and explicit poses given in the
// spec for the file's frame are converted (world_from_centred = world_from_file * T(centre)).
//
// Outputs are deterministic (byte-identical for any thread count) and staged (DESIGN.md §2):
// the dataset is built in .{OUT}.gtforge-partial/ beside OUT; each frame's images are written
// first, then a small record of its gt_info under its .gtforge_partial/; scene JSON files are
// (re)written when a scene completes; dataset-wide files, the removal of the records and the
// swap into OUT end the run. --resume reopens the partial folder and skips the frames that have
// a record.
#pragma once

#include <filesystem>
#include <functional>
#include <optional>
#include <string>
#include <vector>

#include "formats/dataset_paths.h"
#include "libdata/bop.h"
#include "libdata/mesh.h"
#include "libdata/scene_spec.h"
#include "render/ray_scene.h"
#include "render/renderer.h"
#include "tools/pipelines/path_setup.h"
#include "tools/pipelines/progress.h"
#include "tools/pipelines/shards.h"

namespace gtforge {

// How rgb/ images are stored: lossless PNG or JPEG at quality 95.
enum class RgbFormat { kPng, kJpg };
inline const char* RgbExtension(RgbFormat f) { return f == RgbFormat::kJpg ? "jpg" : "png"; }

struct GeneratorOptions {
  std::filesystem::path output;
  DatasetLayout layout = DatasetLayout::kBop;
  int threads = 1;
  bool resume = false;     // continue an interrupted run into the same folder
  bool overwrite = false;  // replace an existing gtforge dataset in `output`
  RgbFormat rgb_format = RgbFormat::kPng;
  int stop_after_frames = -1;      // testing aid: exit(75) after writing this many frames
  // Render only this shard's scenes into ShardFolder(output, shard) (tools/pipelines/shards.h);
  // `gtforge merge` joins the shards into `output`.
  std::optional<Shard> shard;
  // Options beyond spec, layout and rgb format that shape the output (render --fruxel's), in the
  // fingerprint that --resume and merge compare.
  std::string fingerprint_extra;
  // Runs on the complete dataset in its staging folder, before it replaces `output` (the
  // render --fruxel pass): a failure there leaves the previous output untouched.
  std::function<void(const std::filesystem::path& staged_dataset)> before_commit;
};

struct GenerationSummary {
  int scenes = 0, frames = 0, frames_resumed = 0, annotations = 0;
  size_t triangles = 0;  // in the largest scene, support plane included
  double rgb_noise_max = -1;  // render mode "path": the largest PathTraceResult::noise of a frame
  double seconds = 0;
};

// One scene drawn from the spec: its objects and its cameras.
struct ScenePlan {
  int scene_id = 0;
  std::vector<MeshInstance> instances;  // all objects, distractors, then the support plane
  std::vector<int> annotated;           // instance index of each scene_gt entry (gt_id order)
  std::vector<int> obj_ids;             // obj_id of each scene_gt entry
  std::vector<Rigid3> cam_from_world;   // per frame (im_id = index)
};

// The Embree scenes of one planned scene, built once for all of its frames: every instance, and
// each annotated object alone (its unoccluded silhouette: mask/ and gt_info).
struct SceneRays {
  SceneRays(const MeshLibrary& library, const ScenePlan& plan);
  RayScene all;
  std::vector<RayScene> alone;  // per scene_gt entry (gt_id order)
};

struct RenderedFrame {
  FrameBuffers buffers;
  FrameCamera camera;
  std::vector<GtPose> gt;
  std::vector<GtInfo> gt_info;
  std::vector<Image8> masks, masks_visib;  // 0/1, one per gt entry
};

class DatasetGenerator {
 public:
  // Loads and checks every input (meshes, textures, background images); throws on bad input.
  explicit DatasetGenerator(SceneSpec spec);
  const SceneSpec& spec() const { return spec_; }
  const MeshLibrary& library() const { return library_; }
  // Deterministic in (seed, scene_id).
  ScenePlan PlanScene(int scene_id) const;
  RenderedFrame Render(const ScenePlan& plan, const SceneRays& rays, int im_id, int threads) const;
  // Only the frame's images (depth, instance, RGB and the spec's extras): no masks, no gt_info.
  FrameBuffers RenderImages(const ScenePlan& plan, const RayScene& scene, int im_id, int threads) const;
  // Render mode "path": the frame's path-traced RGB (the spec's materials, lights, environment).
  PathTraceResult PathTraceRgb(const ScenePlan& plan, const RayScene& scene, int im_id, int threads,
                               const Image8* background_image = nullptr) const;
  // The whole job.
  GenerationSummary Run(const GeneratorOptions& options, ProgressReporter& progress = SilentProgress()) const;
  // scene_camera and scene_gt entries of a frame (no rendering needed).
  FrameCamera Camera(const ScenePlan& plan, int im_id) const;
  std::vector<GtPose> Poses(const ScenePlan& plan, int im_id) const;
  // Adds a frame's scene_camera, scene_gt and scene_gt_info entries and its test targets.
  void AddFrame(const ScenePlan& plan, int im_id, std::vector<GtInfo> gt_info, BopScene& scene,
                std::vector<TestTarget>& targets) const;

 private:
  RenderOptions FrameRenderOptions(int scene_id, int im_id, int threads) const;
  // Mode "path": the scene's environment and light draws as one line of the render log.
  void LogSceneDraws(int scene_id, ProgressReporter& reporter) const;
  SceneSpec spec_;
  std::vector<TriangleMesh> models_;       // centred, parallel to spec_.models
  std::vector<TriangleMesh> distractors_;  // parallel to spec_.distractors
  std::vector<Image8> backgrounds_;
  MeshLibrary library_;                    // models, distractors, support plane
  std::shared_ptr<const PathRenderSetup> path_;  // render mode "path" only
};

}  // namespace gtforge
