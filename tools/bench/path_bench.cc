// gtforge bench path: the path tracer (render mode "path") on scene 0 of a spec: Mpaths/s and
// Mrays/s against raw Embree incoherent rays (rtcIntersect1 of diffuse bounce rays from the same
// frame's visible surface, no shading) in the same run, and seconds per frame at several spp.
// --maps-cost: the same frame with every mesh's texture maps (base colour, normal,
// metallic-roughness) against the same meshes without them, timed alternately, as a ratio.
#include <cstdio>
#include <sstream>
#include <vector>

#include "formats/scene_spec_json.h"
#include "libdata/parallel.h"
#include "libdata/random.h"
#include "render/raw_trace.h"
#include "render/sampling.h"
#include "tools/bench/bench_timing.h"
#include "tools/bench/benches.h"
#include "tools/pipelines/dataset_generator.h"

namespace gtforge {

namespace {

// Diffuse bounce rays (cosine around the normal) from every visible surface pixel of the frame.
void BounceRays(const FrameBuffers& fb, const PinholeCamera& cam, const Rigid3& cam_from_world,
                std::vector<Eigen::Vector3f>& origins, std::vector<Eigen::Vector3f>& dirs) {
  const Rigid3 world_from_cam = Inverse(cam_from_world);
  Random rng(1);
  for (int y = 0; y < cam.height; ++y) {
    for (int x = 0; x < cam.width; ++x) {
      if (fb.instance.at(x, y) < 0) continue;
      const Eigen::Vector3d p = world_from_cam * (cam.RayDirection(x, y) * static_cast<double>(fb.depth.at(x, y)));
      const Eigen::Vector3f n =
          (world_from_cam.rotation * Eigen::Vector3d(fb.normals.at(x, y, 0), fb.normals.at(x, y, 1), fb.normals.at(x, y, 2)))
              .cast<float>().normalized();
      const Frame frame(n);
      origins.push_back(p.cast<float>() + 1e-3f * n);
      dirs.push_back(frame.FromLocal(SampleCosineHemisphere(Uniform01(rng), Uniform01(rng))));
    }
  }
}

// The library without texture maps (base colour, normal, metallic-roughness): factors and vertex
// colours only.
MeshLibrary WithoutMaps(const MeshLibrary& library, int* mapped) {
  std::vector<TriangleMesh> meshes;
  *mapped = 0;
  for (int i = 0; i < library.size(); ++i) {
    TriangleMesh m = library.mesh(i);
    *mapped += !m.texture.empty() || !m.normal_texture.empty() || !m.metallic_roughness_texture.empty();
    m.texture = m.normal_texture = m.metallic_roughness_texture = Image8();
    m.uvs2.clear();
    m.uvs2_maps = 0;
    meshes.push_back(std::move(m));
  }
  return MeshLibrary(std::move(meshes));
}

int BenchMapsCost(const DatasetGenerator& g, const ScenePlan& plan, const RayScene& scene, int threads, int repeats) {
  int mapped = 0;
  const MeshLibrary plain_library = WithoutMaps(g.library(), &mapped);
  if (mapped == 0) {
    std::fprintf(stderr, "gtforge bench path --maps-cost: no mesh of the spec has a texture, normal or metallic-roughness map\n");
    return 1;
  }
  const RayScene plain(plain_library, plan.instances);
  PathTraceResult with, without;
  const auto [s_maps, s_plain] = MedianSecondsInterleaved(
      repeats, [&] { with = g.PathTraceRgb(plan, scene, 0, threads); }, [&] { without = g.PathTraceRgb(plan, plain, 0, threads); });
  std::printf("maps cost (%d of %zu meshes with maps, %d spp, median of %d, alternating): maps on %.3f s/frame "
              "(%.2f Mrays/s), maps off %.3f s/frame (%.2f Mrays/s): ratio on/off %.3f\n",
              mapped, static_cast<size_t>(g.library().size()), g.spec().render.spp, repeats, s_maps, with.rays / s_maps / 1e6,
              s_plain, without.rays / s_plain / 1e6, s_maps / s_plain);
  return 0;
}

int BenchPath(const std::string& spec_path, int threads, int repeats, const std::vector<int>& spps, bool maps_cost) {
  SceneSpec spec = ParseSceneSpec(spec_path);
  spec.render.mode = RenderMode::kPath;  // a fast-mode spec is measured with the path defaults
  const DatasetGenerator generator(spec);
  const ScenePlan plan = generator.PlanScene(0);
  const RayScene scene(generator.library(), plan.instances);
  const PinholeCamera& cam = spec.camera;
  const Rigid3& pose = plan.cam_from_world.at(0);
  std::printf("scene: %s scene 0, %zu triangles in %zu instances, %dx%d, %d thread(s), max_bounces %d, "
              "%zu light(s)%s, median of %d\n",
              spec_path.c_str(), scene.triangle_count(), plan.instances.size(), cam.width, cam.height, threads,
              spec.render.max_bounces, spec.lights.size(),
              spec.render.environment.maps.empty() ? "" : " + environment map", repeats);

  RenderOptions gt;
  gt.rgb = false;
  gt.normals = true;
  gt.threads = threads;
  const FrameBuffers fb = RenderFrame(scene, cam, pose, gt);
  std::vector<Eigen::Vector3f> origins, dirs;
  BounceRays(fb, cam, pose, origins, dirs);
  // Raw Embree is timed right before and right after each path-traced frame, so that the ratio
  // compares the two under the same load (a shared machine's load moves within a run).
  const auto raw_rate = [&] {
    return origins.size() / MedianSeconds(3, [&] { TraceRawIncoherentRays(scene, origins, dirs, threads); });
  };
  std::printf("raw Embree incoherent rays: rtcIntersect1 of %zu diffuse bounce rays, timed before and after each frame\n",
              origins.size());
  if (maps_cost) {
    std::printf("raw Embree incoherent rays: %8.2f Mrays/s\n", raw_rate() / 1e6);
    spec.render.spp = spps.front();
    return BenchMapsCost(DatasetGenerator(spec), plan, scene, threads, repeats);
  }
  for (int spp : spps) {
    spec.render.spp = spp;
    PathTraceResult r;
    const DatasetGenerator g(spec);
    const double raw_before = raw_rate();
    const double s = MedianSeconds(repeats, [&] { r = g.PathTraceRgb(plan, scene, 0, threads); }, 0);
    const double raw = 0.5 * (raw_before + raw_rate());
    const double ray_rate = r.rays / s;
    std::printf("path tracer %4d spp: %8.3f s/frame  %7.3f Mpaths/s  %7.2f Mrays/s (%.2f rays/path)  "
                "raw Embree %7.2f Mrays/s  ratio %.3f  noise %.4f\n",
                spp, s, r.paths / s / 1e6, ray_rate / 1e6, double(r.rays) / r.paths, raw / 1e6, ray_rate / raw, r.noise);
  }
  return 0;
}

}  // namespace

void AddPathBench(CLI::App& bench, int& exit_code) {
  auto* path = bench.add_subcommand(
      "path", "Path tracer (render mode path): Mpaths/s, Mrays/s vs raw Embree incoherent rays, s/frame per spp");
  struct Args {
    std::string spec = "samples/scene_path.json";
    int threads = DefaultThreadCount(), repeats = 1;
    std::vector<int> spp = {16, 64, 256};
    bool maps_cost = false;
  };
  auto args = std::make_shared<Args>();
  path->add_option("--spec", args->spec, "scene spec whose scene 0, frame 0 is measured (any mode)")->check(CLI::ExistingFile);
  path->add_option("-j,--threads", args->threads, "threads")->check(CLI::PositiveNumber);
  path->add_option("--repeats", args->repeats, "timed frames per spp (the median is reported)")->check(CLI::PositiveNumber);
  path->add_option("--spp", args->spp, "samples per pixel to time, e.g. --spp 16 64 256")->check(CLI::PositiveNumber);
  path->add_flag("--maps-cost", args->maps_cost,
                 "instead: time the frame (at the first --spp) with the meshes' texture, normal and metallic-roughness maps "
                 "against the same meshes without them, alternately, and print the ratio (e.g. --spec "
                 "samples/scene_path_maps.json, Debian's assimp-testmodels ClearCoatTest.gltf)");
  path->callback([args, &exit_code] {
    exit_code = BenchPath(args->spec, args->threads, args->repeats, args->spp, args->maps_cost);
  });
}

}  // namespace gtforge
