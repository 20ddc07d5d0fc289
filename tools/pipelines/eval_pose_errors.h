// `gtforge eval pose`, step 2: every error of every evaluated estimate against every GT of its
// object in its image, as bop_toolkit's eval_calc_errors.py computes them (including its
// shortcuts: ADD, ADD-S and MSSD are +inf when the centres are a diameter or more apart, VSD is
// 1 when the bounding spheres' projections do not overlap). VSD renders the model alone at
// both poses with gtforge's Embree renderer at the frame's K.
#pragma once

#include <map>
#include <memory>
#include <vector>

#include "libdata/camera.h"
#include "libdata/image.h"
#include "libdata/pose_error.h"
#include "libdata/vsd.h"
#include "render/ray_scene.h"
#include "tools/pipelines/eval_pose_inputs.h"
#include "tools/pipelines/progress.h"

namespace gtforge {

// The models the errors need, loaded once: model points (the PLY's vertices, metres), symmetry
// transformations, and the meshes for VSD's renders.
struct PoseEvalModels {
  std::map<int, std::shared_ptr<PosePoints>> points;            // obj_id
  std::map<int, std::vector<ModelSymmetry>> symmetries;          // obj_id
  std::map<int, double> radius;                                  // largest vertex norm (metres)
  std::map<int, bool> symmetric;                                 // has a symmetry: ADD-S for ADD(-S)
  std::map<int, int> mesh_index;                                 // obj_id -> library mesh
  std::unique_ptr<MeshLibrary> library;                          // only when VSD is computed
};

// Loads models/obj_{id}.ply of every object in `in.models_info` that a target names.
PoseEvalModels LoadPoseEvalModels(const PoseEvalInputs& in, bool for_vsd, double max_sym_disc_step = 0.01);

// A pixel rectangle [x0, x1) x [y0, y1) of the image.
struct PixelRect {
  int x0 = 0, y0 = 0, x1 = 0, y1 = 0;
  bool empty() const { return x1 <= x0 || y1 <= y0; }
  int width() const { return x1 - x0; }
  int height() const { return y1 - y0; }
};

// A distance image of `rect` (metres; 0 where nothing was hit or read).
struct RectDistance {
  PixelRect rect;
  DistanceImage dist;
};

// Mesh `mesh` of `library` alone at cam_from_model, rendered at `camera` over the pixels a ball
// of `radius` (metres) about its origin can cover (one pixel of margin): camera z in metres,
// 0 = no hit, and the K of that crop. Outside `rect` a full-frame render has no hit either.
struct RectDepth {
  PixelRect rect;
  ImageF depth;
  Eigen::Matrix3d K = Eigen::Matrix3d::Identity();
};
RectDepth RenderModelDepth(const MeshLibrary& library, int mesh, double radius, const Rigid3& cam_from_model,
                           const PinholeCamera& camera);

// RenderModelDepth of obj_id's model (radius: largest vertex norm) as a distance image.
// The model alone at cam_from_model, rendered at `camera` (the frame's K and size) over the
// pixels its bounding ball (largest vertex norm, one pixel of margin) can cover: only those rays
// can hit it, so the distances equal a full-frame render's.
RectDistance RenderModelDistance(const PoseEvalModels& models, int obj_id, const Rigid3& cam_from_model,
                                 const PinholeCamera& camera);
// VSD (libdata/vsd.h) over the union of the two renders' rectangles; `test` covers the frame.
std::vector<double> VsdOfRenders(const RectDistance& test, const RectDistance& est, const RectDistance& gt,
                                 const VsdParams& params);

// The errors of one estimate against one GT. Metres, pixels, degrees; VSD one per tau.
struct PosePairErrors {
  int gt_id = 0;
  double mssd = 0, mspd = 0, add = 0, adi = 0, proj = 0, re = 0, te = 0;
  std::vector<double> vsd;  // empty when VSD is not computed
};

struct PoseErrorOptions {
  bool vsd = true;
  double vsd_delta = 0.015;  // metres
  std::vector<double> vsd_taus;  // fractions of the diameter; empty: bop19's
  int threads = 1;
};

// errors[i][e]: per image i of `in.images`, per estimate e, the pairs with the GTs of its object
// (in gt order). Parallel over images; the result does not depend on the thread count.
std::vector<std::vector<std::vector<PosePairErrors>>> ComputePoseErrors(const PoseEvalInputs& in,
                                                                        const PoseEvalModels& models,
                                                                        const PoseErrorOptions& options,
                                                                        ProgressReporter& progress);

}  // namespace gtforge
