// Per-frame rendering: the exact ground-truth pass (camera depth and instance map from the
// pixel-centre ray) and, optionally, a Lambert RGB image with shadows and normals.
// Camera rays follow OpenCV's convention: pixel (u, v) is hit by the ray through
// K^-1 (u, v, 1) with integer u, v at pixel centres (DESIGN.md §2).
#pragma once

#include <Eigen/Core>
#include <vector>

#include "libdata/camera.h"
#include "libdata/image.h"
#include "libdata/rigid3.h"
#include "render/ray_scene.h"

namespace gtforge {

struct PointLight {
  Eigen::Vector3d position{0, 0, 2};  // world, metres
  double intensity = 0.8;
};

struct RenderOptions {
  int threads = 1;
  bool rgb = true;        // shade an RGB image
  bool normals = false;   // camera-frame unit normals of the visible surface
  int supersample = 1;    // S x S RGB samples per pixel; depth and instance always 1
  std::vector<PointLight> lights;
  double ambient = 0.3;
  bool shadows = true;    // one shadow ray per light per shaded sample
  Eigen::Vector3f background{0, 0, 0};  // RGB in [0, 1]
  const Image8* background_image = nullptr;  // RGB, any size: stretched over the frame
};

struct FrameBuffers {
  ImageF depth;      // camera z in metres of the first hit; 0 where nothing is hit
  ImageI instance;   // RayScene instance index of the first hit; -1 where nothing is hit
  Image8 rgb;        // 3 channels, if options.rgb
  ImageF normals;    // 3 channels, if options.normals; 0 where nothing is hit
  Image8 rgb_noisy;  // render mode "path" with denoise: rgb before denoising
  double rgb_noise = -1;  // render mode "path": PathTraceResult::noise of rgb; -1 otherwise
};

// Renders one frame; the work is split over 16x16 tiles on options.threads threads and the
// result does not depend on the thread count.
FrameBuffers RenderFrame(const RayScene& scene, const PinholeCamera& camera,
                         const Rigid3& cam_from_world, const RenderOptions& options);

// The full silhouette of every instance in `scene` rendered alone (no occlusion), on the
// bop_toolkit canvas [-W, 2W) x [-H, 2H), for masks and gt_info.
struct Silhouette {
  Image8 mask;               // W x H inside the image, 1 = object
  long long count_all = 0;   // silhouette pixels on the whole canvas
  int min_x = 0, min_y = 0, max_x = -1, max_y = -1;  // canvas bounds in image pixel coords
};
// `first_hit` (optional): the instance map of the same camera over the full scene. A pixel whose
// first hit there is an instance present in `single_object_scene` is known to be hit (the same
// ray meets the same triangle), so its ray is not traced again; the result is the same.
Silhouette RenderSilhouette(const RayScene& single_object_scene, const PinholeCamera& camera,
                            const Rigid3& cam_from_world, int threads, const ImageI* first_hit = nullptr);

}  // namespace gtforge
