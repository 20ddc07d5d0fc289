#include "tools/pipelines/eval_pose_errors.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <set>
#include <stdexcept>

#include "formats/dataset_paths.h"
#include "formats/image_io.h"
#include "formats/mesh_io.h"
#include "formats/ply_reader.h"
#include "libdata/parallel.h"
#include "libdata/vsd.h"
#include "render/renderer.h"

namespace gtforge {

namespace fs = std::filesystem;

namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

// The vertices of a PLY in file units (mm), as bop_toolkit's inout.load_ply gives "pts".
std::vector<Eigen::Vector3d> PlyVertices(const fs::path& path, double scale) {
  const PlyData ply = ReadPlyData(path);
  const PlyData::Element* v = ply.Find("vertex");
  if (!v || !v->scalars.count("x") || !v->scalars.count("y") || !v->scalars.count("z") || v->count == 0)
    throw std::runtime_error(path.string() + ": no vertex x, y, z");
  std::vector<Eigen::Vector3d> pts(v->count);
  for (size_t i = 0; i < v->count; ++i) {
    pts[i] = Eigen::Vector3d(v->scalars.at("x")[i], v->scalars.at("y")[i], v->scalars.at("z")[i]) * scale;
    if (!pts[i].allFinite()) throw std::runtime_error(path.string() + ": vertex " + std::to_string(i) + " is not finite");
  }
  return pts;
}

PixelRect Union(const PixelRect& a, const PixelRect& b) {
  if (a.empty()) return b;
  if (b.empty()) return a;
  return {std::min(a.x0, b.x0), std::min(a.y0, b.y0), std::max(a.x1, b.x1), std::max(a.y1, b.y1)};
}

// Pixels that a ball of `radius` about camera point `c` can cover (with a pixel of margin):
// over the ball X/Z lies in [(X0 - R) / (Z0 -+ R), (X0 + R) / (Z0 -+ R)] (the nearer Z where
// the numerator can be of the sign that makes the ratio extreme). The whole image when the
// ball reaches the camera plane.
PixelRect BallRect(const Eigen::Vector3d& c, double radius, const PinholeCamera& cam) {
  const PixelRect full{0, 0, cam.width, cam.height};
  const double near = c.z() - radius, far = c.z() + radius;
  if (!(near > 1e-9)) return full;
  auto range = [&](double x0, double f, double pp, int size, int& lo, int& hi) {
    const double a = x0 - radius, b = x0 + radius;
    const double min_ratio = a / (a <= 0 ? near : far), max_ratio = b / (b >= 0 ? near : far);
    lo = static_cast<int>(std::clamp(std::floor(f * min_ratio + pp) - 1, 0.0, static_cast<double>(size)));
    hi = static_cast<int>(std::clamp(std::ceil(f * max_ratio + pp) + 2, 0.0, static_cast<double>(size)));
  };
  PixelRect r;
  range(c.x(), cam.fx, cam.cx, cam.width, r.x0, r.x1);
  range(c.y(), cam.fy, cam.cy, cam.height, r.y0, r.y1);
  return r;
}

}  // namespace

RectDepth RenderModelDepth(const MeshLibrary& library, int mesh, double radius, const Rigid3& cam_from_model,
                           const PinholeCamera& cam) {
  RectDepth out;
  out.rect = BallRect(cam_from_model.translation, radius, cam);
  if (out.rect.empty()) return out;
  PinholeCamera crop = cam;
  crop.cx -= out.rect.x0;
  crop.cy -= out.rect.y0;
  crop.width = out.rect.width();
  crop.height = out.rect.height();
  const RayScene scene(library, {MeshInstance{mesh, cam_from_model}});
  RenderOptions ro;
  ro.rgb = false;
  ro.threads = 1;
  out.depth = RenderFrame(scene, crop, Rigid3(), ro).depth;
  out.K = crop.K();
  return out;
}

RectDistance RenderModelDistance(const PoseEvalModels& m, int obj_id, const Rigid3& cam_from_model, const PinholeCamera& cam) {
  RectDepth d = RenderModelDepth(*m.library, m.mesh_index.at(obj_id), m.radius.at(obj_id), cam_from_model, cam);
  RectDistance out;
  out.rect = d.rect;
  if (!d.rect.empty()) out.dist = DepthToDistance(d.depth, d.K);
  return out;
}

namespace {

// `src` cut or zero-padded to `rect`.
DistanceImage Place(const RectDistance& src, const PixelRect& rect) {
  DistanceImage out(rect.width(), rect.height());
  const PixelRect r{std::max(rect.x0, src.rect.x0), std::max(rect.y0, src.rect.y0), std::min(rect.x1, src.rect.x1),
                    std::min(rect.y1, src.rect.y1)};
  for (int y = r.y0; y < r.y1; ++y)
    for (int x = r.x0; x < r.x1; ++x) out.at(x - rect.x0, y - rect.y0) = src.dist.at(x - src.rect.x0, y - src.rect.y0);
  return out;
}

}  // namespace

std::vector<double> VsdOfRenders(const RectDistance& test, const RectDistance& est, const RectDistance& gt,
                                 const VsdParams& params) {
  // Pixels outside both renders' rectangles are in neither silhouette: VSD ignores them.
  const PixelRect rect = Union(est.rect, gt.rect);
  return VsdErrors(Place(test, rect), Place(est, rect), Place(gt, rect), params);
}

