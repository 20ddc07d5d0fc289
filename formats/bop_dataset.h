// A BOP (BOP19+) or SIXD 2017 dataset as training input (DESIGN.md §3.1): every annotated frame
// of every {split}/{scene}/ folder, read on demand into a BopFrame (libdata/bop_frame.h) with what
// the caller asks for. The annotation files are parsed by formats/bop_io.h and sixd_io.h, images
// by image_io.h, fruxel volumes by scene_fruxel_io.h; this file only finds and joins them.
//   layout      camera.json -> BOP, camera.yml -> SIXD (DatasetPaths spells every file name)
//   frames      the im_ids of each scene's scene_gt.json / gt.yml, scenes sorted by split and id
//   rgb         rgb/{im}.png, else .jpg; its size must be the camera's
//   depth       depth/{im}.png (uint16) * the frame's depth_scale -> millimetres
//   masks       mask/ and mask_visib/{im}_{gt}.png, 0/255 -> 0/1
//   boxes       scene_gt_info.json bbox_obj / bbox_visib (SIXD: gt.yml obj_bb); bbox_visib is
//               recomputed from mask_visib when masks are read
//   fruxels     {scene}/scene_fruxel.json + fruxel/{im:06d}.npy|npz (`gtforge fruxel`)
//   models      models/obj_{id}.ply (mm -> m) + models/keypoints.json (`gtforge keypoints`)
// Every error is one line naming the file; what a dataset lacks names the gtforge command
// that makes it. Read() and ReadModels() are safe to call from several threads.
#pragma once

#include <filesystem>
#include <map>
#include <string>
#include <vector>

#include "libdata/bop.h"
#include "libdata/bop_frame.h"

namespace gtforge {

struct BopDatasetOptions {
  std::filesystem::path root;
  std::vector<std::string> splits;  // empty: every folder of root holding scenes (not models/)
};

// What Read() decodes (annotations, K and boxes always).
struct BopReadOptions {
  bool rgb = true, depth = false, masks = false, masks_visib = true, fruxel = false;
};

struct BopFrameId {
  std::string split;
  int scene_id = 0, im_id = 0;
  size_t scene = 0;  // index into the reader's scenes
};

class BopDatasetReader {
 public:
  // Reads the camera and every scene's annotation files (no images); throws when there is no
  // scene, or an annotation file is bad (naming it).
  explicit BopDatasetReader(BopDatasetOptions options);

  DatasetLayout layout() const { return layout_; }
  const BopCamera& camera() const { return camera_; }
  const std::filesystem::path& root() const { return options_.root; }
  size_t size() const { return frames_.size(); }
  const BopFrameId& id(size_t frame) const { return frames_.at(frame); }
  std::filesystem::path SceneDir(size_t frame) const;

  bool has_fruxels() const;    // every scene has scene_fruxel.json
  bool has_keypoints() const;  // models/keypoints.json exists
  // Throws std::runtime_error naming the first thing `read` (and, with `keypoints`, the pose
  // targets) needs that the dataset lacks, and the command to run; checked once per scene folder.
  void Require(const BopReadOptions& read, bool models, bool keypoints) const;

  BopFrame Read(size_t frame, const BopReadOptions& read) const;
  // The models of `obj_ids` (all annotated objects when empty), keypoints when present.
  std::map<int, ObjectModel> ReadModels(std::vector<int> obj_ids = {}) const;
  std::vector<int> ObjectIds() const;  // every obj_id annotated in some frame, ascending

 private:
  struct Scene;
  BopDatasetOptions options_;
  DatasetLayout layout_ = DatasetLayout::kBop;
  BopCamera camera_;
  std::vector<Scene> scenes_;
  std::vector<BopFrameId> frames_;

 public:
  ~BopDatasetReader();
  BopDatasetReader(BopDatasetReader&&) noexcept;
};

}  // namespace gtforge
