// validate, posed images (DESIGN.md §3.3): `gtforge scannet images` scenes (index.json beside the
// files) and mmdet3d's posed_images scenes (intrinsic.txt, {i:05d}.txt + {i:05d}.jpg): intrinsics,
// every pose a finite rigid 4x4, the axis alignment, every image decoded (one size per scene), the
// depth PNGs where the index claims them, and the index against the files.
#include <Eigen/LU>
#include <algorithm>
#include <cstdio>
#include <regex>
#include <set>

#include "formats/image_check.h"
#include "formats/image_io.h"
#include "formats/json_reader.h"
#include "formats/multiview_io.h"
#include "libdata/bop_checks.h"
#include "libdata/parallel.h"
#include "libdata/scannet_checks.h"
#include "tools/pipelines/validate_kinds.h"

namespace gtforge {

namespace fs = std::filesystem;

namespace {

constexpr double kTextTolerance = 2e-6;  // %f text (6 decimals) against the float values of index.json

Eigen::Matrix4d Matrix(const std::vector<double>& v) {
  Eigen::Matrix4d m;
  for (int k = 0; k < 16; ++k) m(k / 4, k % 4) = v[k];
  return m;
}

struct PosedFrame {
  size_t scene = 0;
  std::string image, pose, depth;  // file names in the scene folder ("" = none)
  std::optional<Eigen::Matrix4d> camera_to_world;
};

struct PosedScene {
  fs::path dir;
  std::string rel;  // relative to the dataset ("" for the dataset itself)
  bool index = false;
  int width = 0, height = 0, depth_width = 0, depth_height = 0;  // 0 = unknown
  std::vector<PosedFrame> frames;
};

class SceneReader {
 public:
  SceneReader(PosedScene& s, FindingSink& sink) : s_(s), sink_(sink) {}

  void Run() {
    sink_.Items("layout");
    if (fs::exists(s_.dir / "index.json")) ReadIndex();
    else ReadPosedImages();
    if (s_.frames.empty()) sink_.Add(MakeFinding("layout", File(""), "no images with a pose"));
  }

 private:
  std::string File(const std::string& name) const {
    return name.empty() ? s_.rel : (fs::path(s_.rel) / name).generic_string();
  }
  void Add(const std::string& check, const std::string& name, const std::string& message, Severity sev = Severity::kError) {
    sink_.Add(MakeFinding(check, File(name), message, sev));
  }

  std::optional<Eigen::Matrix4d> Text(const std::string& name, const std::string& check) {
    try {
      return ReadMatrix4Text(s_.dir / name);
    } catch (const std::exception& e) {
      Add(check, name, e.what());
      return std::nullopt;
    }
  }

  void CheckIntrinsic(const Eigen::Matrix4d& k, const std::string& name, int width, int height) {
    sink_.Items("intrinsics");
    std::string problem = IntrinsicsProblem(k.topLeftCorner<3, 3>(), width > 0 ? width : 1 << 20, height > 0 ? height : 1 << 20);
    if (problem.empty() && (k.row(3) - Eigen::RowVector4d(0, 0, 0, 1)).cwiseAbs().maxCoeff() > 1e-6)
      problem = "the 4x4 intrinsic's last row is not (0, 0, 0, 1)";
    if (!problem.empty()) Add("intrinsics", name, problem);
  }

