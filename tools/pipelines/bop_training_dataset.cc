#include "tools/pipelines/bop_training_dataset.h"

#include <stdexcept>
#include <string>
#include <utility>

#include "libdata/sampler.h"

namespace gtforge {

const char* BopEncoderName(BopEncoder e) { return e == BopEncoder::kPose ? "pose" : "fruxel"; }

BopTrainingDataset::BopTrainingDataset(BopTrainingOptions options)
    : options_(std::move(options)), reader_(options_.data) {
  options_.augment.Check();
  const bool pose = options_.encoder == BopEncoder::kPose;
  if (pose) options_.pose.Check();
  if (!pose && (options_.augment.scale_min != 1 || options_.augment.scale_max != 1 || options_.augment.shift != 0))
    throw std::invalid_argument("fruxel samples: zooms and shifts would resample the volume's columns; "
                                "only flips and colour jitter keep fruxel targets exact");
  reader_.Require(Reads(), pose, pose && options_.need_keypoints);
  if (pose) models_ = reader_.ReadModels();
}

BopReadOptions BopTrainingDataset::Reads() const {
  BopReadOptions r;
  r.rgb = true;
  if (options_.encoder == BopEncoder::kPose) {
    r.masks_visib = true;
    r.masks = options_.full_masks;
    r.depth = options_.depth;
  } else {
    r.masks_visib = false;
    r.fruxel = true;
  }
  return r;
}

BopFrame BopTrainingDataset::Frame(size_t index, uint64_t epoch) const {
  if (index >= size())
    throw std::out_of_range("BOP dataset: index " + std::to_string(index) + " of " + std::to_string(size()) + " frames");
  BopFrame f = reader_.Read(index, Reads());
  Random rng = SampleRandom(options_.seed, epoch, index, kAugmentStream);
  ApplyAugment(DrawAugment(options_.augment, f.width, f.height, rng), f);
  return f;
}

Batch BopTrainingDataset::Get(size_t index, uint64_t epoch) const {
  const BopFrame f = Frame(index, epoch);
  Batch b;
  b.info.emplace_back("split", f.split);
  b.info.emplace_back("scene_id", std::to_string(f.scene_id));
  b.info.emplace_back("im_id", std::to_string(f.im_id));
  b.info.emplace_back("encoder", BopEncoderName(options_.encoder));
  if (options_.encoder == BopEncoder::kPose)
    EncodePose(f, models_, options_.pose, b);
  else
    EncodeFruxel(f, options_.fruxel, b);
  return b;
}

}  // namespace gtforge
