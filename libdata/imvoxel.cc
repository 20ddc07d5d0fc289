#include "libdata/imvoxel.h"

#include <Eigen/LU>
#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>

namespace gtforge {

void VoxelGridSpec::Check() const {
  static const char* axes[3] = {"x", "y", "z"};
  for (int a = 0; a < 3; ++a) {
    if (n[a] < 1 || n[a] > 1024)
      throw std::invalid_argument(std::string("voxel grid: n_voxels ") + axes[a] + " must be in [1, 1024], got " +
                                  std::to_string(n[a]));
    if (!(voxel_size[a] > 0) || !std::isfinite(voxel_size[a]))
      throw std::invalid_argument(std::string("voxel grid: voxel_size ") + axes[a] + " must be finite and > 0");
    if (!std::isfinite(origin[a]))
      throw std::invalid_argument(std::string("voxel grid: origin ") + axes[a] + " must be finite");
  }
}

std::vector<float> GridPoints(const VoxelGridSpec& grid) {
  grid.Check();
  const size_t count = grid.count();
  std::vector<float> points(3 * count);
  for (int a = 0; a < 3; ++a) {
    // torch: new_origin = origin - n_voxels / 2. * voxel_size; points * voxel_size + new_origin
    const float new_origin = grid.origin[a] - static_cast<float>(grid.n[a]) / 2.0f * grid.voxel_size[a];
    float* out = points.data() + a * count;
    for (int i = 0; i < grid.n[0]; ++i)
      for (int j = 0; j < grid.n[1]; ++j)
        for (int k = 0; k < grid.n[2]; ++k) {
          const int idx = a == 0 ? i : a == 1 ? j : k;
          *out++ = static_cast<float>(idx) * grid.voxel_size[a] + new_origin;
        }
  }
  return points;
}

Extrinsic ImVoxelExtrinsic(const Eigen::Matrix4d& axis_align, const Eigen::Matrix4d& camera_to_world) {
  // numpy: axis_align_matrix.astype(float32) @ extrinsics[i] (float64) -> float64; inv; astype(float32)
  const Eigen::Matrix4d a32 = axis_align.cast<float>().cast<double>();
  const Eigen::Matrix4d world_from_cam = a32 * camera_to_world;
  const Eigen::Matrix4d inv = world_from_cam.inverse();
  if (!inv.allFinite())
    throw std::invalid_argument("ImVoxelNet extrinsic: axis_align @ camera_to_world is not invertible");
  Extrinsic e;
  for (int r = 0; r < 4; ++r)
    for (int c = 0; c < 4; ++c) e[r * 4 + c] = static_cast<float>(inv(r, c));
  return e;
}

Projection ImVoxelProjection(const Eigen::Matrix4d& intrinsic, const Extrinsic& extrinsic, int ori_height,
                             int img_height, int stride) {
  if (ori_height <= 0 || img_height <= 0 || stride <= 0)
    throw std::invalid_argument("ImVoxelNet projection: ori_height, img_height and stride must be > 0");
  // ratio = ori_shape[0] / (img_shape[0] / stride) in Python floats, applied to a float32 tensor.
  const double ratio = static_cast<double>(ori_height) / (static_cast<double>(img_height) / stride);
  const float ratio32 = static_cast<float>(ratio);
  float k[3][3];
  for (int r = 0; r < 3; ++r)
    for (int c = 0; c < 3; ++c) {
      k[r][c] = static_cast<float>(intrinsic(r, c));
      if (r < 2) k[r][c] /= ratio32;
    }
  Projection p;
  for (int r = 0; r < 3; ++r)
    for (int c = 0; c < 4; ++c) {
      float sum = 0.0f;
      for (int m = 0; m < 3; ++m) sum += k[r][m] * extrinsic[m * 4 + c];
      p[r * 4 + c] = sum;
    }
  return p;
}

BackProjection BackProject(const std::vector<float>& points, const std::vector<Projection>& projections,
                           int width, int height) {
  if (points.size() % 3 != 0) throw std::invalid_argument("back-projection: points must be 3 x N");
  if (width <= 0 || height <= 0) throw std::invalid_argument("back-projection: feature map must be non-empty");
  BackProjection bp;
  bp.views = static_cast<int>(projections.size());
  bp.width = width;
  bp.height = height;
  bp.voxels = points.size() / 3;
  const size_t n = bp.voxels;
  bp.pixel.assign(projections.size() * n, -1);
  bp.depth.assign(projections.size() * n, 0.0f);
  bp.valid_count.assign(n, 0);
  const float* px = points.data();
  const float* py = px + n;
  const float* pz = py + n;
  const float w = static_cast<float>(width), h = static_cast<float>(height);
  for (size_t view = 0; view < projections.size(); ++view) {
    const Projection& p = projections[view];
    int32_t* pixel = bp.pixel.data() + view * n;
    float* depth = bp.depth.data() + view * n;
    for (size_t i = 0; i < n; ++i) {
      const float x = p[0] * px[i] + p[1] * py[i] + p[2] * pz[i] + p[3];
      const float y = p[4] * px[i] + p[5] * py[i] + p[6] * pz[i] + p[7];
      const float z = p[8] * px[i] + p[9] * py[i] + p[10] * pz[i] + p[11];
      depth[i] = z;
      const float u = std::nearbyint(x / z);  // the default rounding mode: half to even
      const float v = std::nearbyint(y / z);
      if (z > 0 && u >= 0 && v >= 0 && u < w && v < h) {  // false for NaN and inf too
        pixel[i] = static_cast<int32_t>(v) * width + static_cast<int32_t>(u);
        ++bp.valid_count[i];
      }
    }
  }
  return bp;
}

namespace {

struct RayAccumulator {
  int32_t count = 0, first = -1, last = -1;
  float first_z = 0, last_z = 0;
};

}  // namespace

SampledRays SampleRays(const BackProjection& bp, const std::vector<float>& points, const VoxelGridSpec& grid,
                       size_t n_rays, Random& rng) {
  if (points.size() != 3 * bp.voxels || grid.count() != bp.voxels)
    throw std::invalid_argument("ray sampling: points, grid and back-projection disagree in size");
  const size_t pixels = static_cast<size_t>(bp.width) * bp.height;
  std::vector<RayAccumulator> acc(pixels);
  std::vector<int64_t> candidates;  // view * pixels + pixel
  std::vector<RayAccumulator> all;  // the candidates' accumulators, in candidate order
  for (int view = 0; view < bp.views; ++view) {
    std::fill(acc.begin(), acc.end(), RayAccumulator{});
    const int32_t* pixel = bp.pixel.data() + static_cast<size_t>(view) * bp.voxels;
    const float* depth = bp.depth.data() + static_cast<size_t>(view) * bp.voxels;
    for (size_t i = 0; i < bp.voxels; ++i) {  // increasing voxel index: ties resolved as documented
      if (pixel[i] < 0) continue;
      RayAccumulator& a = acc[static_cast<size_t>(pixel[i])];
      const int32_t v = static_cast<int32_t>(i);
      if (a.count++ == 0) {
        a.first = a.last = v;
        a.first_z = a.last_z = depth[i];
        continue;
      }
      if (depth[i] < a.first_z) a.first = v, a.first_z = depth[i];
      if (depth[i] >= a.last_z) a.last = v, a.last_z = depth[i];
    }
    for (size_t p = 0; p < pixels; ++p)
      if (acc[p].count >= 2) {
        candidates.push_back(static_cast<int64_t>(view) * static_cast<int64_t>(pixels) + static_cast<int64_t>(p));
        all.push_back(acc[p]);
      }
  }
  SampledRays rays;
  rays.candidates = candidates.size();
  if (candidates.empty() || n_rays == 0) return rays;
  std::vector<uint32_t> pick;
  if (candidates.size() >= n_rays) {
    pick = RandomSubset(candidates.size(), n_rays, rng);
  } else {
    pick.resize(n_rays);
    for (auto& c : pick) c = static_cast<uint32_t>(rng.Below(candidates.size()));
  }
  const int ny = grid.n[1], nz = grid.n[2];
  for (uint32_t c : pick) {
    const RayAccumulator& a = all[c];
    const int64_t view = candidates[c] / static_cast<int64_t>(pixels);
    const int64_t p = candidates[c] % static_cast<int64_t>(pixels);
    rays.view.push_back(static_cast<int32_t>(view));
    rays.uv.push_back(static_cast<int32_t>(p % bp.width));
    rays.uv.push_back(static_cast<int32_t>(p / bp.width));
    rays.voxels_met.push_back(a.count);
    for (int32_t v : {a.first, a.last}) {
      rays.voxel.push_back(v);
      rays.ijk.push_back(v / (ny * nz));
      rays.ijk.push_back(v / nz % ny);
      rays.ijk.push_back(v % nz);
      for (int axis = 0; axis < 3; ++axis) rays.xyz.push_back(points[axis * bp.voxels + static_cast<size_t>(v)]);
    }
  }
  return rays;
}

}  // namespace gtforge