PoseEvalModels LoadPoseEvalModels(const PoseEvalInputs& in, bool for_vsd, double max_sym_disc_step) {
  std::set<int> used;
  for (const PoseEvalImage& im : in.images)
    for (const auto& [obj_id, n] : im.inst_count) used.insert(obj_id);
  const DatasetPaths paths(in.dataset, DatasetLayout::kBop);
  PoseEvalModels m;
  std::vector<TriangleMesh> meshes;
  for (int obj_id : used) {
    const ModelInfo& info = in.models_info.at(obj_id);
    const fs::path path = paths.ModelPath(obj_id);
    m.points[obj_id] = std::make_shared<PosePoints>(PlyVertices(path, 1e-3));
    m.symmetries[obj_id] = SymmetryTransformations(info, max_sym_disc_step);
    double radius = 0;
    for (const Eigen::Vector3d& p : m.points[obj_id]->points) radius = std::max(radius, p.norm());
    m.radius[obj_id] = radius;
    m.symmetric[obj_id] = !info.symmetries_discrete.empty() || !info.symmetries_continuous.empty();
    if (for_vsd) {
      m.mesh_index[obj_id] = static_cast<int>(meshes.size());
      meshes.push_back(LoadMesh(path, 1e-3));
    }
  }
  if (for_vsd) m.library = std::make_unique<MeshLibrary>(std::move(meshes));
  return m;
}

std::vector<std::vector<std::vector<PosePairErrors>>> ComputePoseErrors(const PoseEvalInputs& in,
                                                                        const PoseEvalModels& models,
                                                                        const PoseErrorOptions& o,
                                                                        ProgressReporter& progress) {
  const std::vector<double> taus = o.vsd_taus.empty() ? Bop19VsdTaus() : o.vsd_taus;
  if (o.vsd && !models.library) throw std::invalid_argument("ComputePoseErrors: VSD needs the models' meshes");
  std::vector<std::vector<std::vector<PosePairErrors>>> out(in.images.size());
  ProgressTask task(progress, "pose errors", static_cast<long long>(in.counts.evaluated));
  ParallelFor(static_cast<int>(in.images.size()), o.threads, [&](int i) {
    const PoseEvalImage& im = in.images[i];
    const Eigen::Matrix3d& K = im.camera.K;
    const PinholeCamera cam = PinholeCamera::FromK(K, in.width, in.height);
    RectDistance test_dist;
    std::map<int, RectDistance> gt_dist;  // gt_id -> rendered distance image, on first use
    if (o.vsd && !im.estimates.empty()) {
      const Image16 raw = ReadPng16(im.depth_path);
      if (raw.width != in.width || raw.height != in.height)
        throw std::runtime_error(im.depth_path.string() + ": " + std::to_string(raw.width) + "x" +
                                 std::to_string(raw.height) + ", expected camera.json's " + std::to_string(in.width) +
                                 "x" + std::to_string(in.height));
      test_dist = {PixelRect{0, 0, in.width, in.height}, TestDistance(raw, im.camera.depth_scale, K)};
    }
    auto& im_out = out[i];
    im_out.resize(im.estimates.size());
    for (size_t e = 0; e < im.estimates.size(); ++e) {
      const PoseEvalEstimate& est = im.estimates[e];
      const ModelInfo& info = in.models_info.at(est.obj_id);
      const PosePoints& pts = *models.points.at(est.obj_id);
      const std::vector<ModelSymmetry>& syms = models.symmetries.at(est.obj_id);
      RectDistance est_dist;
      bool rendered = false;
      for (size_t g = 0; g < im.gt.size(); ++g) {
        if (im.gt[g].obj_id != est.obj_id) continue;
        const Rigid3& gt = im.gt[g].cam_from_model;
        PosePairErrors p;
        p.gt_id = static_cast<int>(g);
        const bool spheres_overlap = (est.cam_from_model.translation - gt.translation).norm() < info.diameter;
        p.mssd = spheres_overlap ? MssdError(est.cam_from_model, gt, pts, syms) : kInf;
        p.mspd = MspdError(est.cam_from_model, gt, K, pts, syms);
        p.add = spheres_overlap ? AddError(est.cam_from_model, gt, pts) : kInf;
        p.adi = spheres_overlap ? AdiError(est.cam_from_model, gt, pts) : kInf;
        p.proj = ProjError(est.cam_from_model, gt, K, pts);
        p.re = RotationErrorDeg(est.cam_from_model.rotation, gt.rotation);
        p.te = TranslationError(est.cam_from_model.translation, gt.translation);
        if (o.vsd) {
          if (!SphereProjectionsOverlap(0.5 * info.diameter, est.cam_from_model.translation, gt.translation)) {
            p.vsd.assign(taus.size(), 1.0);
          } else {
            if (!rendered) est_dist = RenderModelDistance(models, est.obj_id, est.cam_from_model, cam);
            rendered = true;
            auto it = gt_dist.find(p.gt_id);
            if (it == gt_dist.end()) it = gt_dist.emplace(p.gt_id, RenderModelDistance(models, est.obj_id, gt, cam)).first;
            p.vsd = VsdOfRenders(test_dist, est_dist, it->second, VsdParams{o.vsd_delta, taus, info.diameter});
          }
        }
        im_out[e].push_back(std::move(p));
      }
      task.Advance();
    }
  });
  return out;
}

}  // namespace gtforge
