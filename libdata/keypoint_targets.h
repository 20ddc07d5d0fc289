// Keypoint training targets of one object instance (issue 17; DESIGN.md §4.8): the 2D projections
// of the model keypoints (FPS keypoints and the centre), and per pixel of the instance's visible
// mask PVNet's unit vectors and seed 002's distances to each keypoint. The same maps, with noise
// or read from a network's output, are what the voting decoders (libdata/keypoint_voting.h) take.
//
// Pixel convention (DESIGN.md §2): pixel (u, v) has its centre at integer (u, v); K maps camera
// points to that frame. Vectors point from the pixel centre to the keypoint,
// v = (k - p) / |k - p| ((0, 0) when the keypoint is the pixel centre itself); distances are
// |k - p| in pixels. A normalised distance (the paper scales distances to the object size) is
// distance / distance_scale with distance_scale the diagonal of the visible mask's bounding box
// (max - min + 1 on each axis), so values are about 0..1 whatever the object's image size.
#pragma once

#include <Eigen/Core>
#include <cstdint>
#include <vector>

#include "libdata/image.h"
#include "libdata/rigid3.h"

namespace gtforge {

// Per-pixel maps over the pixels of one mask, pixel-major: value (p, k) at [p * keypoints + k]
// (vectors: [2 * (p * keypoints + k) + {0: du, 1: dv}]).
struct KeypointMaps {
  int keypoints = 0;                    // N
  std::vector<Eigen::Vector2f> pixels;  // (u, v) of the mask pixels, row-major order
  std::vector<float> distances;         // pixels x N, px; empty when not computed
  std::vector<float> vectors;           // pixels x N x 2 unit vectors; empty when not computed

  int pixel_count() const { return static_cast<int>(pixels.size()); }
};

struct KeypointTargets {
  std::vector<Eigen::Vector2d> keypoints_2d;  // N projections (px)
  std::vector<double> keypoint_depths;        // camera z of each keypoint (m)
  KeypointMaps maps;                          // over the mask's pixels
  double distance_scale = 0;                  // normalised distance = distance / distance_scale
};

// The pixels of `mask` (any non-zero value is the object), row-major.
std::vector<Eigen::Vector2f> MaskPixels(const Image8& mask);

// K * (cam_from_model * x) / z for each model point; throws std::invalid_argument when a point
// is not in front of the camera (z <= 0).
std::vector<Eigen::Vector2d> ProjectPoints(const Eigen::Matrix3d& K, const Rigid3& cam_from_model,
                                           const std::vector<Eigen::Vector3d>& model_points);

// The sparse maps of a dense (H, W, C) float array, C order, as networks output them (and as
// `gtforge decode --maps` files hold them, docs/decode.md): channel 0 the mask (> 0.5 = object),
// then N distances (C = 1 + N) or N (du, dv) unit vectors (C = 1 + 2N). Throws
// std::invalid_argument when C does not match `keypoints` for the kind. Values are not checked.
KeypointMaps KeypointMapsFromDense(const float* data, int height, int width, int channels, int keypoints,
                                   bool distances);

// Distance and/or vector maps of `pixels` towards `keypoints_2d`.
KeypointMaps KeypointMapsFor(const std::vector<Eigen::Vector2f>& pixels,
                             const std::vector<Eigen::Vector2d>& keypoints_2d, bool distances, bool vectors);

// Every target of one instance; `mask` is its visible mask in the image of K.
KeypointTargets ComputeKeypointTargets(const Eigen::Matrix3d& K, const Rigid3& cam_from_model,
                                       const std::vector<Eigen::Vector3d>& model_keypoints, const Image8& mask,
                                       bool distances = true, bool vectors = true);

// A crop [x0, x0 + width) x [y0, y0 + height) of a frame: its K (principal point shifted by
// (-x0, -y0)) and its part of `mask` (outside the frame: 0). Targets computed with these are the
// full frame's, shifted.
struct CropFrame {
  Eigen::Matrix3d K;
  Image8 mask;
};
CropFrame CropKeypointFrame(const Eigen::Matrix3d& K, const Image8& mask, int x0, int y0, int width, int height);

// The seeded noise model of `gtforge decode --from-gt` (for testing decoders alone).
// Each pixel and keypoint either is an outlier (probability outlier_fraction: a uniform distance
// in [0, 2 * the largest true distance] and a uniform random direction) or gets Gaussian noise of
// sigma_px: the distance d + n (n ~ N(0, sigma^2), clamped at 0), the vector the unit vector to
// the keypoint displaced by (n_x, n_y) ~ N(0, sigma^2 I) (an unbiased distance error, and the
// vector error of a keypoint that is sigma px off).
struct MapNoise {
  double sigma_px = 0;
  double outlier_fraction = 0;  // [0, 1]
  uint64_t seed = 0;
};
// `maps` must have been computed from `keypoints_2d` (the noise is drawn per pixel and keypoint).
void AddMapNoise(KeypointMaps& maps, const std::vector<Eigen::Vector2d>& keypoints_2d, const MapNoise& noise);

}  // namespace gtforge
