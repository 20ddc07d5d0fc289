#include "tools/pipelines/decode.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <sstream>

#include "annotate/keypoint_pose.h"
#include "formats/atomic_file.h"
#include "formats/bop_io.h"
#include "formats/output_folder.h"
#include "libdata/parallel.h"
#include "libdata/random.h"
#include "render/renderer.h"
#include "tools/pipelines/decode_inputs.h"
#include "tools/pipelines/decode_show.h"
#include "tools/pipelines/usage_error.h"

namespace gtforge {

namespace fs = std::filesystem;

namespace {

void CheckOptions(const DecodeOptions& o) {
  if (o.dataset.empty()) throw UsageError("DATASET: required");
  if (o.from_gt == !o.maps_dir.empty()) throw UsageError("give exactly one of --maps DIR and --from-gt");
  if (o.output.empty()) throw UsageError("-o,--output: required (the results CSV)");
  if (o.decoder != "distance" && o.decoder != "vector") throw UsageError("--decoder: distance or vector");
  if (o.pnp != "epnp" && o.pnp != "sqpnp") throw UsageError("--pnp: epnp or sqpnp");
  if (!o.from_gt && (o.noise.sigma_px > 0 || o.noise.outlier_fraction > 0))
    throw UsageError("--noise-px / --outliers: only with --from-gt");
  try {
    o.voting.Check();
  } catch (const std::invalid_argument& e) {
    throw UsageError(e.what());
  }
}

// The model's surface visible at `pose` inside `mask`: its rendered depth back-projected, in the
// model frame (at most ~2000 points, evenly spaced). Only the mask's bounding box is rendered,
// with the principal point shifted into it.
std::vector<Eigen::Vector3d> VisibleModelPoints(const MeshLibrary& library, int mesh, const Rigid3& pose,
                                                const PinholeCamera& cam, const Image8& mask) {
  int x0 = mask.width, y0 = mask.height, x1 = -1, y1 = -1;
  for (int y = 0; y < mask.height; ++y)
    for (int x = 0; x < mask.width; ++x)
      if (mask.at(x, y)) x0 = std::min(x0, x), y0 = std::min(y0, y), x1 = std::max(x1, x), y1 = std::max(y1, y);
  if (x1 < 0) return {};
  PinholeCamera box = cam;
  box.cx -= x0;
  box.cy -= y0;
  box.width = x1 - x0 + 1;
  box.height = y1 - y0 + 1;
  const RayScene scene(library, {MeshInstance{mesh, pose}});
  RenderOptions ro;
  ro.rgb = false;
  const FrameBuffers fb = RenderFrame(scene, box, Rigid3(), ro);
  std::vector<Eigen::Vector3d> cam_points;
  for (int y = 0; y < box.height; ++y)
    for (int x = 0; x < box.width; ++x)
      if (fb.instance.at(x, y) == 0 && mask.at(x + x0, y + y0)) cam_points.push_back(box.RayDirection(x, y) * fb.depth.at(x, y));
  const Rigid3 model_from_cam = Inverse(pose);
  const size_t step = cam_points.size() / 2000 + 1;
  std::vector<Eigen::Vector3d> out;
  for (size_t i = 0; i < cam_points.size(); i += step) out.push_back(model_from_cam * cam_points[i]);
  return out;
}

struct FrameInputs {
  Image8 mask;
  KeypointMaps maps;
};

void DecodeInstance(const DecodeDataset& d, const DecodeFrame& f, const DecodeOptions& o, const MeshLibrary& library,
                    const std::map<int, int>& mesh_of, const ImageF& depth, DecodedInstance& r) {
  const DecodeModel& model = d.models.at(r.obj_id);
  const Rigid3& gt_pose = f.gt[r.gt_id].cam_from_model;
  const int w = d.camera.camera.width, h = d.camera.camera.height;
  const PinholeCamera cam = PinholeCamera::FromK(f.camera.K, w, h);
  const bool distances = o.decoder == "distance";
  r.diameter = model.diameter;
  if (!f.gt_info.empty()) r.visib_fract = f.gt_info[r.gt_id].visib_fract;
  if (model.keypoints.empty()) return void(r.skipped = "no keypoints for the object");
  r.gt_keypoints_2d = ProjectPoints(f.camera.K, gt_pose, model.keypoints);
  FrameInputs in;
  if (o.from_gt) {
    in.mask = ReadVisibleMask(f, r.gt_id);
    if (in.mask.width != w || in.mask.height != h)
      throw std::runtime_error("mask_visib of scene " + std::to_string(f.scene_id) + " image " +
                               std::to_string(f.im_id) + ": not camera.json's size");
    KeypointTargets t = ComputeKeypointTargets(f.camera.K, gt_pose, model.keypoints, in.mask, distances, !distances);
    MapNoise noise = o.noise;
    noise.seed = Random::For({o.noise.seed, static_cast<uint64_t>(f.scene_id), static_cast<uint64_t>(f.im_id),
                              static_cast<uint64_t>(r.gt_id)}).NextU64();
    AddMapNoise(t.maps, t.keypoints_2d, noise);
    in.maps = std::move(t.maps);
  } else {
    const fs::path path = InstanceMapsPath(o.maps_dir, f.scene_id, f.im_id, r.gt_id);
    if (!fs::exists(path)) return void(r.skipped = "no maps file");
    in.maps = ReadInstanceMaps(path, w, h, static_cast<int>(model.keypoints.size()), distances);
    in.mask = Image8(w, h, 1, 0);
    for (const Eigen::Vector2f& p : in.maps.pixels) in.mask.at(static_cast<int>(p.x()), static_cast<int>(p.y())) = 1;
  }
  r.mask_pixels = in.maps.pixel_count();
  if (r.mask_pixels == 0) return void(r.skipped = "empty mask");
  if (r.mask_pixels < o.min_pixels) return void(r.skipped = "mask under --min-pixels");

  const auto start = std::chrono::steady_clock::now();
  std::vector<VotedKeypoint> voted;
  try {
    voted = distances ? VoteKeypointsByDistance(in.maps, o.voting) : VoteKeypointsByVector(in.maps, o.voting);
  } catch (const std::invalid_argument& e) {
    const std::string m = e.what();
    return void(r.skipped = m.find("not finite") != std::string::npos ? "non-finite value in the maps" : m);
  }
  double err_sum = 0;
  for (size_t k = 0; k < voted.size(); ++k) {
    r.keypoints_2d.push_back(voted[k].point);
    // A keypoint without support gets no weight in the PnP.
    r.covariances.push_back(voted[k].hypotheses > 0 ? voted[k].covariance : Eigen::Matrix2d::Identity() * 1e8);
    r.confidence += voted[k].confidence / voted.size();
    r.mean_inliers += static_cast<double>(voted[k].inliers) / voted.size();
    const double e = (voted[k].point - r.gt_keypoints_2d[k]).norm();
    err_sum += e;
    r.keypoint_error_max_px = std::max(r.keypoint_error_max_px, e);
  }
  r.keypoint_error_px = err_sum / voted.size();
  try {
    const KeypointPose kp = SolveKeypointPose(model.keypoints, r.keypoints_2d, f.camera.K, ParsePnpMethod(o.pnp),
                                              o.weighted_pnp ? r.covariances : std::vector<Eigen::Matrix2d>{});
    r.pnp_pose = r.pose = kp.refined.cam_from_model;
    r.pnp_rms_px = kp.refined.rms_px;
  } catch (const std::exception& e) {
    return void(r.skipped = "PnP failed");
  }
  if (o.icp && !depth.empty()) {
    const std::vector<Eigen::Vector3d> source = VisibleModelPoints(library, mesh_of.at(r.obj_id), r.pnp_pose, cam, in.mask);
    const DepthCloud target = BackProjectDepth(depth, in.mask, f.camera.K);
    IcpOptions io = o.icp_options;
    io.max_distance = std::max(io.max_distance, o.icp_start_fraction * model.diameter);
    const IcpResult icp = PointToPlaneIcp(source, r.pnp_pose, target, f.camera.K, io);
    r.pose = icp.cam_from_model;
    r.icp_pairs = icp.pairs;
    r.icp_rms_before_mm = icp.rms_before < 0 ? -1 : 1e3 * icp.rms_before;
    r.icp_rms_after_mm = icp.rms_after < 0 ? -1 : 1e3 * icp.rms_after;
  }
  r.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  r.te_pnp_mm = 1e3 * (r.pnp_pose.translation - gt_pose.translation).norm();
  r.te_mm = 1e3 * (r.pose.translation - gt_pose.translation).norm();
  r.add_pnp = AddError(r.pnp_pose, gt_pose, *model.vertices);
  r.add = AddError(r.pose, gt_pose, *model.vertices);
}

std::string Num(double v) {
  char b[32];
  std::snprintf(b, sizeof b, "%.6g", v);
  return b;
}

}  // namespace

std::string DecodeDiagnosticsCsv(const std::vector<DecodedInstance>& instances) {
  std::ostringstream s;
  s << "scene_id,im_id,gt_id,obj_id,status,mask_pixels,visib_fract,kp_err_mean_px,kp_err_max_px,confidence,"
       "mean_inliers,pnp_rms_px,icp_pairs,icp_rms_before_mm,icp_rms_after_mm,te_pnp_mm,te_mm,add_pnp_mm,add_mm,"
       "add_correct,seconds\n";
  for (const DecodedInstance& r : instances) {
    const bool ok = r.skipped.empty();
    s << r.scene_id << ',' << r.im_id << ',' << r.gt_id << ',' << r.obj_id << ','
      << (ok ? "ok" : "skipped: " + r.skipped) << ',' << r.mask_pixels << ',' << Num(r.visib_fract) << ','
      << Num(r.keypoint_error_px) << ',' << Num(r.keypoint_error_max_px) << ',' << Num(r.confidence) << ','
      << Num(r.mean_inliers) << ',' << Num(r.pnp_rms_px) << ',' << r.icp_pairs << ',' << Num(r.icp_rms_before_mm) << ','
      << Num(r.icp_rms_after_mm) << ',' << Num(r.te_pnp_mm) << ',' << Num(r.te_mm) << ','
      << Num(ok ? 1e3 * r.add_pnp : -1) << ',' << Num(ok ? 1e3 * r.add : -1) << ','
      << (ok ? (r.add < 0.1 * r.diameter ? "1" : "0") : "") << ',' << Num(r.seconds) << '\n';
  }
  return s.str();
}

DecodeSummary RunDecode(const DecodeOptions& o, ProgressReporter& progress) {
  CheckOptions(o);
  CheckOutputFilePath(o.output);
  const fs::path folder = o.output.has_parent_path() ? o.output.parent_path() : fs::path(".");
  const std::string diag_name = o.output.stem().string() + "_diagnostics.csv";
  StagedParts staged(folder, {o.output.filename(), diag_name}, o.overwrite, StagedParts::RootCheck::kAnyFolder);
  std::unique_ptr<StagedFolder> show;
  if (!o.show_dir.empty()) show = std::make_unique<StagedFolder>(o.show_dir, StagedFolder::Options{o.overwrite});
  if (!o.from_gt && !fs::is_directory(o.maps_dir)) throw std::runtime_error(o.maps_dir.string() + ": no such folder (--maps)");

  const DecodeDataset d = ReadDecodeDataset(o.dataset, o.split, o.keypoints_path, progress);
  std::vector<TriangleMesh> meshes;
  std::map<int, int> mesh_of;
  for (const auto& [obj_id, m] : d.models) mesh_of[obj_id] = static_cast<int>(meshes.size()), meshes.push_back(m.mesh);
  const MeshLibrary library(std::move(meshes));

  std::vector<std::vector<DecodedInstance>> per_frame(d.frames.size());
  long long total = 0;
  for (const DecodeFrame& f : d.frames) total += f.gt.size();
  ProgressTask task(progress, "decode", total);
  ParallelFor(static_cast<int>(d.frames.size()), o.threads, [&](int i) {
    const DecodeFrame& f = d.frames[i];
    const ImageF depth = o.icp ? ReadDepthMetres(f) : ImageF();
    for (size_t g = 0; g < f.gt.size(); ++g) {
      DecodedInstance r;
      r.scene_id = f.scene_id;
      r.im_id = f.im_id;
      r.gt_id = static_cast<int>(g);
      r.obj_id = f.gt[g].obj_id;
      DecodeInstance(d, f, o, library, mesh_of, depth, r);
      per_frame[i].push_back(std::move(r));
      task.Advance();
    }
  });
  task.Finish();

  DecodeSummary s;
  std::vector<BopPoseResult> results;
  for (const std::vector<DecodedInstance>& frame : per_frame) {
    double seconds = 0;
    for (const DecodedInstance& r : frame) seconds += r.seconds;
    for (const DecodedInstance& r : frame) {
      s.instances.push_back(r);
      if (!r.skipped.empty()) {
        ++s.skipped[r.skipped];
        continue;
      }
      ++s.decoded;
      BopPoseResult b;
      b.scene_id = r.scene_id;
      b.im_id = r.im_id;
      b.obj_id = r.obj_id;
      b.score = r.confidence;
      b.cam_from_model = r.pose;
      b.time = seconds;
      results.push_back(b);
    }
  }
  WriteBopResults(staged.path(o.output.filename()), results);
  WriteFileAtomic(staged.path(diag_name), DecodeDiagnosticsCsv(s.instances));
  if (show) {
    WriteDecodeOverlays(show->path(), d, s.instances, o.threads);
    show->Commit();
    s.show = o.show_dir;
  }
  staged.Commit();
  s.results = o.output;
  s.diagnostics = folder / diag_name;
  for (const auto& [reason, n] : s.skipped) progress.Note(std::to_string(n) + " instances skipped: " + reason);
  return s;
}

}  // namespace gtforge
