#include "tools/pipelines/dataset_generator.h"

#include <chrono>
#include <cmath>
#include <fstream>
#include <functional>
#include <map>
#include <memory>
#include <stdexcept>

#include "annotate/camera_views.h"
#include "annotate/gt_info.h"
#include "annotate/model_info.h"
#include "annotate/placement.h"
#include "annotate/test_targets.h"
#include "formats/atomic_file.h"
#include "formats/bop_io.h"
#include "formats/dataset_paths.h"
#include "formats/image_io.h"
#include "formats/mesh_io.h"
#include "formats/output_folder.h"
#include "formats/ply_writer.h"
#include "formats/shard_record.h"
#include "formats/sixd_io.h"
#include "libdata/parallel.h"
#include "libdata/random.h"
#include "render/denoise.h"
#include "render/sensor_noise.h"
#include "tools/pipelines/frame_files.h"
#include "tools/pipelines/frame_writer.h"

namespace gtforge {

namespace fs = std::filesystem;

namespace {

constexpr char kPartialDir[] = ".gtforge_partial";
constexpr uint64_t kPlacementStream = 0x91ACE, kCameraStream = 0xCA3E7A, kFrameStream = 0xF7A3E;

Image8 ToRgb(const Image8& img) {
  if (img.channels == 3) return img;
  Image8 rgb(img.width, img.height, 3);
  for (int y = 0; y < img.height; ++y)
    for (int x = 0; x < img.width; ++x)
      for (int k = 0; k < 3; ++k) rgb.at(x, y, k) = img.at(x, y, img.channels == 1 ? 0 : k);
  return rgb;
}

// A fingerprint of everything that determines the output, so --resume refuses a changed job.
std::string RunFingerprint(const SceneSpec& spec, const GeneratorOptions& o) {
  std::string s = ReadFileBytes(spec.source);
  s += "|layout=" + std::to_string(static_cast<int>(o.layout)) + "|rgb=" + RgbExtension(o.rgb_format);
  if (!o.fingerprint_extra.empty()) s += "|" + o.fingerprint_extra;
  return JobFingerprint(s);
}

}  // namespace


DatasetGenerator::DatasetGenerator(SceneSpec spec) : spec_(std::move(spec)), library_({}) {
  std::map<int, size_t> model_index;
  for (size_t i = 0; i < spec_.models.size(); ++i) {
    const ModelSpec& m = spec_.models[i];
    if (!model_index.emplace(m.obj_id, i).second)
      throw std::runtime_error(spec_.source + ": models: duplicate obj_id " + std::to_string(m.obj_id));
    const TriangleMesh mesh = LoadMesh(m.path, m.scale);
    // Explicit poses refer to the file's frame: move them onto the centred model.
    for (ObjectPose& o : spec_.objects) {
      if (o.obj_id == m.obj_id) o.world_from_model = o.world_from_model * CentringOffset(mesh);
    }
    models_.push_back(Centred(mesh));
  }
  for (const DistractorSpec& d : spec_.distractors) distractors_.push_back(LoadMesh(d.path, d.scale));
  for (const std::string& path : spec_.background.images) backgrounds_.push_back(ToRgb(ReadPng8(path)));
  std::vector<TriangleMesh> all = models_;
  all.insert(all.end(), distractors_.begin(), distractors_.end());
  TriangleMesh plane = MakePlane(static_cast<float>(spec_.support.size.x()),
                                 static_cast<float>(spec_.support.size.y()));
  plane.name = spec_.source + ": support plane";
  plane.base_color = spec_.support.color;
  if (!spec_.support.texture.empty()) plane.texture = ToRgb(ReadPng8(spec_.support.texture));
  all.push_back(std::move(plane));
  library_ = MeshLibrary(std::move(all));
  if (spec_.render.mode == RenderMode::kPath) path_ = std::make_shared<PathRenderSetup>(MakePathRenderSetup(spec_));
}

ScenePlan DatasetGenerator::PlanScene(int scene_id) const {
  ScenePlan plan;
  plan.scene_id = scene_id;
  std::vector<const TriangleMesh*> models, distractors;
  for (const auto& m : models_) models.push_back(&m);
  for (const auto& d : distractors_) distractors.push_back(&d);
  Random placement_rng = Random::For({spec_.seed, static_cast<uint64_t>(scene_id), kPlacementStream});
  const std::vector<SceneObject> objects = PlaceScene(spec_, models, distractors, placement_rng);
  std::map<int, int> mesh_of_obj;
  for (size_t i = 0; i < spec_.models.size(); ++i) mesh_of_obj[spec_.models[i].obj_id] = static_cast<int>(i);
  for (const SceneObject& o : objects) {
    const int mesh = o.obj_id > 0 ? mesh_of_obj.at(o.obj_id)
                                  : static_cast<int>(models_.size()) + o.distractor;
    if (o.obj_id > 0) {
      plan.annotated.push_back(static_cast<int>(plan.instances.size()));
      plan.obj_ids.push_back(o.obj_id);
    }
    plan.instances.push_back({mesh, o.world_from_model});
  }
  if (spec_.has_support && spec_.support.visible)
    plan.instances.push_back({library_.size() - 1, Rigid3()});
  Random camera_rng = Random::For({spec_.seed, static_cast<uint64_t>(scene_id), kCameraStream});
  plan.cam_from_world = CameraViews(spec_.cameras, spec_.frames_per_scene, camera_rng);
  return plan;
}

RenderOptions DatasetGenerator::FrameRenderOptions(int scene_id, int im_id, int threads) const {
  RenderOptions o;
  o.threads = threads;
  o.rgb = true;
  o.normals = spec_.render.normals;
  o.supersample = spec_.render.supersample;
  for (const LightSpec& l : spec_.lights) o.lights.push_back({l.position, l.intensity});
  o.ambient = spec_.ambient;
  o.background = spec_.background.color;
  if (!backgrounds_.empty()) {
    Random rng = Random::For({spec_.seed, static_cast<uint64_t>(scene_id),
                              static_cast<uint64_t>(im_id), kFrameStream});
    o.background_image = &backgrounds_[rng.Below(backgrounds_.size())];
  }
  return o;
}

FrameCamera DatasetGenerator::Camera(const ScenePlan& plan, int im_id) const {
  return {spec_.camera.K(), spec_.depth_scale, plan.cam_from_world.at(im_id)};
}

std::vector<GtPose> DatasetGenerator::Poses(const ScenePlan& plan, int im_id) const {
  std::vector<GtPose> gt;
  for (size_t g = 0; g < plan.annotated.size(); ++g) {
    gt.push_back({plan.obj_ids[g],
                  plan.cam_from_world.at(im_id) * plan.instances[plan.annotated[g]].world_from_model});
  }
  return gt;
}

FrameBuffers DatasetGenerator::RenderImages(const ScenePlan& plan, const RayScene& scene, int im_id,
                                            int threads) const {
  RenderOptions o = FrameRenderOptions(plan.scene_id, im_id, threads);
  if (!path_) return RenderFrame(scene, spec_.camera, plan.cam_from_world.at(im_id), o);
  o.rgb = false;  // mode "path": the exact pass for depth and instances, RGB from the path tracer
  FrameBuffers b = RenderFrame(scene, spec_.camera, plan.cam_from_world.at(im_id), o);
  PathTraceResult r = PathTraceRgb(plan, scene, im_id, threads, o.background_image);
  b.rgb_noise = r.noise;
  const SensorNoise sensor{spec_.render.noise_read, spec_.render.noise_shot};
  if (spec_.render.denoise || sensor.enabled()) {  // the sensor's noise on the (denoised) image
    ImageF linear = spec_.render.denoise ? DenoiseATrous(r.radiance, r.albedo, r.normal, b.depth) : r.radiance;
    AddSensorNoise(linear, sensor, spec_.seed, static_cast<uint64_t>(plan.scene_id), static_cast<uint64_t>(im_id),
                   threads);
    if (spec_.render.denoise) b.rgb_noisy = std::move(r.rgb);
    r.rgb = EncodeSrgb8(linear);
  }
  b.rgb = std::move(r.rgb);
  return b;
}

PathTraceResult DatasetGenerator::PathTraceRgb(const ScenePlan& plan, const RayScene& scene, int im_id,
                                               int threads, const Image8* background_image) const {
  const EnvironmentSpec& env = spec_.render.environment;
  const Environment environment = SceneEnvironment(env, path_->environment, DrawEnvironment(env, spec_.seed, plan.scene_id));
  PathTraceOptions o = MakePathOptions(spec_, *path_, environment, plan.scene_id, im_id, threads);
  std::vector<const TriangleMesh*> meshes;
  for (int i = 0; i < library_.size(); ++i) meshes.push_back(&library_.mesh(i));
  o.materials = ResolveMaterials(plan.instances, meshes, MaterialSpecsByMesh(spec_), spec_.seed, plan.scene_id);
  o.background_image = background_image;
  return PathTraceFrame(scene, spec_.camera, plan.cam_from_world.at(im_id), o);
}

void DatasetGenerator::LogSceneDraws(int scene_id, ProgressReporter& reporter) const {
  const EnvironmentSpec& env = spec_.render.environment;
  std::string line = EnvironmentRandomised(env) ? DescribeEnvironmentDraw(env, DrawEnvironment(env, spec_.seed, scene_id)) : "";
  const std::string lights = DescribeLightDraws(spec_, scene_id);
  if (!lights.empty()) line += (line.empty() ? "" : ", ") + lights;
  if (!line.empty()) reporter.Note("scene " + std::to_string(scene_id) + ": " + line);
}

SceneRays::SceneRays(const MeshLibrary& library, const ScenePlan& plan) : all(library, plan.instances) {
  for (const int inst : plan.annotated) alone.push_back(all.Only(inst));
}

RenderedFrame DatasetGenerator::Render(const ScenePlan& plan, const SceneRays& rays, int im_id,
                                       int threads) const {
  RenderedFrame f;
  const Rigid3& cam_from_world = plan.cam_from_world.at(im_id);
  f.buffers = RenderImages(plan, rays.all, im_id, threads);
  f.camera = Camera(plan, im_id);
  f.gt = Poses(plan, im_id);
  for (size_t g = 0; g < plan.annotated.size(); ++g) {
    Silhouette full = RenderSilhouette(rays.alone.at(g), spec_.camera, cam_from_world, threads, &f.buffers.instance);
    Image8 visible = VisibleMask(f.buffers.instance, plan.annotated[g]);
    f.gt_info.push_back(ComputeGtInfo(full, visible, f.buffers.depth));
    f.masks.push_back(std::move(full.mask));
    f.masks_visib.push_back(std::move(visible));
  }
  return f;
}

void DatasetGenerator::AddFrame(const ScenePlan& plan, int im, std::vector<GtInfo> gt_info, BopScene& bop,
                                std::vector<TestTarget>& targets) const {
  std::vector<GtPose> gt = Poses(plan, im);
  for (const TestTarget& t : TestTargetsOfImage(plan.scene_id, im, gt, gt_info)) targets.push_back(t);
  bop.camera[im] = Camera(plan, im);
  bop.gt[im] = std::move(gt);
  bop.gt_info[im] = std::move(gt_info);
}

GenerationSummary DatasetGenerator::Run(const GeneratorOptions& o, ProgressReporter& reporter) const {
  const auto start = std::chrono::steady_clock::now();
  // Every scene is planned before anything is written, so a spec that cannot be placed fails
  // without output.
  std::vector<ScenePlan> plans;
  const std::vector<int> scene_ids = ShardScenes(spec_.num_scenes, o.shard.value_or(Shard{}));
  for (int s : scene_ids) plans.push_back(PlanScene(s));
  // The dataset is built in a staging folder beside OUT that survives a kill (--resume
  // continues it) and replaces OUT only when complete.
  StagedFolder out(o.shard ? PrepareShardFolder(o.output, *o.shard) : o.output,
                   {o.overwrite, /*resumable=*/true, o.resume});
  const fs::path partial = out.path() / kPartialDir;
  const fs::path fingerprint_file = partial / "run.txt";
  if (out.resumed() && (!fs::exists(fingerprint_file) || ReadFileBytes(fingerprint_file) != RunFingerprint(spec_, o)))
    throw std::runtime_error(o.output.string() + ": --resume: the spec or layout changed since the interrupted run "
                             "(its partial output is " + out.path().string() + "); use --overwrite to start again");
  WriteFileAtomic(fingerprint_file, RunFingerprint(spec_, o));
  if (out.resumed()) RemoveStaleTempFiles(out.path());  // of writes a kill cut short
  const DatasetPaths paths(out.path(), o.layout);
  GenerationSummary summary;
  ProgressTask progress(reporter, "render", static_cast<long long>(plans.size()) * spec_.frames_per_scene);
  std::vector<TestTarget> targets;
  int written = 0;  // frames of this run whose files and record are written (writer thread only)
  auto frame_written = [&] {
    progress.Advance();
    if (o.stop_after_frames >= 0 && ++written >= o.stop_after_frames) {
      std::fflush(nullptr);
      std::_Exit(75);
    }
  };
  // Encodes and writes frame i while frame i+1 renders; declared last, so that it stops first.
  FrameWriter writer(o.threads, /*queued=*/1);
  for (const ScenePlan& plan : plans) {
    const SceneRays rays(library_, plan);
    if (path_) LogSceneDraws(plan.scene_id, reporter);
    summary.triangles = std::max(summary.triangles, rays.all.triangle_count());
    auto bop = std::make_shared<BopScene>();
    bop->scene_id = plan.scene_id;
    const fs::path scene_dir = paths.SceneDir(spec_.split, plan.scene_id);
    for (int im = 0; im < spec_.frames_per_scene; ++im) {
      const fs::path record = partial / spec_.split / std::to_string(plan.scene_id) / (std::to_string(im) + ".json");
      std::vector<GtInfo> gt_info;
      if (out.resumed() && fs::exists(record)) {
        gt_info = std::move(ReadSceneGtInfo(record).at(im));
        ++summary.frames_resumed;
        progress.Advance();
      } else {
        auto f = std::make_shared<const RenderedFrame>(Render(plan, rays, im, o.threads));
        gt_info = f->gt_info;
        if (f->buffers.rgb_noise >= 0) summary.rgb_noise_max = std::max(summary.rgb_noise_max, f->buffers.rgb_noise);
        writer.Push({FrameImageFiles(paths, scene_dir, im, f, o.rgb_format, spec_.render, spec_.depth_scale),
                     [record, im, gt_info, &frame_written] {
                       WriteSceneGtInfo(record, {{im, gt_info}});  // the frame's scene_gt_info.json entry
                       frame_written();
                     }});
      }
      AddFrame(plan, im, std::move(gt_info), *bop, targets);
      summary.annotations += static_cast<int>(plan.annotated.size());
      ++summary.frames;
    }
    writer.Push({{}, [paths, scene_dir, bop] { WriteSceneFiles(paths, scene_dir, *bop); }});
    ++summary.scenes;
  }
  writer.Finish();
  progress.Finish();
  std::map<int, ModelInfo> infos;
  for (size_t i = 0; i < models_.size(); ++i) {
    const int obj_id = spec_.models[i].obj_id;
    infos[obj_id] = ComputeModelInfo(models_[i]);
    WritePly(paths.ModelPath(obj_id), models_[i], 1000.0);
  }
  WriteDatasetFiles(paths, BopCamera{spec_.camera, spec_.depth_scale}, infos, targets);
  fs::remove_all(partial);
  if (o.shard) {
    ShardRecord record;
    record.index = o.shard->index;
    record.count = o.shard->count;
    record.fingerprint = RunFingerprint(spec_, o);
    record.spec = spec_.source;
    record.layout = o.layout == DatasetLayout::kSixd ? "sixd" : "bop";
    record.rgb_format = RgbExtension(o.rgb_format);
    record.num_scenes = spec_.num_scenes;
    record.scenes = scene_ids;
    WriteShardRecord(out.path(), record);
  }
  if (o.before_commit) o.before_commit(out.path());
  out.Commit();
  summary.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return summary;
}

}  // namespace gtforge
