#include "formats/multiview_io.h"

#include <Eigen/LU>
#include <algorithm>
#include <cmath>
#include <cstring>
#include <fstream>
#include <opencv2/core.hpp>
#include <opencv2/imgproc.hpp>
#include <regex>
#include <sstream>
#include <stdexcept>

#include "formats/image_io.h"
#include "formats/json_reader.h"
#include "formats/npy.h"
#include "libdata/scannet_det_classes.h"

namespace gtforge {
namespace fs = std::filesystem;

namespace {

[[noreturn]] void Fail(const fs::path& where, const std::string& what) {
  throw std::runtime_error(where.string() + ": " + what);
}

Eigen::Matrix4d MatrixFromNumbers(const std::vector<double>& v) {
  Eigen::Matrix4d m;
  for (int k = 0; k < 16; ++k) m(k / 4, k % 4) = v[k];
  return m;
}

void CheckIntrinsic(const Eigen::Matrix4d& k, const fs::path& where) {
  if (!k.allFinite() || !(k(0, 0) > 0) || !(k(1, 1) > 0))
    Fail(where, "expected a colour intrinsic with finite entries and fx, fy > 0");
}

// {scene}_aligned_bbox.npy / _bbox.npy and _axis_align_matrix.npy from a `scannet export` folder.
fs::path FindExportFile(const fs::path& root, const std::string& scene, const std::vector<std::string>& suffixes) {
  for (const char* sub : {"", "mmdet3d", "votenet"})
    for (const std::string& s : suffixes) {
      const fs::path p = root / sub / (scene + s);
      if (fs::exists(p)) return p;
    }
  return {};
}

void ReadBoxes(const fs::path& root, MultiViewScene& scene) {
  const fs::path file = FindExportFile(root, scene.name, {"_aligned_bbox.npy", "_bbox.npy"});
  if (file.empty())
    Fail(root, "no " + scene.name + "_aligned_bbox.npy or " + scene.name +
                   "_bbox.npy (run: gtforge scannet export SCAN -o " + root.string() + ")");
  const NpyArray a = ReadNpy(file);
  if (a.dtype != NpyDtype::kF8 && a.dtype != NpyDtype::kF4) Fail(file, "expected float boxes (<f8 or <f4)");
  if (a.shape.size() != 2 || a.shape[1] != 7) Fail(file, "expected shape (M, 7)");
  scene.has_boxes = true;
  for (size_t i = 0; i < a.shape[0]; ++i) {
    double row[7];
    for (int c = 0; c < 7; ++c) {
      const size_t at = i * 7 + static_cast<size_t>(c);
      if (a.dtype == NpyDtype::kF8) std::memcpy(&row[c], a.data.data() + 8 * at, 8);
      else {
        float f;
        std::memcpy(&f, a.data.data() + 4 * at, 4);
        row[c] = f;
      }
      if (!std::isfinite(row[c])) Fail(file, "box " + std::to_string(i) + ": not a finite number");
    }
    if (row[3] < 0 || row[4] < 0 || row[5] < 0) Fail(file, "box " + std::to_string(i) + ": negative size");
    const int label = row[6] == std::floor(row[6]) && std::fabs(row[6]) < 1e6
                          ? ScanNetDetClassFromNyu40(static_cast<int>(row[6])) : -1;
    if (label < 0) Fail(file, "box " + std::to_string(i) + ": nyu40 id " + std::to_string(row[6]) +
                                  " is not one of the 18 detection classes");
    std::array<float, 6> b;
    for (int c = 0; c < 6; ++c) b[c] = static_cast<float>(row[c]);
    scene.boxes.push_back(b);
    scene.labels.push_back(label);
  }
}

void ReadGtforgeIndex(const fs::path& index_file, MultiViewScene& scene) {
  const nlohmann::json j = ParseJsonFile(index_file);
  const JsonRef root(j, index_file.string());
  if (root["format"].String() != "gtforge scannet images 1")
    root["format"].Fail("expected \"gtforge scannet images 1\"");
  scene.layout = "gtforge scannet images";
  scene.intrinsic = MatrixFromNumbers(root["intrinsic_color"].Numbers(16));
  scene.axis_align = MatrixFromNumbers(root["axis_align_matrix"].Numbers(16));
  scene.width = static_cast<int>(root["color_width"].NumberIn(1, 1 << 16));
  scene.height = static_cast<int>(root["color_height"].NumberIn(1, 1 << 16));
  const JsonRef images = root["images"];
  for (size_t i = 0; i < images.ArraySize(); ++i) {
    const JsonRef im = images[i];
    const std::string name = im["image"].String();
    if (name.empty() || name.find('/') != std::string::npos || name.find('\\') != std::string::npos)
      im["image"].Fail("expected a file name in the scene folder");
    const Eigen::Matrix4d c2w = MatrixFromNumbers(im["camera_to_world"].Numbers(16));
    if (!c2w.allFinite()) im["camera_to_world"].Fail("expected finite numbers");
    scene.images.push_back(scene.folder / name);
    scene.camera_to_world.push_back(c2w);
  }
  CheckIntrinsic(scene.intrinsic, index_file);
}

void ReadPosedImages(MultiViewScene& scene) {
  scene.layout = "mmdet3d posed_images";
  scene.intrinsic = ReadMatrix4Text(scene.folder / "intrinsic.txt");
  CheckIntrinsic(scene.intrinsic, scene.folder / "intrinsic.txt");
  std::vector<std::string> stems;
  static const std::regex frame(R"(\d+\.txt)");
  for (const auto& e : fs::directory_iterator(scene.folder)) {
    const std::string n = e.path().filename().string();
    if (std::regex_match(n, frame)) stems.push_back(n.substr(0, n.size() - 4));
  }
  std::sort(stems.begin(), stems.end());
  for (const std::string& s : stems) {
    const fs::path jpg = scene.folder / (s + ".jpg");
    if (!fs::exists(jpg)) Fail(scene.folder / (s + ".txt"), "has no image " + jpg.filename().string());
    const Eigen::Matrix4d c2w = ReadMatrix4Text(scene.folder / (s + ".txt"));
    if (!c2w.allFinite()) continue;  // ScanNet's invalid (-inf) poses, as mmdet3d skips them
    scene.images.push_back(jpg);
    scene.camera_to_world.push_back(c2w);
  }
}

}  // namespace

Eigen::Matrix4d ReadMatrix4Text(const fs::path& path) {
  std::ifstream in(path);
  if (!in) Fail(path, "cannot open (expected a 4x4 matrix as text)");
  std::vector<double> v;
  std::string token;
  while (in >> token) {
    if (token == "-inf" || token == "inf" || token == "nan") {
      v.push_back(token == "nan" ? NAN : token == "inf" ? INFINITY : -INFINITY);
      continue;
    }
    size_t used = 0;
    double d = 0;
    try {
      d = std::stod(token, &used);
    } catch (const std::exception&) {
      used = 0;
    }
    if (used != token.size()) Fail(path, "\"" + token + "\" is not a number (expected 16 numbers)");
    v.push_back(d);
  }
  if (v.size() != 16) Fail(path, "expected 16 numbers (a 4x4 matrix), got " + std::to_string(v.size()));
  return MatrixFromNumbers(v);
}

MultiViewScene ReadMultiViewScene(const fs::path& folder, const fs::path& boxes) {
  MultiViewScene scene;
  scene.folder = fs::absolute(folder).lexically_normal();
  if (scene.folder.filename().empty()) scene.folder = scene.folder.parent_path();  // "posed/scene/"
  scene.name = scene.folder.filename().string();
  if (!fs::is_directory(folder)) Fail(folder, "not a folder (run: gtforge scannet images SCAN -o FOLDER)");
  const bool gtforge_index = fs::exists(folder / "index.json");
  if (gtforge_index) ReadGtforgeIndex(folder / "index.json", scene);
  else if (fs::exists(folder / "intrinsic.txt")) ReadPosedImages(scene);
  else Fail(folder, "no index.json or intrinsic.txt: not a posed-image scene (run: gtforge scannet images SCAN -o " +
                        folder.parent_path().string() + ")");
  if (scene.images.empty()) Fail(folder, "the scene has no images with a valid pose");
  if (!boxes.empty()) {
    ReadBoxes(boxes, scene);
    const fs::path align = FindExportFile(boxes, scene.name, {"_axis_align_matrix.npy"});
    if (!align.empty()) {
      const NpyArray a = ReadNpy(align);
      if (a.dtype != NpyDtype::kF8 || a.size() != 16) Fail(align, "expected a (4, 4) <f8 matrix");
      std::vector<double> v(16);
      std::memcpy(v.data(), a.data.data(), 16 * 8);
      const Eigen::Matrix4d m = MatrixFromNumbers(v);
      if (!m.allFinite()) Fail(align, "expected finite numbers");
      if (gtforge_index && (m - scene.axis_align).cwiseAbs().maxCoeff() > 1e-6)
        Fail(align, "disagrees with axis_align_matrix of " + (folder / "index.json").string());
      scene.axis_align = m;
    } else if (!gtforge_index) {
      Fail(folder, "posed_images hold no axis alignment and " + boxes.string() + " has no " + scene.name +
                       "_axis_align_matrix.npy (run: gtforge scannet export SCAN --layout mmdet3d)");
    }
  } else if (!gtforge_index) {
    Fail(folder, "posed_images hold no axis alignment: give the boxes folder of `gtforge scannet export "
                 "--layout mmdet3d` (its {scene}_axis_align_matrix.npy), or use `gtforge scannet images`");
  }
  return scene;
}

std::vector<MultiViewScene> ReadMultiViewDataset(const MultiViewDatasetOptions& options) {
  if (!fs::is_directory(options.images))
    Fail(options.images, "not a folder of posed-image scenes (run: gtforge scannet images SCAN -o FOLDER)");
  std::vector<std::string> names = options.scenes;
  if (names.empty()) {
    for (const auto& e : fs::directory_iterator(options.images))
      if (e.is_directory() && e.path().filename().string()[0] != '.') names.push_back(e.path().filename().string());
    std::sort(names.begin(), names.end());
  }
  if (names.empty()) Fail(options.images, "holds no scene folders (run: gtforge scannet images SCAN -o FOLDER)");
  std::vector<MultiViewScene> scenes;
  for (const std::string& n : names) scenes.push_back(ReadMultiViewScene(options.images / n, options.boxes));
  return scenes;
}

std::array<int, 2> ImrescaleSize(int width, int height, int fit_width, int fit_height) {
  if (width <= 0 || height <= 0 || fit_width <= 0 || fit_height <= 0)
    throw std::invalid_argument("image rescale: sizes must be > 0");
  // A (w, h) scale tuple: the long edge to max(scale), the short edge to min(scale).
  const double long_edge = std::max(fit_width, fit_height), short_edge = std::min(fit_width, fit_height);
  const double scale = std::min(long_edge / std::max(width, height), short_edge / std::min(width, height));
  return {static_cast<int>(width * scale + 0.5), static_cast<int>(height * scale + 0.5)};
}

ResizedImage ReadResizedImage(const fs::path& path, int fit_width, int fit_height, int pad_width, int pad_height) {
  Image8 in = ReadPng8(path);
  if (in.channels == 1 || in.channels == 4) {
    cv::Mat src(in.height, in.width, in.channels == 1 ? CV_8UC1 : CV_8UC4, in.data.data()), rgb;
    cv::cvtColor(src, rgb, in.channels == 1 ? cv::COLOR_GRAY2RGB : cv::COLOR_RGBA2RGB);
    Image8 out(in.width, in.height, 3);
    std::memcpy(out.data.data(), rgb.data, out.data.size());
    in = std::move(out);
  }
  ResizedImage r;
  r.ori_width = in.width;
  r.ori_height = in.height;
  const std::array<int, 2> size = ImrescaleSize(in.width, in.height, fit_width, fit_height);
  r.resized_width = size[0];
  r.resized_height = size[1];
  if (r.resized_width > pad_width || r.resized_height > pad_height)
    Fail(path, "resized to " + std::to_string(r.resized_width) + "x" + std::to_string(r.resized_height) +
                   ", larger than the pad size " + std::to_string(pad_width) + "x" + std::to_string(pad_height));
  cv::Mat src(in.height, in.width, CV_8UC3, in.data.data()), resized;
  cv::resize(src, resized, cv::Size(r.resized_width, r.resized_height), 0, 0, cv::INTER_LINEAR);
  r.image = Image8(pad_width, pad_height, 3, 0);
  for (int y = 0; y < r.resized_height; ++y)
    std::memcpy(&r.image.at(0, y), resized.ptr<uint8_t>(y), static_cast<size_t>(r.resized_width) * 3);
  return r;
}

}  // namespace gtforge
