// validate, fruxel: the Z-GAN layout (DESIGN.md §3.2) as its loader reads it: FruxelModels/<name>.npy
// ('|u1', 0/1, (H, W, D), one shape for the set) beside ColorImages/<name>.<png|jpg> (readable, an
// integer multiple of the volume's W x H).
#include <algorithm>

#include "formats/image_io.h"
#include "libdata/parallel.h"
#include "tools/pipelines/validate_fruxel.h"

namespace gtforge {

namespace fs = std::filesystem;

void CheckZganLayout(const fs::path& root, const ValidateOptions& o, ValidationReport& report, ProgressReporter& progress) {
  std::map<std::string, fs::path> models, images;
  for (const auto& e : fs::directory_iterator(root / "FruxelModels"))
    if (e.path().extension() == ".npy") models[e.path().stem().string()] = e.path();
  if (fs::is_directory(root / "ColorImages"))
    for (const auto& e : fs::directory_iterator(root / "ColorImages"))
      if (e.path().extension() == ".png" || e.path().extension() == ".jpg") images[e.path().stem().string()] = e.path();
  report.sink.Items("layout");
  if (!fs::is_directory(root / "ColorImages")) report.sink.Add(MakeFinding("layout", "ColorImages", "missing"));
  if (models.empty()) report.sink.Add(MakeFinding("layout", "FruxelModels", "no .npy volumes"));
  for (const auto& [name, p] : images)
    if (!models.count(name)) {
      report.sink.Items("ids");
      report.sink.Add(MakeFinding("ids", "ColorImages/" + p.filename().string(), "has no FruxelModels/" + name + ".npy"));
    }
  std::vector<std::pair<std::string, fs::path>> jobs(models.begin(), models.end());
  std::vector<std::pair<std::string, fs::path>> picked;
  for (size_t k = 0; k < jobs.size(); k += static_cast<size_t>(o.every))
    if (o.max_frames < 0 || static_cast<int>(picked.size()) < o.max_frames) picked.push_back(jobs[k]);
  report.frames_total = static_cast<int>(jobs.size());
  report.frames_checked = static_cast<int>(picked.size());
  std::vector<FindingSink> sinks(picked.size());
  std::vector<std::vector<size_t>> shapes(picked.size());
  ProgressTask task(progress, "validate fruxel", static_cast<long long>(picked.size()));
  ParallelFor(static_cast<int>(picked.size()), o.threads, [&](int i) {
    const auto& [name, path] = picked[i];
    FindingSink& sink = sinks[i];
    const std::string file = "FruxelModels/" + path.filename().string();
    sink.Items("dtype_shape");
    try {
      const NpyArray a = ReadNpy(path);
      if (a.dtype != NpyDtype::kU1 || a.shape.size() != 3) {
        sink.Add(MakeFinding("dtype_shape", file, std::string("'") + NpyDescr(a.dtype) + "' of " + std::to_string(a.shape.size()) +
                                                      " dimension(s), expected '|u1' (H, W, D) as Z-GAN's loader reads"));
      } else {
        shapes[i] = a.shape;
        sink.Items("values");
        const long long other = std::count_if(a.data.begin(), a.data.end(), [](char c) { return c != 0 && c != 1; });
        if (other) sink.Add(MakeFinding("values", file, std::to_string(other) + " cell(s) neither 0 nor 1"));
      }
    } catch (const std::exception& e) {
      sink.Add(MakeFinding("dtype_shape", file, e.what()));
    }
    sink.Items("ids");
    auto img = images.find(name);
    if (img == images.end()) {
      sink.Add(MakeFinding("ids", file, "has no ColorImages/" + name + ".png or .jpg"));
    } else if (!shapes[i].empty()) {
      sink.Items("images");
      const std::string ifile = "ColorImages/" + img->second.filename().string();
      if (CompleteImageFile(img->second, ifile, "images", sink, true)) {
        try {
          const Image8 im = ReadPng8(img->second);
          const int h = static_cast<int>(shapes[i][0]), w = static_cast<int>(shapes[i][1]);
          if (im.width % w || im.height % h || im.width / w != im.height / h)
            sink.Add(MakeFinding("images", ifile, std::to_string(im.width) + "x" + std::to_string(im.height) +
                                                      " is not one integer multiple of the volume's " + std::to_string(w) +
                                                      "x" + std::to_string(h)));
        } catch (const std::exception& e) {
          sink.Add(MakeFinding("images", ifile, e.what()));
        }
      }
    }
    task.Advance();
  });
  task.Finish();
  const std::vector<size_t>* first = nullptr;
  for (size_t i = 0; i < picked.size(); ++i) {
    report.sink.Merge(std::move(sinks[i]));
    if (shapes[i].empty()) continue;
    if (!first) first = &shapes[i];
    else if (shapes[i] != *first) {
      report.sink.Items("dtype_shape");
      report.sink.Add(MakeFinding("dtype_shape", "FruxelModels/" + picked[i].second.filename().string(),
                                  "shape differs from FruxelModels/" + picked[0].second.filename().string() +
                                      "'s (a Z-GAN batch needs one shape)"));
    }
  }
}

}  // namespace gtforge
