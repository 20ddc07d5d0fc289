#include "tools/pipelines/fruxel_dataset.h"

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <map>
#include <nlohmann/json.hpp>
#include <optional>
#include <stdexcept>

#include "annotate/mesh_closure.h"
#include "formats/atomic_file.h"
#include "formats/bop_io.h"
#include "formats/dataset_paths.h"
#include "formats/mesh_io.h"
#include "formats/npy.h"
#include "formats/npz.h"
#include "formats/output_folder.h"
#include "tools/pipelines/usage_error.h"

namespace gtforge {

namespace fs = std::filesystem;

namespace {

struct SceneJob {
  std::string split;
  fs::path dir;
  fs::path rel;  // dir relative to the dataset
  BopScene scene;
  std::map<int, FruxelGrid> grids;   // per im_id
  std::map<int, fs::path> rgb;       // per im_id, for Z-GAN
};

std::vector<fs::path> SortedDirs(const fs::path& dir) {
  std::vector<fs::path> out;
  for (const auto& e : fs::directory_iterator(dir))
    if (e.is_directory()) out.push_back(e.path());
  std::sort(out.begin(), out.end());
  return out;
}

std::vector<fs::path> ZganParts() { return {"FruxelModels", "ColorImages"}; }

std::vector<SceneJob> FindScenes(const FruxelDatasetOptions& o, const PinholeCamera& image) {
  std::vector<SceneJob> jobs;
  for (const fs::path& split : SortedDirs(o.dataset)) {
    if (split.filename() == "models") continue;
    for (const fs::path& dir : SortedDirs(split)) {
      if (!fs::exists(dir / "scene_gt.json") || !fs::exists(dir / "scene_camera.json")) continue;
      SceneJob job;
      job.split = split.filename().string();
      job.dir = dir;
      job.rel = dir.lexically_relative(o.dataset);
      job.scene = ReadBopSceneFolder(dir);
      for (const auto& [im_id, poses] : job.scene.gt) {
        const auto cam = job.scene.camera.find(im_id);
        if (cam == job.scene.camera.end())
          throw std::runtime_error((dir / "scene_camera.json").string() + ": no entry for im_id " +
                                   std::to_string(im_id) + " of scene_gt.json");
        FruxelGrid g;
        g.z_near = o.z_near;
        g.z_far = o.z_far;
        g.slices = o.slices;
        g.downsample = o.downsample;
        g.camera = PinholeCamera::FromK(cam->second.K, image.width, image.height);
        try {
          g.Check();
        } catch (const std::invalid_argument& e) {
          throw std::invalid_argument(dir.string() + " im_id " + std::to_string(im_id) + ": " + e.what());
        }
        job.grids[im_id] = g;
        if (!o.zgan_dir.empty()) {
          const DatasetPaths paths(o.dataset, DatasetLayout::kBop);
          fs::path rgb = paths.RgbPath(dir, im_id, "png");
          if (!fs::exists(rgb)) rgb = paths.RgbPath(dir, im_id, "jpg");
          if (!fs::exists(rgb))
            throw std::runtime_error(paths.RgbPath(dir, im_id, "png").string() +
                                     ": missing (the Z-GAN layout needs the colour image; .png or .jpg)");
          job.rgb[im_id] = rgb;
        }
      }
      jobs.push_back(std::move(job));
    }
  }
  if (jobs.empty())
    throw std::runtime_error(o.dataset.string() + ": no scene folders ({split}/{scene_id}/ with scene_gt.json and scene_camera.json)");
  return jobs;
}

nlohmann::json SceneFruxelJson(const FruxelDatasetOptions& o, const FruxelGrid& g, const char* descr) {
  const FruxelOptions& s = o.slicer;
  return {{"z_near", o.z_near},
          {"z_far", o.z_far},
          {"slices", o.slices},
          {"slice_thickness", g.slice_thickness()},
          {"downsample", o.downsample},
          {"width", g.width()},
          {"height", g.height()},
          {"labels", s.store_fraction ? "fraction" : LabelsName(s.labels)},
          {"rule", s.rule == FruxelOptions::Rule::kCenter ? "center" : "supersample"},
          {"samples", s.rule == FruxelOptions::Rule::kCenter ? 1 : s.samples},
          {"z_test", s.z_test == FruxelOptions::ZTest::kOverlap ? "overlap" : "midpoint"},
          {"dtype", descr},
          {"shape", {g.height(), g.width(), o.slices}},
          {"layout", "(H, W, D) C order; slice 0 nearest, slice k covers camera depth "
                     "[z_near + k s, z_near + (k + 1) s); column (i, j) is the ray through image "
                     "pixel (f i + (f - 1) / 2, f j + (f - 1) / 2), OpenCV pixel centres"},
          {"files", o.npz ? "fruxel/{im_id:06d}.npz (member 'fruxel')" : "fruxel/{im_id:06d}.npy"}};
}

std::string OccupancyBytes(const FruxelVolume& v) {
  std::string b(v.labels.size(), '\0');
  const uint16_t on = v.kind == FruxelLabels::kFraction ? 128 : 1;
  for (size_t c = 0; c < v.labels.size(); ++c) b[c] = v.labels[c] >= on ? 1 : 0;
  return b;
}

}  // namespace

std::string FruxelOptionsText(const FruxelDatasetOptions& o) {
  char text[320];
  std::snprintf(text, sizeof text,
                "fruxel near=%.17g far=%.17g slices=%d downsample=%d rule=%d z_test=%d samples=%d fraction=%d "
                "labels=%s scenes=%d zgan=%d npz=%d open_mesh_drop=%d",
                o.z_near, o.z_far, o.slices, o.downsample, static_cast<int>(o.slicer.rule),
                static_cast<int>(o.slicer.z_test), o.slicer.samples, o.slicer.store_fraction ? 1 : 0,
                LabelsName(o.slicer.labels), o.scene_output ? 1 : 0, o.zgan_dir.empty() ? 0 : 1, o.npz ? 1 : 0,
                o.open_mesh_drop ? 1 : 0);
  return text;
}

const char* LabelsName(FruxelLabels labels) {
  switch (labels) {
    case FruxelLabels::kOccupancy: return "occupancy";
    case FruxelLabels::kInstance: return "instance";
    case FruxelLabels::kClass: return "class";
    case FruxelLabels::kFraction: return "fraction";
  }
  return "";
}

void CheckFruxelDatasetOptions(const FruxelDatasetOptions& o, const PinholeCamera& image) {
  if (!o.scene_output && o.zgan_dir.empty())
    throw UsageError("fruxel: nothing to write (scene output off and no --zgan folder)");
  FruxelGrid g;
  g.z_near = o.z_near;
  g.z_far = o.z_far;
  g.slices = o.slices;
  g.downsample = o.downsample;
  g.camera = image;
  try {
    g.Check();
  } catch (const std::invalid_argument& e) {  // a grid option out of range
    throw UsageError(e.what());
  }
  const FruxelOptions& s = o.slicer;
  if (s.rule == FruxelOptions::Rule::kSupersample && (s.samples < 1 || s.samples > 16))
    throw UsageError("fruxel: samples must be in [1, 16] (got " + std::to_string(s.samples) + ")");
  if (s.store_fraction && (s.rule != FruxelOptions::Rule::kSupersample || s.labels != FruxelLabels::kOccupancy))
    throw UsageError("fruxel: fractions need the supersample rule and occupancy labels");
}

FruxelDatasetSummary RunFruxelDataset(const FruxelDatasetOptions& o, ProgressReporter& reporter) {
  const auto start = std::chrono::steady_clock::now();
  if (!fs::is_directory(o.dataset)) throw std::runtime_error(o.dataset.string() + ": not a dataset folder");
  const DatasetPaths paths(o.dataset, DatasetLayout::kBop);
  const BopCamera camera = ReadBopCamera(paths.CameraPath());
  CheckFruxelDatasetOptions(o, camera.camera);
  if (o.shard && !o.zgan_dir.empty())
    throw UsageError("fruxel: --zgan writes one folder for the whole dataset, so not with --shard (run it unsharded, "
                     "or --zgan alone once the shards are done)");
  std::vector<SceneJob> jobs = FindScenes(o, camera.camera);
  if (o.shard) jobs = ShardItems(jobs, *o.shard);

  // Models used by any frame, checked for closure.
  std::map<int, int> mesh_of_obj;
  std::vector<TriangleMesh> meshes;
  std::vector<bool> mesh_is_open;
  for (const SceneJob& job : jobs)
    for (const auto& [im_id, poses] : job.scene.gt)
      for (const GtPose& p : poses) {
        if (mesh_of_obj.count(p.obj_id)) continue;
        if (p.obj_id <= 0 || p.obj_id > 65535)
          throw std::runtime_error((job.dir / "scene_gt.json").string() + ": obj_id " + std::to_string(p.obj_id) +
                                   " out of range [1, 65535]");
        const fs::path model = paths.ModelPath(p.obj_id);
        TriangleMesh m = LoadMesh(model, 0.001);
        m.name = model.string();
        const MeshClosure c = CheckMeshClosure(m);
        if (!c.bounds_volume && !o.open_mesh_drop)
          throw std::runtime_error(model.string() + ": does not bound a volume (" + c.reason +
                                   "); fruxels need closed, outward-oriented meshes (--open-mesh drop slices it anyway)");
        if (!c.bounds_volume) reporter.Note("warning: " + model.string() + ": " + c.reason + "; sliced with --open-mesh drop");
        mesh_of_obj[p.obj_id] = static_cast<int>(meshes.size());
        meshes.push_back(std::move(m));
        mesh_is_open.push_back(!c.bounds_volume);
      }

  // Outputs: staged, swapped in when every frame is done (DESIGN.md §2).
  std::optional<StagedParts> scene_out, zgan_out;
  if (o.scene_output) {
    std::vector<fs::path> parts;
    for (const SceneJob& job : jobs)
      for (const char* name : {"fruxel", "scene_fruxel.json"}) parts.push_back(job.rel / name);
    scene_out.emplace(o.dataset, parts, o.overwrite, StagedParts::RootCheck::kAnyFolder);
  }
  if (!o.zgan_dir.empty()) zgan_out.emplace(o.zgan_dir, ZganParts(), o.overwrite);
  const MeshLibrary library(std::move(meshes));
  const AllHitsLibrary all_hits_library(library);

  FruxelDatasetSummary summary;
  long long total_frames = 0;
  for (const SceneJob& job : jobs) total_frames += static_cast<long long>(job.scene.gt.size());
  ProgressTask progress(reporter, "fruxel", total_frames);
  for (const SceneJob& job : jobs) {
    const FruxelGrid* any_grid = nullptr;
    const bool wide = !o.slicer.store_fraction && o.slicer.labels != FruxelLabels::kOccupancy;
    for (const auto& [im_id, poses] : job.scene.gt) {
      const FruxelGrid& grid = job.grids.at(im_id);
      any_grid = &grid;
      std::vector<MeshInstance> instances;
      FruxelOptions so = o.slicer;
      so.instance_labels.clear();
      so.open_instances.clear();
      for (size_t g = 0; g < poses.size(); ++g) {
        instances.push_back({mesh_of_obj.at(poses[g].obj_id), poses[g].cam_from_model});
        so.open_instances.push_back(mesh_is_open[instances.back().mesh]);
        so.instance_labels.push_back(static_cast<uint16_t>(
            so.labels == FruxelLabels::kClass ? poses[g].obj_id : so.labels == FruxelLabels::kInstance ? g + 1 : 1));
      }
      FruxelVolume vol;
      vol.grid = grid;
      vol.kind = so.store_fraction ? FruxelLabels::kFraction : so.labels;
      vol.labels.assign(grid.cell_count(), 0);
      if (!instances.empty()) {
        const RayScene scene(library, instances);
        const AllHitsScene all(all_hits_library, scene);
        FruxelStats stats;
        vol = SliceFruxels(all, grid, so, &stats);
        summary.rays += stats.rays;
        for (long long u : stats.unbalanced_rays) summary.unbalanced_rays += u;
      }
      const std::vector<size_t> shape{size_t(grid.height()), size_t(grid.width()), size_t(grid.slices)};
      const std::string stem = PadId(im_id, 6);
      if (o.scene_output) {
        std::string b;
        if (wide) {
          b.assign(reinterpret_cast<const char*>(vol.labels.data()), vol.labels.size() * 2);
        } else {
          b.assign(vol.labels.size(), '\0');
          for (size_t c = 0; c < b.size(); ++c) b[c] = static_cast<char>(vol.labels[c]);
        }
        const NpyDtype dtype = wide ? NpyDtype::kU2 : NpyDtype::kU1;
        if (o.npz)
          WriteNpz(scene_out->path(job.rel / "fruxel" / (stem + ".npz")), "fruxel", dtype, shape, b.data(), b.size());
        else
          WriteNpy(scene_out->path(job.rel / "fruxel" / (stem + ".npy")), dtype, shape, b.data(), b.size());
      }
      if (!o.zgan_dir.empty()) {
        const std::string name = job.split + "_" + PadId(job.scene.scene_id, 6) + "_" + stem;
        const fs::path& rgb = job.rgb.at(im_id);
        WriteFileAtomic(zgan_out->path(fs::path("ColorImages") / (name + rgb.extension().string())), ReadFileBytes(rgb));
        const std::string b = OccupancyBytes(vol);
        WriteNpy(zgan_out->path(fs::path("FruxelModels") / (name + ".npy")), NpyDtype::kU1, shape, b.data(), b.size());
      }
      ++summary.frames;
      progress.Advance();
    }
    if (o.scene_output && any_grid) {
      WriteFileAtomic(scene_out->path(job.rel / "scene_fruxel.json"), SceneFruxelJson(o, *any_grid, wide ? "<u2" : "|u1").dump(2) + "\n");
    }
    ++summary.scenes;
  }
  if (zgan_out) zgan_out->Commit();
  if (scene_out) scene_out->Commit();
  summary.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return summary;
}

void CheckFruxelZganOutput(const FruxelDatasetOptions& o) {
  if (!o.zgan_dir.empty()) CheckPartsWritable(o.zgan_dir, ZganParts(), o.overwrite);
}

void CheckFruxelPassOfRender(const FruxelDatasetOptions& o, const DatasetGenerator& generator) {
  const SceneSpec& spec = generator.spec();
  try {
    CheckFruxelDatasetOptions(o, spec.camera);
  } catch (const UsageError& e) {
    throw UsageError(std::string("--fruxel: ") + e.what());
  }
  CheckFruxelZganOutput(o);
  for (size_t i = 0; i < spec.models.size() && !o.open_mesh_drop; ++i) {
    const MeshClosure c = CheckMeshClosure(generator.library().mesh(static_cast<int>(i)));
    if (!c.bounds_volume)
      throw std::runtime_error(spec.models[i].path + ": does not bound a volume (" + c.reason +
                               "); fruxels need closed, outward-oriented meshes (--fruxel-open-mesh drop slices it anyway)");
  }
}

}  // namespace gtforge
