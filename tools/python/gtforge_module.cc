// The Python module `gtforge` (pybind11): the training core's datasets, sampler and encoders,
// returning numpy arrays that own the C++ buffers (moved, not copied). A sample is a dict of
// arrays (names and shapes: tools/pipelines/imvoxel_dataset.h, libdata/imvoxel_encoder.h) plus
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
#include <vector>

#include "libdata/imvoxel.h"
#include "libdata/sampler.h"
#include "tools/pipelines/imvoxel_dataset.h"

namespace py = pybind11;

namespace gtforge {

void AddKeypointBindings(py::module_& m);  // tools/python/keypoint_bindings.cc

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

}  // namespace
}  // namespace gtforge

PYBIND11_MODULE(gtforge, m) {
  using namespace gtforge;
  m.doc() = "gtforge training core: ScanNet multi-view datasets, the sampler and the ImVoxelNet encoder";
  AddKeypointBindings(m);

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
