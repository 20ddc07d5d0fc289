// gtforge.render_depth: one model alone at a pose, rendered by the code `eval pose` uses for VSD
// (tools/pipelines/eval_pose_errors.h, RenderModelDepth), so that other tools (bop_toolkit's
// pose_error.vsd, via scripts/compare_bop_toolkit.py --vsd) can be fed gtforge's renders.
// Called from gtforge_module.cc's PYBIND11_MODULE.
#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>

#include <algorithm>
#include <map>
#include <memory>
#include <string>
#include <vector>

#include "formats/mesh_io.h"
#include "tools/pipelines/eval_pose_errors.h"

namespace py = pybind11;

namespace gtforge {

namespace {

using DoubleArray = py::array_t<double, py::array::c_style | py::array::forcecast>;

struct LoadedModel {
  std::unique_ptr<MeshLibrary> library;
  double radius = 0;  // largest vertex norm, metres
};

// Models loaded once per path, for the life of the module.
const LoadedModel& Model(const std::string& path) {
  static std::map<std::string, LoadedModel> cache;
  auto it = cache.find(path);
  if (it != cache.end()) return it->second;
  std::vector<TriangleMesh> meshes{LoadMesh(path, 1e-3)};
  LoadedModel m;
  for (const Eigen::Vector3f& v : meshes[0].vertices) m.radius = std::max(m.radius, v.cast<double>().norm());
  m.library = std::make_unique<MeshLibrary>(std::move(meshes));
  return cache.emplace(path, std::move(m)).first->second;
}

const double* Values(const DoubleArray& a, py::ssize_t n, const char* what) {
  if (a.size() != n) throw std::invalid_argument(std::string(what) + ": expected " + std::to_string(n) + " values");
  for (py::ssize_t i = 0; i < n; ++i)
    if (!std::isfinite(a.data()[i])) throw std::invalid_argument(std::string(what) + ": values must be finite");
  return a.data();
}

py::array_t<double> RenderDepth(const std::string& model_path, const DoubleArray& R, const DoubleArray& t_mm,
                               const DoubleArray& K, int width, int height) {
  const double* r = Values(R, 9, "R");
  const double* t = Values(t_mm, 3, "t");
  const double* k = Values(K, 9, "K");
  PinholeCamera cam;
  cam.fx = k[0];
  cam.fy = k[4];
  cam.cx = k[2];
  cam.cy = k[5];
  cam.width = width;
  cam.height = height;
  cam.Check();
  if (k[1] != 0 || k[3] != 0 || k[6] != 0 || k[7] != 0 || k[8] != 1)
    throw std::invalid_argument("K: expected [[fx, 0, cx], [0, fy, cy], [0, 0, 1]]");
  Rigid3 pose;
  for (int i = 0; i < 9; ++i) pose.rotation(i / 3, i % 3) = r[i];
  pose.translation = Eigen::Vector3d(t[0], t[1], t[2]) * 1e-3;
  if ((pose.rotation * pose.rotation.transpose() - Eigen::Matrix3d::Identity()).norm() > 1e-6 ||
      pose.rotation.determinant() < 0)
    throw std::invalid_argument("R: expected a rotation matrix");
  const LoadedModel& m = Model(model_path);
  RectDepth d;
  {
    py::gil_scoped_release release;
    d = RenderModelDepth(*m.library, 0, m.radius, pose, cam);
  }
  // double, so that mm holds the float metres of the render exactly enough (float mm would round
  // them by up to 3e-5 mm at 1 m, enough to move a pixel across VSD's tau threshold).
  py::array_t<double> out({static_cast<py::ssize_t>(height), static_cast<py::ssize_t>(width)});
  double* o = out.mutable_data();
  std::fill(o, o + static_cast<size_t>(width) * height, 0.0);
  for (int y = d.rect.y0; y < d.rect.y1; ++y)
    for (int x = d.rect.x0; x < d.rect.x1; ++x)
      o[static_cast<size_t>(y) * width + x] = d.depth.at(x - d.rect.x0, y - d.rect.y0) * 1e3;
  return out;
}

}  // namespace

void AddRenderBindings(py::module_& m) {
  m.def("render_depth", &RenderDepth, py::arg("model_ply_path"), py::arg("R"), py::arg("t_mm"), py::arg("K"),
        py::arg("width"), py::arg("height"),
        "The model (a PLY in mm) alone at pose (R, t_mm), rendered at K by gtforge's Embree renderer exactly\n"
        "as `gtforge eval pose` renders it for VSD. Returns float64 (height, width): camera z in mm (the\n"
        "render's float metres times 1000 in double), 0 where nothing is hit. Models are loaded once per path.");
}

}  // namespace gtforge
