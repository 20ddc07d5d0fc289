// Example of the C++ training API: iterate an ImVoxelNet dataset for a few epochs as worker
// `shard` of `shards` would, and print each sample's arrays with their shapes.
//   build/tools/print_batches POSED_IMAGES [BOXES] [epochs=2] [shard=0] [shards=1]
#include <cstdio>
#include <cstdlib>
#include <exception>
#include <string>

#include "libdata/sampler.h"
#include "tools/pipelines/imvoxel_dataset.h"

int main(int argc, char** argv) {
  if (argc < 2) {
    std::fprintf(stderr, "usage: %s POSED_IMAGES [BOXES] [epochs] [shard] [shards]\n", argv[0]);
    return 2;
  }
  try {
    gtforge::ImVoxelDatasetOptions options;
    options.data.images = argv[1];
    if (argc > 2) options.data.boxes = argv[2];
    options.threads = 4;
    const gtforge::ImVoxelDataset dataset(options);
    gtforge::SamplerOptions sampler;
    sampler.seed = options.seed;
    const int epochs = argc > 3 ? std::atoi(argv[3]) : 2;
    if (argc > 5) sampler.shard = std::atoi(argv[4]), sampler.shards = std::atoi(argv[5]);
    for (int epoch = 0; epoch < epochs; ++epoch) {
      for (uint32_t index : gtforge::ShardOfEpoch(dataset.size(), epoch, sampler)) {
        const gtforge::Batch batch = dataset.Get(index, epoch);
        std::printf("epoch %d sample %u (%s)\n", epoch, index, dataset.scenes()[index].name.c_str());
        for (const gtforge::BatchArray& a : batch.arrays) {
          std::string shape;
          for (size_t d : a.shape) shape += (shape.empty() ? "" : ", ") + std::to_string(d);
          std::printf("  %-15s (%s)\n", a.name.c_str(), shape.c_str());
        }
      }
    }
  } catch (const std::exception& e) {
    std::fprintf(stderr, "error: %s\n", e.what());
    return 1;
  }
  return 0;
}
