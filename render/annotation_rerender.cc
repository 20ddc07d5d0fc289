#include "render/annotation_rerender.h"

namespace gtforge {

AnnotationRender RenderAnnotatedObjects(const MeshLibrary& library, const std::vector<MeshInstance>& objects,
                                        const PinholeCamera& camera, int threads) {
  AnnotationRender out;
  if (objects.empty()) {
    out.depth = ImageF(camera.width, camera.height, 1, 0.f);
    out.instance = ImageI(camera.width, camera.height, 1, -1);
    return out;
  }
  const RayScene scene(library, objects);
  RenderOptions options;
  options.threads = threads;
  options.rgb = false;
  FrameBuffers buffers = RenderFrame(scene, camera, Rigid3(), options);
  out.depth = std::move(buffers.depth);
  out.instance = std::move(buffers.instance);
  for (size_t g = 0; g < objects.size(); ++g)
    out.silhouettes.push_back(RenderSilhouette(scene.Only(static_cast<int>(g)), camera, Rigid3(), threads));
  return out;
}

Silhouette RenderAnnotatedSilhouette(const MeshLibrary& library, const std::vector<MeshInstance>& objects, int g,
                                     const PinholeCamera& camera, int threads) {
  const RayScene scene(library, objects);
  return RenderSilhouette(scene.Only(g), camera, Rigid3(), threads);
}

}  // namespace gtforge
