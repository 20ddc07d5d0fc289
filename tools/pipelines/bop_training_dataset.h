// Pose and fruxel training datasets over a BOP / SIXD folder (formats/bop_dataset.h): sample i of
// epoch e is frame i (every annotated frame, scenes in split and id order), read, augmented
// (libdata/augment.h, drawn from (seed, e, i)) and encoded (libdata/pose_encoder.h or
// libdata/fruxel_encoder.h, which document the arrays). Info: split, scene_id, im_id, encoder.
// Same (seed, epoch, index) -> byte-identical arrays, for any thread count. Everything the
// encoder needs is checked when the dataset is opened; what is missing names the command to run
// (`gtforge fruxel` for the volumes, `gtforge keypoints` when keypoints are asked for).
#pragma once

#include <cstdint>
#include <map>
#include <string>

#include "formats/bop_dataset.h"
#include "libdata/augment.h"
#include "libdata/batch.h"
#include "libdata/fruxel_encoder.h"
#include "libdata/pose_encoder.h"

namespace gtforge {

enum class BopEncoder { kPose, kFruxel };
const char* BopEncoderName(BopEncoder encoder);  // "pose", "fruxel"

struct BopTrainingOptions {
  BopDatasetOptions data;
  BopEncoder encoder = BopEncoder::kPose;
  PoseEncoderOptions pose;
  FruxelEncoderOptions fruxel;
  AugmentOptions augment;
  bool full_masks = false;     // pose: also the full silhouettes (mask/)
  bool depth = false;          // pose: also the depth crops (depth/, mm)
  bool need_keypoints = false;  // pose: refuse a dataset without models/keypoints.json
  uint64_t seed = 0;
};

class BopTrainingDataset {
 public:
  explicit BopTrainingDataset(BopTrainingOptions options);  // reads annotations and models
  size_t size() const { return reader_.size(); }
  const BopDatasetReader& reader() const { return reader_; }
  const BopTrainingOptions& options() const { return options_; }
  // The frame as read and augmented, before encoding (what the sheets draw beside the arrays).
  BopFrame Frame(size_t index, uint64_t epoch) const;
  // Throws std::out_of_range for a bad index, std::runtime_error naming the file on bad input.
  Batch Get(size_t index, uint64_t epoch) const;

 private:
  BopReadOptions Reads() const;
  BopTrainingOptions options_;
  BopDatasetReader reader_;
  std::map<int, ObjectModel> models_;
};

}  // namespace gtforge