  void ReadIndex() {
    s_.index = true;
    sink_.Items("index");
    try {
      const nlohmann::json j = ParseJsonFile(s_.dir / "index.json");
      const JsonRef root(j, File("index.json"));
      if (root["format"].String() != "gtforge scannet images 1") root["format"].Fail("expected \"gtforge scannet images 1\"");
      s_.width = root["color_width"].IntIn(1, 1 << 16);
      s_.height = root["color_height"].IntIn(1, 1 << 16);
      if (root.Has("depth_width")) s_.depth_width = root["depth_width"].IntIn(0, 1 << 16);
      if (root.Has("depth_height")) s_.depth_height = root["depth_height"].IntIn(0, 1 << 16);
      const Eigen::Matrix4d k = Matrix(root["intrinsic_color"].Numbers(16));
      CheckIntrinsic(k, "index.json", s_.width, s_.height);
      if (auto txt = Text("intrinsic.txt", "index")) {
        sink_.Items("index");
        if ((*txt - k).cwiseAbs().maxCoeff() > kTextTolerance * std::max(1.0, k.cwiseAbs().maxCoeff()))
          Add("index", "intrinsic.txt", "differs from index.json's intrinsic_color");
      }
      sink_.Items("axis_align");
      const std::string align = AxisAlignProblem(Matrix(root["axis_align_matrix"].Numbers(16)));
      if (!align.empty()) Add("axis_align", "index.json", "axis_align_matrix " + align);
      const JsonRef images = root["images"];
      for (size_t i = 0; i < images.ArraySize(); ++i) {
        const JsonRef im = images[i];
        PosedFrame f;
        f.image = im["image"].String();
        if (f.image.empty() || f.image.find('/') != std::string::npos) im["image"].Fail("expected a file name in the scene folder");
        const Eigen::Matrix4d c2w = Matrix(im["camera_to_world"].Numbers(16));
        f.camera_to_world = c2w;
        if (im.Has("world_to_camera")) {
          sink_.Items("index");
          const Eigen::Matrix4d w2c = Matrix(im["world_to_camera"].Numbers(16));
          if (c2w.allFinite() && (w2c * c2w - Eigen::Matrix4d::Identity()).cwiseAbs().maxCoeff() > 1e-5)
            Add("index", "index.json", "images[" + std::to_string(i) + "]: world_to_camera is not the inverse of camera_to_world");
        }
        if (im.Has("pose")) {
          f.pose = im["pose"].String();
          if (auto txt = Text(f.pose, "index")) {
            sink_.Items("index");
            if (!txt->allFinite() || (*txt - c2w).cwiseAbs().maxCoeff() > kTextTolerance * std::max(1.0, c2w.cwiseAbs().maxCoeff()))
              Add("index", f.pose, "differs from index.json's camera_to_world of " + f.image);
          }
        }
        if (im.Has("depth")) f.depth = im["depth"].String();
        s_.frames.push_back(std::move(f));
      }
    } catch (const std::exception& e) {
      Add("index", "index.json", e.what());
      return;
    }
    // Files the index does not list.
    std::set<std::string> listed;
    for (const PosedFrame& f : s_.frames) listed.insert({f.image, f.pose, f.depth});
    for (const std::string& name : FrameFiles()) {
      if (listed.count(name)) continue;
      sink_.Items("index");
      Add("index", name, "not listed in index.json");
    }
  }

  std::vector<std::string> FrameFiles() const {
    static const std::regex frame(R"(\d+\.(jpg|txt|png))");
    std::vector<std::string> names;
    for (const auto& e : fs::directory_iterator(s_.dir)) {
      const std::string n = e.path().filename().string();
      if (std::regex_match(n, frame)) names.push_back(n);
    }
    std::sort(names.begin(), names.end());
    return names;
  }

  void ReadPosedImages() {
    if (auto k = Text("intrinsic.txt", "intrinsics")) CheckIntrinsic(*k, "intrinsic.txt", 0, 0);
    std::set<std::string> stems_jpg, stems_txt, stems_png;
    for (const std::string& n : FrameFiles()) {
      const std::string stem = n.substr(0, n.size() - 4), ext = n.substr(n.size() - 3);
      (ext == "jpg" ? stems_jpg : ext == "txt" ? stems_txt : stems_png).insert(stem);
    }
    for (const std::string& stem : stems_jpg) {
      sink_.Items("layout");
      PosedFrame f;
      f.image = stem + ".jpg";
      if (!stems_txt.count(stem)) {
        Add("layout", f.image, "has no pose " + stem + ".txt");
        continue;
      }
      f.pose = stem + ".txt";
      if (stems_png.count(stem)) f.depth = stem + ".png";
      f.camera_to_world = Text(f.pose, "poses");
      if (!f.camera_to_world) continue;
      s_.frames.push_back(std::move(f));
    }
    for (const std::string& stem : stems_txt)
      if (!stems_jpg.count(stem)) Add("layout", stem + ".txt", "has no image " + stem + ".jpg");
    if (!stems_png.empty() && stems_png.size() != stems_jpg.size())
      Add("depth", "", std::to_string(stems_png.size()) + " depth PNG(s) for " + std::to_string(stems_jpg.size()) +
                          " images (expected one per image or none)", Severity::kWarning);
  }

