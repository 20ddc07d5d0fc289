// models_info.json quantities (DESIGN.md §4.1) and the BOP model-centring convention.
//
// Centring: BOP wants models/obj_*.ply with the origin at the 3D bbox centre. gtforge keeps
// poses against the model as loaded (cam_from_model) and the BOP writer re-centres the model:
// it writes Centred(mesh) and composes every pose with the offset,
//   cam_from_centred = cam_from_model * CentringOffset(mesh)   (offset = Translation(centre)),
// so p_cam is unchanged: cam_from_model * (p_centred + c) = cam_from_centred * p_centred.
// models_info.json is computed on the centred mesh, so min = -size / 2 there.
#pragma once

#include <Eigen/Core>
#include <vector>

#include "libdata/bop.h"
#include "libdata/mesh.h"
#include "libdata/rigid3.h"

namespace gtforge {

// Diameter (largest vertex-vertex distance, exact), bbox min and size; metres. No symmetries.
ModelInfo ComputeModelInfo(const TriangleMesh& mesh);

// Largest distance between two of `points`: farthest pair over the 3D convex hull vertices
// (CGAL; planar input included), the segment ends for collinear input. O(h^2) in the hull
// vertex count h. 0 for fewer than 2 points.
double Diameter(const std::vector<Eigen::Vector3f>& points);

// Centre of the axis-aligned bounding box, (min + max) / 2.
Eigen::Vector3f BoundingBoxCentre(const TriangleMesh& mesh);

// model_from_centred: the translation by the bbox centre (p_model = p_centred + centre).
Rigid3 CentringOffset(const TriangleMesh& mesh);

// A copy of `mesh` translated so that its bbox centre is the origin.
TriangleMesh Centred(const TriangleMesh& mesh);

}  // namespace gtforge
