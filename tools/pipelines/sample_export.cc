#include "tools/pipelines/sample_export.h"

#include <cstdio>
#include <functional>
#include <memory>
#include <nlohmann/json.hpp>
#include <type_traits>

#include "formats/atomic_file.h"
#include "formats/image_io.h"
#include "formats/npy.h"
#include "formats/output_folder.h"
#include "libdata/sampler.h"
#include "tools/pipelines/bop_sample_sheets.h"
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

nlohmann::json OptionsJson(const BopTrainingOptions& o) {
  const AugmentOptions& a = o.augment;
  nlohmann::json j = {{"dataset", o.data.root.string()}, {"splits", o.data.splits},
                      {"augment", {{"flip", a.flip}, {"scale", {a.scale_min, a.scale_max}}, {"shift", a.shift},
                                   {"brightness", a.brightness}, {"contrast", a.contrast}, {"saturation", a.saturation}}}};
  if (o.encoder == BopEncoder::kPose)
    j["pose"] = {{"crop_size", o.pose.crop_size}, {"padding", o.pose.padding}, {"points", o.pose.points},
                 {"min_pixels", o.pose.min_pixels}, {"full_masks", o.full_masks}, {"depth", o.depth}};
  else
    j["fruxel"] = {{"target", o.fruxel.target == FruxelEncoderOptions::Target::kOccupancy ? "occupancy" : "labels"}};
  return j;
}

const char* EncoderName(SampleEncoder e) {
  return e == SampleEncoder::kImVoxel ? "imvoxelnet" : e == SampleEncoder::kPose ? "pose" : "fruxel";
}

// One dataset behind the export: its size, samples, names and sheets.
struct Source {
  size_t size = 0;
  uint64_t seed = 0;
  std::function<Batch(size_t, uint64_t)> get;
  std::function<std::string(size_t)> scene;
  std::function<std::vector<std::pair<std::string, Image8>>(const Batch&)> sheets;
  nlohmann::json options;
};

}  // namespace

SampleExportResult RunSampleExport(const SampleExportOptions& options, ProgressReporter& reporter) {
  StagedFolder::Options so;
  so.overwrite = options.overwrite;
  StagedFolder staged(options.output, so);  // refuses a bad or foreign output before any work
  Source src;
  std::shared_ptr<const ImVoxelDataset> imvoxel;
  std::shared_ptr<const BopTrainingDataset> bop;
  if (options.encoder == SampleEncoder::kImVoxel) {
    imvoxel = std::make_shared<const ImVoxelDataset>(options.dataset);
    src = {imvoxel->size(), options.dataset.seed, [&](size_t i, uint64_t e) { return imvoxel->Get(i, e); },
           [&](size_t i) { return imvoxel->scenes()[i].name; },
           [&](const Batch& b) {
             return std::vector<std::pair<std::string, Image8>>{
                 {"rays", RaySheet(b, options.dataset.stride)}, {"valid", ValidSheet(b, options.dataset.encoder.grid)}};
           },
           OptionsJson(options.dataset)};
  } else {
    BopTrainingOptions o = options.bop;
    o.encoder = options.encoder == SampleEncoder::kPose ? BopEncoder::kPose : BopEncoder::kFruxel;
    bop = std::make_shared<const BopTrainingDataset>(o);
    const bool pose = o.encoder == BopEncoder::kPose;
    src = {bop->size(), o.seed, [&](size_t i, uint64_t e) { return bop->Get(i, e); },
           [&](size_t i) {
             const BopFrameId& id = bop->reader().id(i);
             return id.split + "/" + std::to_string(id.scene_id) + "/" + std::to_string(id.im_id);
           },
           [pose](const Batch& b) {
             return std::vector<std::pair<std::string, Image8>>{
                 {pose ? "crops" : "fruxel", pose ? PoseSheet(b) : FruxelSampleSheet(b)}};
           },
           OptionsJson(o)};
  }
  std::vector<size_t> indices = options.indices;
  if (indices.empty())
    for (uint32_t i : EpochOrder(src.size, src.seed, options.epoch)) indices.push_back(i);
  for (size_t i : indices)
    if (i >= src.size)
      throw std::invalid_argument("sample: index " + std::to_string(i) + " is out of range (the dataset has " +
                                  std::to_string(src.size) + " samples)");
  SampleExportResult result;
  nlohmann::json samples = nlohmann::json::array();
  {
    ProgressTask progress(reporter, "sample", static_cast<long long>(indices.size()));
    for (size_t k = 0; k < indices.size(); ++k) {
      const Batch b = src.get(indices[k], options.epoch);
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
      nlohmann::json entry = {{"index", indices[k]}, {"scene", src.scene(indices[k])}, {"info", info}, {"arrays", arrays}};
      if (options.show) {
        fs::create_directories(staged.path() / "show");
        nlohmann::json shown = nlohmann::json::array();
        for (const auto& [kind, image] : src.sheets(b)) {
          const std::string file = "show/" + name + "_" + kind + ".png";
          WritePng(staged.path() / file, image);
          shown.push_back(file);
          ++result.sheets;
        }
        entry["show"] = shown;
      }
      samples.push_back(std::move(entry));
      ++result.samples;
      progress.Advance();
    }
  }
  const nlohmann::json index = {{"format", "gtforge sample 1"}, {"encoder", EncoderName(options.encoder)},
                                {"seed", src.seed}, {"epoch", options.epoch},
                                {"options", src.options}, {"samples", samples}};
  WriteFileAtomic(staged.path() / "index.json", index.dump(1) + "\n");
  staged.Commit();
  return result;
}

}  // namespace gtforge
