#include "tools/pipelines/sample_export.h"

#include <cstdio>
#include <nlohmann/json.hpp>
#include <type_traits>

#include "formats/atomic_file.h"
#include "formats/image_io.h"
#include "formats/npy.h"
#include "formats/output_folder.h"
#include "libdata/sampler.h"
#include "tools/pipelines/sample_sheets.h"

namespace gtforge {
namespace fs = std::filesystem;

namespace {

template <typename T>
constexpr NpyDtype DtypeOf();
template <> constexpr NpyDtype DtypeOf<uint8_t>() { return NpyDtype::kU1; }
template <> constexpr NpyDtype DtypeOf<uint16_t>() { return NpyDtype::kU2; }
template <> constexpr NpyDtype DtypeOf<int32_t>() { return NpyDtype::kI4; }
template <> constexpr NpyDtype DtypeOf<float>() { return NpyDtype::kF4; }

std::string SampleName(size_t k) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%06zu", k);
  return buf;
}

nlohmann::json OptionsJson(const ImVoxelDatasetOptions& o) {
  const VoxelGridSpec& g = o.encoder.grid;
  return {{"images", o.data.images.string()}, {"boxes", o.data.boxes.string()}, {"views", o.views},
          {"n_voxels", g.n}, {"voxel_size", g.voxel_size}, {"origin", g.origin}, {"rays", o.encoder.rays},
          {"stride", o.stride}, {"resize_fit", {o.fit_width, o.fit_height}}, {"pad", {o.pad_width, o.pad_height}}};
}

}  // namespace

SampleExportResult RunSampleExport(const SampleExportOptions& options, ProgressReporter& reporter) {
  StagedFolder::Options so;
  so.overwrite = options.overwrite;
  StagedFolder staged(options.output, so);  // refuses a bad or foreign output before any work
  const ImVoxelDataset dataset(options.dataset);
  std::vector<size_t> indices = options.indices;
  if (indices.empty())
    for (uint32_t i : EpochOrder(dataset.size(), options.dataset.seed, options.epoch)) indices.push_back(i);
  for (size_t i : indices)
    if (i >= dataset.size())
      throw std::invalid_argument("sample: index " + std::to_string(i) + " is out of range (the dataset has " +
                                  std::to_string(dataset.size()) + " scenes)");
  SampleExportResult result;
  nlohmann::json samples = nlohmann::json::array();
  {
    ProgressTask progress(reporter, "sample", static_cast<long long>(indices.size()));
    for (size_t k = 0; k < indices.size(); ++k) {
      const Batch b = dataset.Get(indices[k], options.epoch);
      const std::string name = SampleName(k);
      fs::create_directories(staged.path() / name);
      nlohmann::json arrays = nlohmann::json::object(), info = nlohmann::json::object();
      for (const BatchArray& a : b.arrays) {
        const std::string file = name + "/" + a.name + ".npy";
        std::visit([&](const auto& v) {
          using T = typename std::decay_t<decltype(v)>::value_type;
          WriteNpy(staged.path() / file, DtypeOf<T>(), a.shape, v.data(), v.size() * sizeof(T));
          arrays[a.name] = {{"file", file}, {"dtype", NpyDescr(DtypeOf<T>())}, {"shape", a.shape}};
        }, a.data);
        ++result.arrays;
      }
      for (const auto& [key, value] : b.info) info[key] = value;
      nlohmann::json entry = {{"index", indices[k]}, {"scene", dataset.scenes()[indices[k]].name},
                              {"info", info}, {"arrays", arrays}};
      if (options.show) {
        fs::create_directories(staged.path() / "show");
        WritePng(staged.path() / "show" / (name + "_rays.png"), RaySheet(b, options.dataset.stride));
        WritePng(staged.path() / "show" / (name + "_valid.png"), ValidSheet(b, options.dataset.encoder.grid));
        entry["show"] = {"show/" + name + "_rays.png", "show/" + name + "_valid.png"};
        result.sheets += 2;
      }
      samples.push_back(std::move(entry));
      ++result.samples;
      progress.Advance();
    }
  }
  const nlohmann::json index = {{"format", "gtforge sample 1"}, {"encoder", "imvoxelnet"},
                                {"seed", options.dataset.seed}, {"epoch", options.epoch},
                                {"options", OptionsJson(options.dataset)}, {"samples", samples}};
  WriteFileAtomic(staged.path() / "index.json", index.dump(1) + "\n");
  staged.Commit();
  return result;
}

}  // namespace gtforge
