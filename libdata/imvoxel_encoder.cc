#include "libdata/imvoxel_encoder.h"

#include <stdexcept>
#include <string>

namespace gtforge {

void EncodeImVoxel(const ImVoxelCameras& c, const ImVoxelEncoderOptions& options, Random& ray_rng, Batch& batch) {
  if (c.camera_to_world.empty()) throw std::invalid_argument("ImVoxelNet encoder: no views");
  if (c.stride <= 0 || c.img_width < c.stride || c.img_height < c.stride)
    throw std::invalid_argument("ImVoxelNet encoder: image " + std::to_string(c.img_width) + "x" +
                                std::to_string(c.img_height) + " is smaller than the stride " +
                                std::to_string(c.stride));
  const size_t n = c.camera_to_world.size();
  const int fw = c.img_width / c.stride, fh = c.img_height / c.stride;
  std::vector<float> intrinsic(16), extrinsics, projections_flat;
  for (int k = 0; k < 16; ++k) intrinsic[k] = static_cast<float>(c.intrinsic(k / 4, k % 4));
  std::vector<Projection> projections;
  for (const Eigen::Matrix4d& c2w : c.camera_to_world) {
    const Extrinsic e = ImVoxelExtrinsic(c.axis_align, c2w);
    extrinsics.insert(extrinsics.end(), e.begin(), e.end());
    projections.push_back(ImVoxelProjection(c.intrinsic, e, c.ori_height, c.img_height, c.stride));
    projections_flat.insert(projections_flat.end(), projections.back().begin(), projections.back().end());
  }
  const VoxelGridSpec& g = options.grid;
  std::vector<float> points = GridPoints(g);
  BackProjection bp = BackProject(points, projections, fw, fh);
  const size_t nx = g.n[0], ny = g.n[1], nz = g.n[2];
  SampledRays rays = SampleRays(bp, points, g, options.rays, ray_rng);
  const size_t r = rays.size();
  batch.Add("intrinsic", {4, 4}, std::move(intrinsic));
  batch.Add("extrinsic", {n, 4, 4}, std::move(extrinsics));
  batch.Add("projection", {n, 3, 4}, std::move(projections_flat));
  batch.Add("feature_size", {2}, std::vector<int32_t>{fh, fw});
  batch.Add("points", {3, nx, ny, nz}, std::move(points));
  batch.Add("pixel", {n, nx, ny, nz}, std::move(bp.pixel));
  batch.Add("valid_count", {nx, ny, nz}, std::move(bp.valid_count));
  batch.Add("ray_view", {r}, std::move(rays.view));
  batch.Add("ray_uv", {r, 2}, std::move(rays.uv));
  batch.Add("ray_voxels_met", {r}, std::move(rays.voxels_met));
  batch.Add("ray_voxel", {r, 2}, std::move(rays.voxel));
  batch.Add("ray_ijk", {r, 2, 3}, std::move(rays.ijk));
  batch.Add("ray_xyz", {r, 2, 3}, std::move(rays.xyz));
  batch.info.emplace_back("ray_candidates", std::to_string(rays.candidates));
}

}  // namespace gtforge
