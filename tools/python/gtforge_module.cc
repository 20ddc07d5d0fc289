// The Python module `gtforge` (pybind11): the training core's datasets, sampler and encoders,
// returning numpy arrays that own the C++ buffers (moved, not copied). A sample is a dict of
// arrays (names and shapes: tools/pipelines/imvoxel_dataset.h, libdata/imvoxel_encoder.h;
// BopDataset: tools/pipelines/bop_training_dataset.h, libdata/pose_encoder.h, fruxel_encoder.h) plus
// "scene" and the other info strings, so `dataset.get(i, epoch)` can be a torch Dataset's
// __getitem__ (see README, "Training batches").
#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>
#include <pybind11/stl/filesystem.h>

#include <algorithm>
#include <array>
#include <memory>
#include <string>
#include <tuple>
#include <vector>

#include "libdata/imvoxel.h"
#include "libdata/sampler.h"
#include "tools/pipelines/bop_training_dataset.h"
#include "tools/pipelines/imvoxel_dataset.h"

namespace py = pybind11;

namespace gtforge {

void AddKeypointBindings(py::module_& m);  // tools/python/keypoint_bindings.cc
void AddRenderBindings(py::module_& m);    // tools/python/render_bindings.cc

namespace {

template <typename T>
py::array ToNumpy(std::vector<T>&& values, const std::vector<size_t>& shape) {
  auto* owned = new std::vector<T>(std::move(values));
  py::capsule free_when_done(owned, [](void* p) { delete static_cast<std::vector<T>*>(p); });
  std::vector<py::ssize_t> dims(shape.begin(), shape.end()), strides(shape.size());
  py::ssize_t step = sizeof(T);
  for (size_t i = shape.size(); i-- > 0;) {
    strides[i] = step;
    step *= dims[i];
  }
  return py::array_t<T>(dims, strides, owned->data(), free_when_done);
}

py::dict ToDict(Batch&& batch) {
  py::dict d;
  for (BatchArray& a : batch.arrays)
    d[py::str(a.name)] = std::visit([&](auto& v) { return ToNumpy(std::move(v), a.shape); }, a.data);
  for (const auto& [key, value] : batch.info) d[py::str(key)] = value;
  return d;
}


py::array Indices(std::vector<uint32_t>&& v) {
  std::vector<int32_t> out(v.begin(), v.end());
  const size_t n = out.size();
  return ToNumpy(std::move(out), {n});
}

ImVoxelDatasetOptions MakeOptions(const std::filesystem::path& images, const std::filesystem::path& boxes,
                                  const std::vector<std::string>& scenes, size_t views,
                                  std::array<int, 3> n_voxels, std::array<float, 3> voxel_size,
                                  std::array<float, 3> origin, size_t rays, uint64_t seed, bool load_images,
                                  int threads, int stride) {
  ImVoxelDatasetOptions o;
  o.data.images = images;
  o.data.boxes = boxes;
  o.data.scenes = scenes;
  o.views = views;
  o.encoder.grid.n = n_voxels;
  o.encoder.grid.voxel_size = voxel_size;
  o.encoder.grid.origin = origin;
  o.encoder.rays = rays;
  o.seed = seed;
  o.images = load_images;
  o.threads = threads;
  o.stride = stride;
  return o;
}

BopTrainingOptions MakeBopOptions(const std::filesystem::path& root, const std::string& encoder,
                                  const std::vector<std::string>& splits, int crop_size, double padding, int points,
                                  int min_pixels, bool full_masks, bool depth, bool need_keypoints,
                                  const std::string& fruxel_target, double flip, std::array<double, 2> scale, double shift, std::array<double, 3> jitter,
                                  uint64_t seed) {
  BopTrainingOptions o;
  o.data.root = root;
  o.data.splits = splits;
  if (encoder != "pose" && encoder != "fruxel") throw std::invalid_argument("encoder: expected 'pose' or 'fruxel'");
  o.encoder = encoder == "pose" ? BopEncoder::kPose : BopEncoder::kFruxel;
  o.pose.crop_size = crop_size;
  o.pose.padding = padding;
  o.pose.points = points;
  o.pose.min_pixels = min_pixels;
  o.full_masks = full_masks;
  o.depth = depth;
  o.need_keypoints = need_keypoints;
  if (fruxel_target != "occupancy" && fruxel_target != "labels")
    throw std::invalid_argument("fruxel_target: expected 'occupancy' or 'labels'");
  if (fruxel_target == "labels") o.fruxel.target = FruxelEncoderOptions::Target::kLabels;
  o.augment.flip = flip;
  o.augment.scale_min = scale[0];
  o.augment.scale_max = scale[1];
  o.augment.shift = shift;
  o.augment.brightness = jitter[0];
  o.augment.contrast = jitter[1];
  o.augment.saturation = jitter[2];
  o.seed = seed;
  return o;
}

}  // namespace
}  // namespace gtforge

