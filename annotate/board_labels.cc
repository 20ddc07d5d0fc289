#include "annotate/board_labels.h"

#include <stdexcept>

#include "annotate/gt_info.h"
#include "render/renderer.h"

namespace gtforge {

BoardLabelFrame LabelBoardFrame(const RayScene& objects, const std::vector<int>& obj_ids,
                                const PinholeCamera& camera, const Rigid3& cam_from_board,
                                const ImageF* captured_depth, const BoardLabelOptions& options) {
  if (obj_ids.size() != objects.instances().size())
    throw std::invalid_argument("LabelBoardFrame: one obj_id per instance expected");
  if (captured_depth && (captured_depth->width != camera.width || captured_depth->height != camera.height))
    throw std::invalid_argument("captured depth is " + std::to_string(captured_depth->width) + "x" +
                                std::to_string(captured_depth->height) + ", the camera " +
                                std::to_string(camera.width) + "x" + std::to_string(camera.height));
  RenderOptions ro;
  ro.threads = options.threads;
  ro.rgb = false;
  const FrameBuffers rendered = RenderFrame(objects, camera, cam_from_board, ro);
  const ImageF& depth_for_info = captured_depth ? *captured_depth : rendered.depth;
  BoardLabelFrame out;
  for (size_t i = 0; i < obj_ids.size(); ++i) {
    const int inst = static_cast<int>(i);
    out.gt.push_back({obj_ids[i], cam_from_board * objects.instances()[i].world_from_model});
    Silhouette full = RenderSilhouette(objects.Only(inst), camera, cam_from_board, options.threads);
    Image8 visible = VisibleMask(rendered.instance, inst);
    if (captured_depth) {
      for (size_t p = 0; p < visible.data.size(); ++p) {
        if (!visible.data[p]) continue;
        const float captured = captured_depth->data[p];
        visible.data[p] = captured == 0 || rendered.depth.data[p] - captured <= options.visib_delta_m;
      }
    }
    out.gt_info.push_back(ComputeGtInfo(full, visible, depth_for_info));
    out.masks.push_back(std::move(full.mask));
    out.masks_visib.push_back(std::move(visible));
  }
  return out;
}

}  // namespace gtforge