  PosedScene& s_;
  FindingSink& sink_;
};

// Image size of a complete JPEG / PNG, or nullopt after a finding.
void CheckFrame(const PosedScene& s, const PosedFrame& f, FindingSink& sink, std::array<int, 2>& size) {
  auto file = [&](const std::string& name) { return (fs::path(s.rel) / name).generic_string(); };
  if (f.camera_to_world) {
    sink.Items("poses");
    const std::string problem = RigidPoseProblem(*f.camera_to_world);
    // mmdet3d's extractor writes ScanNet's invalid (-inf) poses and its info builder skips them.
    const bool invalid = !f.camera_to_world->allFinite();
    if (!problem.empty())
      sink.Add(MakeFinding("poses", file(s.index ? "index.json" : f.pose), (s.index ? f.image + ": " : std::string()) +
                           "camera_to_world " + problem + (invalid && !s.index ? " (mmdet3d skips this frame)" : ""),
                           invalid && !s.index ? Severity::kWarning : Severity::kError));
  }
  sink.Items("images");
  if (!fs::exists(s.dir / f.image)) {
    sink.Add(MakeFinding("images", file(f.image), "missing"));
  } else if (auto bytes = CompleteImageFile(s.dir / f.image, file(f.image), "images", sink, /*decode_jpeg=*/true)) {
    JpegInfo info;
    if (LooksLikeJpeg(*bytes)) {
      JpegStructureProblem(*bytes, &info);
      size = {info.width, info.height};
    } else {
      try {
        const Image8 img = ReadPng8(s.dir / f.image);
        size = {img.width, img.height};
      } catch (const std::exception& e) {
        sink.Add(MakeFinding("images", file(f.image), e.what()));
      }
    }
  }
  if (f.depth.empty()) return;
  sink.Items("depth");
  if (!fs::exists(s.dir / f.depth)) {
    sink.Add(MakeFinding("depth", file(f.depth), "missing (index.json names it)"));
    return;
  }
  if (!CompleteImageFile(s.dir / f.depth, file(f.depth), "depth", sink)) return;
  try {
    const Image16 d = ReadPng16(s.dir / f.depth);
    if (s.depth_width > 0 && (d.width != s.depth_width || d.height != s.depth_height))
      sink.Add(MakeFinding("depth", file(f.depth), std::to_string(d.width) + "x" + std::to_string(d.height) +
                                                       ", index.json says " + std::to_string(s.depth_width) + "x" +
                                                       std::to_string(s.depth_height)));
  } catch (const std::exception& e) {
    sink.Add(MakeFinding("depth", file(f.depth), std::string(e.what()) + " (expected a 16-bit single-channel PNG)"));
  }
}

bool IsScene(const fs::path& dir) { return fs::exists(dir / "index.json") || fs::exists(dir / "intrinsic.txt"); }

bool HasFrameFiles(const fs::path& dir) {
  static const std::regex frame(R"(\d+\.(jpg|txt))");
  for (const auto& e : fs::directory_iterator(dir))
    if (std::regex_match(e.path().filename().string(), frame)) return true;
  return false;
}

}  // namespace

ValidationReport RunValidatePosedImages(const ValidateOptions& o, ProgressReporter& progress) {
  ValidationReport report;
  report.kind = "posed-images";
  std::vector<PosedScene> scenes;
  if (IsScene(o.dataset)) {
    scenes.push_back({o.dataset, "", false, 0, 0, 0, 0, {}});
  } else {
    std::vector<fs::path> dirs;
    for (const auto& e : fs::directory_iterator(o.dataset)) {
      if (!e.is_directory()) continue;
      if (IsScene(e.path())) dirs.push_back(e.path());
      else if (HasFrameFiles(e.path()))  // a scene whose intrinsics are missing is not skipped silently
        report.sink.Add(MakeFinding("intrinsics", e.path().filename().string(),
                                    "frames ({i:05d}.jpg / .txt) but no intrinsic.txt or index.json: the colour "
                                    "intrinsic is missing"));
    }
    std::sort(dirs.begin(), dirs.end());
    for (const fs::path& d : dirs) scenes.push_back({d, d.filename().string(), false, 0, 0, 0, 0, {}});
  }
  if (scenes.empty())
    throw std::runtime_error(o.dataset.string() + ": no scene folder with index.json or intrinsic.txt: not posed images");
  std::vector<PosedFrame> all;
  for (size_t i = 0; i < scenes.size(); ++i) {
    SceneReader(scenes[i], report.sink).Run();
    for (PosedFrame& f : scenes[i].frames) f.scene = i, all.push_back(f);
  }
  std::vector<PosedFrame> frames;
  for (size_t k = 0; k < all.size(); k += static_cast<size_t>(o.every))
    if (o.max_frames < 0 || static_cast<int>(frames.size()) < o.max_frames) frames.push_back(all[k]);
  report.frames_total = static_cast<int>(all.size());
  report.frames_checked = static_cast<int>(frames.size());
  std::vector<FindingSink> sinks(frames.size());
  std::vector<std::array<int, 2>> sizes(frames.size(), {0, 0});
  {
    ProgressTask task(progress, "validate posed-images", static_cast<long long>(frames.size()));
    ParallelFor(static_cast<int>(frames.size()), o.threads, [&](int i) {
      CheckFrame(scenes[frames[i].scene], frames[i], sinks[i], sizes[i]);
      task.Advance();
    });
    task.Finish();
  }
  // One size per scene: index.json's, else the first image's.
  std::vector<std::array<int, 2>> expected(scenes.size());
  for (size_t i = 0; i < scenes.size(); ++i) expected[i] = {scenes[i].width, scenes[i].height};
  for (size_t i = 0; i < frames.size(); ++i) {
    report.sink.Merge(std::move(sinks[i]));
    const PosedScene& s = scenes[frames[i].scene];
    std::array<int, 2>& want = expected[frames[i].scene];
    if (sizes[i][0] == 0) continue;
    if (want[0] == 0) want = sizes[i];
    if (sizes[i] != want)
      report.sink.Add(MakeFinding("images", (fs::path(s.rel) / frames[i].image).generic_string(),
                                  std::to_string(sizes[i][0]) + "x" + std::to_string(sizes[i][1]) + ", expected " +
                                      std::to_string(want[0]) + "x" + std::to_string(want[1]) +
                                      (s.index ? " (index.json's colour size)" : " (the scene's first image)")));
  }
  // mmdet3d posed_images: the principal point against the images' size, now known.
  for (size_t i = 0; i < scenes.size(); ++i) {
    if (scenes[i].index || expected[i][0] == 0 || !fs::exists(scenes[i].dir / "intrinsic.txt")) continue;
    try {
      const Eigen::Matrix4d k = ReadMatrix4Text(scenes[i].dir / "intrinsic.txt");
      const int w = expected[i][0], h = expected[i][1];
      if (k.allFinite() && (k(0, 2) < 0 || k(0, 2) > w || k(1, 2) < 0 || k(1, 2) > h))
        report.sink.Add(MakeFinding("intrinsics", (fs::path(scenes[i].rel) / "intrinsic.txt").generic_string(),
                                    "principal point (" + FormatDouble(k(0, 2)) + ", " + FormatDouble(k(1, 2)) +
                                        ") lies outside the " + std::to_string(w) + "x" + std::to_string(h) + " images"));
    } catch (const std::exception&) {
      // reported when the scene was read
    }
  }
  return report;
}

}  // namespace gtforge
