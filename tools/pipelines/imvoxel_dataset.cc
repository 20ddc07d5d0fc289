#include "tools/pipelines/imvoxel_dataset.h"

#include <cstring>
#include <stdexcept>
#include <string>
#include <utility>

#include "libdata/parallel.h"
#include "libdata/sampler.h"

namespace gtforge {

ImVoxelDataset::ImVoxelDataset(ImVoxelDatasetOptions options) : options_(std::move(options)) {
  options_.encoder.grid.Check();
  if (options_.views == 0) throw std::invalid_argument("ImVoxelNet dataset: views must be >= 1");
  scenes_ = ReadMultiViewDataset(options_.data);
}

Batch ImVoxelDataset::Get(size_t index, uint64_t epoch) const {
  if (index >= scenes_.size())
    throw std::out_of_range("ImVoxelNet dataset: index " + std::to_string(index) + " of " +
                            std::to_string(scenes_.size()) + " scenes");
  const MultiViewScene& scene = scenes_[index];
  const ImVoxelDatasetOptions& o = options_;
  Random view_rng = SampleRandom(o.seed, epoch, index, kViewStream);
  const std::vector<uint32_t> ids = DrawViews(scene.images.size(), o.views, view_rng);
  const size_t n = ids.size();

  Batch batch;
  batch.info.emplace_back("scene", scene.name);
  batch.info.emplace_back("layout", scene.layout);
  std::vector<uint8_t> pixels;
  int ori_w = scene.width, ori_h = scene.height, img_w = 0, img_h = 0;
  if (o.images) {
    const size_t plane = static_cast<size_t>(o.pad_width) * o.pad_height * 3;
    pixels.resize(n * plane);
    std::vector<ResizedImage> done(n);
    ParallelFor(static_cast<int>(n), o.threads, [&](int i) {
      ResizedImage r = ReadResizedImage(scene.images[ids[i]], o.fit_width, o.fit_height, o.pad_width, o.pad_height);
      std::memcpy(pixels.data() + static_cast<size_t>(i) * plane, r.image.data.data(), plane);
      r.image = Image8();
      done[i] = std::move(r);
    });
    for (size_t i = 0; i < n; ++i) {
      const ResizedImage& r = done[i];
      if (ori_w == 0) ori_w = r.ori_width, ori_h = r.ori_height;
      if (r.ori_width != ori_w || r.ori_height != ori_h)
        throw std::runtime_error(scene.images[ids[i]].string() + ": image is " + std::to_string(r.ori_width) + "x" +
                                 std::to_string(r.ori_height) + ", expected " + std::to_string(ori_w) + "x" +
                                 std::to_string(ori_h) + " (the scene's colour size)");
      img_w = r.resized_width, img_h = r.resized_height;
    }
  } else {
    if (ori_w == 0)
      throw std::runtime_error(scene.folder.string() + ": the colour size is unknown without decoding the images");
    const std::array<int, 2> size = ImrescaleSize(ori_w, ori_h, o.fit_width, o.fit_height);
    img_w = size[0];
    img_h = size[1];
  }

  ImVoxelCameras cameras;
  cameras.intrinsic = scene.intrinsic;
  cameras.axis_align = scene.axis_align;
  for (uint32_t id : ids) cameras.camera_to_world.push_back(scene.camera_to_world[id]);
  cameras.ori_height = ori_h;
  cameras.img_width = img_w;
  cameras.img_height = img_h;
  cameras.stride = o.stride;
  Random ray_rng = SampleRandom(o.seed, epoch, index, kRayStream);
  if (o.images)
    batch.Add("images", {n, static_cast<size_t>(o.pad_height), static_cast<size_t>(o.pad_width), 3},
              std::move(pixels));
  batch.Add("view_ids", {n}, std::vector<int32_t>(ids.begin(), ids.end()));
  batch.Add("img_shape", {2}, std::vector<int32_t>{img_h, img_w});
  batch.Add("ori_shape", {2}, std::vector<int32_t>{ori_h, ori_w});
  EncodeImVoxel(cameras, o.encoder, ray_rng, batch);
  std::vector<float> boxes;
  for (const auto& b : scene.boxes) boxes.insert(boxes.end(), b.begin(), b.end());
  batch.Add("boxes", {scene.boxes.size(), 6}, std::move(boxes));
  batch.Add("labels", {scene.labels.size()}, std::vector<int32_t>(scene.labels.begin(), scene.labels.end()));
  return batch;
}

}  // namespace gtforge