PYBIND11_MODULE(gtforge, m) {
  using namespace gtforge;
  m.doc() = "gtforge training core: ScanNet multi-view and BOP / SIXD datasets, the sampler, the ImVoxelNet, pose and "
            "fruxel encoders, keypoint targets and voting";
  AddKeypointBindings(m);
  AddRenderBindings(m);

  py::class_<ImVoxelDataset>(m, "ImVoxelDataset",
                             "ImVoxelNet samples from `gtforge scannet images` / mmdet3d posed_images folders.\n"
                             "get(index, epoch) -> dict of numpy arrays (images, projection, points, pixel,\n"
                             "valid_count, ray_*, boxes, labels, ...), deterministic from (seed, epoch, index).")
      .def(py::init([](const std::filesystem::path& images, const std::filesystem::path& boxes,
                       const std::vector<std::string>& scenes, size_t views, std::array<int, 3> n_voxels,
                       std::array<float, 3> voxel_size, std::array<float, 3> origin, size_t rays, uint64_t seed,
                       bool load_images, int threads, int stride) {
             return ImVoxelDataset(MakeOptions(images, boxes, scenes, views, n_voxels, voxel_size, origin, rays,
                                               seed, load_images, threads, stride));
           }),
           py::arg("images"), py::arg("boxes") = std::filesystem::path(), py::arg("scenes") = std::vector<std::string>(),
           py::arg("views") = 20, py::arg("n_voxels") = std::array<int, 3>{{40, 40, 16}},
           py::arg("voxel_size") = std::array<float, 3>{{0.16f, 0.16f, 0.16f}},
           py::arg("origin") = std::array<float, 3>{{0.0f, 0.0f, 0.5f}}, py::arg("rays") = 1000, py::arg("seed") = 0,
           py::arg("load_images") = true, py::arg("threads") = 1, py::arg("stride") = 4)
      .def("__len__", &ImVoxelDataset::size)
      .def("get",
           [](const ImVoxelDataset& d, size_t index, uint64_t epoch) {
             Batch b;
             {
               py::gil_scoped_release release;
               b = d.Get(index, epoch);
             }
             return ToDict(std::move(b));
           },
           py::arg("index"), py::arg("epoch") = 0)
      .def_property_readonly("scenes", [](const ImVoxelDataset& d) {
        std::vector<std::string> names;
        for (const MultiViewScene& s : d.scenes()) names.push_back(s.name);
        return names;
      });

  py::class_<BopTrainingDataset>(m, "BopDataset",
                                 "Pose or fruxel samples of a BOP / SIXD dataset (one per annotated frame), augmented\n"
                                 "from (seed, epoch, index). get(index, epoch) -> dict of numpy arrays: encoder='pose':\n"
                                 "rgb, mask_visib (mask with full_masks, depth in mm with depth), K, crop_from_image, box,\n"
                                 "box_image, pose, obj_id, gt_id, visib_fract,\n"
                                 "model_points, keypoints_3d (with models/keypoints.json), frame_K, image_size;\n"
                                 "encoder='fruxel': image, fruxel, front_depth, K, fruxel_K, fruxel_range; plus the info\n"
                                 "strings split, scene_id, im_id, encoder, mirrored (libdata/pose_encoder.h, fruxel_encoder.h).")
      .def(py::init([](const std::filesystem::path& root, const std::string& encoder, const std::vector<std::string>& splits,
                       int crop_size, double padding, int points, int min_pixels, bool full_masks, bool depth,
                       bool need_keypoints, const std::string& fruxel_target, double flip, std::array<double, 2> scale,
                       double shift, std::array<double, 3> jitter, uint64_t seed) {
             return BopTrainingDataset(MakeBopOptions(root, encoder, splits, crop_size, padding, points, min_pixels,
                                                      full_masks, depth, need_keypoints, fruxel_target, flip, scale, shift,
                                                      jitter, seed));
           }),
           py::arg("root"), py::arg("encoder") = "pose", py::arg("splits") = std::vector<std::string>(),
           py::arg("crop_size") = 128, py::arg("padding") = 1.5, py::arg("points") = 1000, py::arg("min_pixels") = 1,
           py::arg("full_masks") = false, py::arg("depth") = false, py::arg("need_keypoints") = false,
           py::arg("fruxel_target") = "occupancy",
           py::arg("flip") = 0.0, py::arg("scale") = std::array<double, 2>{{1, 1}}, py::arg("shift") = 0.0,
           py::arg("jitter") = std::array<double, 3>{{0, 0, 0}}, py::arg("seed") = 0)
      .def("__len__", &BopTrainingDataset::size)
      .def("get",
           [](const BopTrainingDataset& d, size_t index, uint64_t epoch) {
             Batch b;
             {
               py::gil_scoped_release release;
               b = d.Get(index, epoch);
             }
             return ToDict(std::move(b));
           },
           py::arg("index"), py::arg("epoch") = 0)
      .def_property_readonly("frames", [](const BopTrainingDataset& d) {
        std::vector<std::tuple<std::string, int, int>> ids;
        for (size_t i = 0; i < d.size(); ++i) ids.emplace_back(d.reader().id(i).split, d.reader().id(i).scene_id, d.reader().id(i).im_id);
        return ids;
      }, "(split, scene_id, im_id) of every sample");

  m.def("epoch_order", [](size_t n, uint64_t seed, uint64_t epoch, bool shuffle) {
    return Indices(EpochOrder(n, seed, epoch, shuffle));
  }, py::arg("n"), py::arg("seed"), py::arg("epoch"), py::arg("shuffle") = true,
     "The order of samples [0, n) in an epoch (a seeded permutation).");
  m.def("shard_of_epoch", [](size_t n, uint64_t epoch, uint64_t seed, int shard, int shards, bool shuffle) {
    SamplerOptions o;
    o.seed = seed;
    o.shard = shard;
    o.shards = shards;
    o.shuffle = shuffle;
    return Indices(ShardOfEpoch(n, epoch, o));
  }, py::arg("n"), py::arg("epoch"), py::arg("seed"), py::arg("shard"), py::arg("shards"), py::arg("shuffle") = true,
     "The samples of worker `shard` of `shards` in `epoch`: positions shard, shard + shards, ... of epoch_order.");
  m.def("draw_views", [](size_t m_views, size_t n, uint64_t seed, uint64_t epoch, uint64_t sample) {
    Random rng = SampleRandom(seed, epoch, sample, kViewStream);
    return Indices(DrawViews(m_views, n, rng));
  }, py::arg("m"), py::arg("n"), py::arg("seed"), py::arg("epoch"), py::arg("sample"),
     "n of m view ids as ImVoxelNet's MultiViewPipeline (with replacement only when m < n).");
  m.def("grid_points", [](std::array<int, 3> n, std::array<float, 3> s, std::array<float, 3> o) {
    VoxelGridSpec g;
    g.n = n;
    g.voxel_size = s;
    g.origin = o;
    return ToNumpy(GridPoints(g), {3, static_cast<size_t>(n[0]), static_cast<size_t>(n[1]), static_cast<size_t>(n[2])});
  }, py::arg("n_voxels"), py::arg("voxel_size"), py::arg("origin"), "ImVoxelNet's get_points, (3, Nx, Ny, Nz) float32.");
  m.def("backproject", [](py::array_t<float, py::array::c_style | py::array::forcecast> points,
                          py::array_t<float, py::array::c_style | py::array::forcecast> projections, int width, int height) {
    if (points.ndim() < 2 || points.shape(0) != 3) throw std::invalid_argument("points: expected shape (3, ...)");
    if (projections.ndim() != 3 || projections.shape(1) != 3 || projections.shape(2) != 4)
      throw std::invalid_argument("projections: expected shape (V, 3, 4)");
    std::vector<float> p(points.data(), points.data() + points.size());
    std::vector<Projection> proj(static_cast<size_t>(projections.shape(0)));
    for (size_t v = 0; v < proj.size(); ++v) std::copy_n(projections.data() + 12 * v, 12, proj[v].begin());
    BackProjection bp = BackProject(p, proj, width, height);
    const size_t views = proj.size(), voxels = bp.voxels;
    return py::make_tuple(ToNumpy(std::move(bp.pixel), {views, voxels}), ToNumpy(std::move(bp.valid_count), {voxels}));
  }, py::arg("points"), py::arg("projections"), py::arg("width"), py::arg("height"),
     "The back-projection index: (pixel (V, N) int32 = v * W + u or -1, valid_count (N) int32).");
}
