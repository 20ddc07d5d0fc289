// Re-rendering a frame's annotated objects at their stored poses (for `gtforge validate`): the
// camera frame is the world frame, every GT object is one instance at cam_from_model, and the
// frame gets one joint depth + instance pass (front-most annotated object per pixel) and one full
// silhouette per object on bop_toolkit's 3W x 3H canvas. Unannotated scene parts (distractors,
// the support plane) are not known from a BOP dataset and are not rendered.
//
// Note for the lead: `eval pose` (VSD) renders objects at poses too; this is validate's own small
// helper, named so that the two can be unified.
#pragma once

#include <vector>

#include "libdata/camera.h"
#include "render/ray_scene.h"
#include "render/renderer.h"

namespace gtforge {

struct AnnotationRender {
  ImageF depth;                         // camera z [m] of the front-most annotated object, 0 = none
  ImageI instance;                      // gt index of that object, -1 = none
  std::vector<Silhouette> silhouettes;  // per gt, each object alone
};

// `objects[g]` = {mesh index in `library`, cam_from_model} of gt g.
AnnotationRender RenderAnnotatedObjects(const MeshLibrary& library, const std::vector<MeshInstance>& objects,
                                        const PinholeCamera& camera, int threads);

// Only the silhouette of gt `g` (a diagnostic re-render, e.g. with a shifted camera).
Silhouette RenderAnnotatedSilhouette(const MeshLibrary& library, const std::vector<MeshInstance>& objects, int g,
                                     const PinholeCamera& camera, int threads);

}  // namespace gtforge
