// Example of the C++ training API: iterate a dataset for a few epochs as worker `shard` of
// `shards` would, and print each sample's arrays with their shapes. DATASET is a folder of
// ScanNet posed-image scenes (ImVoxelNet samples) or a BOP / SIXD dataset (camera.json or
// camera.yml: pose samples, or fruxel samples with ENCODER = fruxel).
//   build/tools/print_batches POSED_IMAGES [BOXES] [epochs=2] [shard=0] [shards=1]
//   build/tools/print_batches BOP_DATASET [pose|fruxel] [epochs=2] [shard=0] [shards=1]
#include <cstdio>
#include <cstdlib>
#include <exception>
#include <filesystem>
#include <string>

#include "libdata/sampler.h"
#include "tools/pipelines/bop_training_dataset.h"
#include "tools/pipelines/imvoxel_dataset.h"

namespace {

void Print(const gtforge::Batch& batch) {
  for (const gtforge::BatchArray& a : batch.arrays) {
    std::string shape;
    for (size_t d : a.shape) shape += (shape.empty() ? "" : ", ") + std::to_string(d);
    std::printf("  %-15s (%s)\n", a.name.c_str(), shape.c_str());
  }
}

// Every sample of worker `sampler.shard` in each epoch: dataset.Get(index, epoch).
template <typename Dataset, typename Name>
void Iterate(const Dataset& dataset, int epochs, const gtforge::SamplerOptions& sampler, Name name) {
  for (int epoch = 0; epoch < epochs; ++epoch)
    for (uint32_t index : gtforge::ShardOfEpoch(dataset.size(), epoch, sampler)) {
      std::printf("epoch %d sample %u (%s)\n", epoch, index, name(index).c_str());
      Print(dataset.Get(index, epoch));
    }
}

}  // namespace

int main(int argc, char** argv) {
  if (argc < 2) {
    std::fprintf(stderr, "usage: %s POSED_IMAGES [BOXES] [epochs] [shard] [shards]\n"
                         "       %s BOP_DATASET [pose|fruxel] [epochs] [shard] [shards]\n", argv[0], argv[0]);
    return 2;
  }
  try {
    gtforge::SamplerOptions sampler;
    const int epochs = argc > 3 ? std::atoi(argv[3]) : 2;
    if (argc > 5) sampler.shard = std::atoi(argv[4]), sampler.shards = std::atoi(argv[5]);
    const std::filesystem::path root = argv[1];
    if (std::filesystem::exists(root / "camera.json") || std::filesystem::exists(root / "camera.yml")) {
      gtforge::BopTrainingOptions options;
      options.data.root = root;
      if (argc > 2 && std::string(argv[2]) == "fruxel") options.encoder = gtforge::BopEncoder::kFruxel;
      options.augment.flip = 0.5;
      const gtforge::BopTrainingDataset dataset(options);
      Iterate(dataset, epochs, sampler, [&](uint32_t i) {
        const gtforge::BopFrameId& id = dataset.reader().id(i);
        return id.split + " scene " + std::to_string(id.scene_id) + " image " + std::to_string(id.im_id);
      });
      return 0;
    }
    gtforge::ImVoxelDatasetOptions options;
    options.data.images = root;
    if (argc > 2) options.data.boxes = argv[2];
    options.threads = 4;
    const gtforge::ImVoxelDataset dataset(options);
    Iterate(dataset, epochs, sampler, [&](uint32_t i) { return dataset.scenes()[i].name; });
  } catch (const std::exception& e) {
    std::fprintf(stderr, "error: %s\n", e.what());
    return 1;
  }
  return 0;
}
