#include "tools/pipelines/scannet_images.h"

#include <Eigen/Dense>
#include <algorithm>
#include <cstdio>
#include <functional>
#include <nlohmann/json.hpp>
#include <optional>
#include <stdexcept>

#include "formats/atomic_file.h"
#include "formats/image_io.h"
#include "formats/output_folder.h"
#include "formats/sens_io.h"
#include "libdata/parallel.h"
#include "libdata/random.h"

namespace gtforge {
namespace fs = std::filesystem;

namespace {

struct ChosenFrame {
  uint64_t sens_index = 0;
  SensMatrix camera_to_world;
  uint64_t timestamp_color = 0, timestamp_depth = 0;
};

struct ScenePlan {
  ScannetScanFolder scan;
  fs::path sens;
  SensHeader header;
  uint64_t invalid_poses = 0;
  std::vector<ChosenFrame> chosen;  // ascending .sens index; output image i is chosen[i]
  std::array<double, 16> axis_align{};
  std::string axis_align_note;  // empty when the meta file has an axisAlignment
  std::string trailing_note;    // bytes after the last frame: said as a warning
  bool full_jpeg_decode = false;
};

std::string FrameName(size_t i, const char* ext) {
  char name[32];
  std::snprintf(name, sizeof(name), "%05zu%s", i, ext);
  return name;
}

// A 4x4 row-major matrix as np.savetxt(f, row[np.newaxis], fmt='%f') writes it row by row.
std::string MatrixText(const SensMatrix& m) {
  std::string out;
  char line[256];
  for (int r = 0; r < 4; ++r) {
    std::snprintf(line, sizeof(line), "%f %f %f %f\n", static_cast<double>(m[4 * r]), static_cast<double>(m[4 * r + 1]),
                  static_cast<double>(m[4 * r + 2]), static_cast<double>(m[4 * r + 3]));
    out += line;
  }
  return out;
}

nlohmann::json MatrixJson(const SensMatrix& m) { return std::vector<double>(m.begin(), m.end()); }

// Pass 1: every frame's pose (payloads skipped; a truncated file fails here, before any output),
// then the chosen frames; and the scan's axis alignment.
ScenePlan PlanScene(const ScannetScanFolder& scan, const ScannetFrameRule& rule, bool full_jpeg_decode) {
  ScenePlan plan;
  plan.scan = scan;
  plan.full_jpeg_decode = full_jpeg_decode;
  plan.sens = scan.folder / (scan.scene + ".sens");
  SensReader reader(plan.sens);
  plan.header = reader.header();
  std::vector<ChosenFrame> candidates;  // valid poses (on the --every grid)
  SensFrame f;
  while (reader.Next(f, SensPayload::kNone)) {
    if (!SensPoseIsValid(f.camera_to_world)) {
      ++plan.invalid_poses;
      continue;
    }
    const uint64_t index = reader.next_frame() - 1;
    if (rule.every > 0 && index % rule.every != 0) continue;
    candidates.push_back({index, f.camera_to_world, f.timestamp_color, f.timestamp_depth});
  }
  if (reader.trailing_bytes() > 0)
    plan.trailing_note = plan.sens.string() + ": " + std::to_string(reader.trailing_bytes()) +
                         " bytes after the last of the header's " + std::to_string(plan.header.num_frames) +
                         " frames are ignored (garbage, or frames numFrames does not count)";
  if (rule.every == 0 && rule.frames > 0 && rule.frames < candidates.size()) {
    Random rng = Random::For({rule.seed, NameKey(scan.scene)});
    std::vector<uint32_t> pick = RandomSubset(candidates.size(), rule.frames, rng);
    std::sort(pick.begin(), pick.end());
    for (uint32_t i : pick) plan.chosen.push_back(candidates[i]);
  } else {
    plan.chosen = std::move(candidates);
  }
  const fs::path meta = ScannetMetaPath(scan.folder, scan.scene);
  if (!fs::exists(meta)) {
    plan.axis_align_note = "no meta file " + meta.string() + "; axis_align_matrix is the identity";
  } else if (!ReadScannetAxisAlignment(meta, plan.axis_align)) {
    plan.axis_align_note = "no axisAlignment in " + meta.string() + "; axis_align_matrix is the identity";
  }
  if (!plan.axis_align_note.empty())
    for (int k = 0; k < 16; ++k) plan.axis_align[k] = k % 5 == 0 ? 1.0 : 0.0;
  return plan;
}

nlohmann::json SceneIndex(const ScenePlan& plan, const ScannetFrameRule& rule, bool depth) {
  using nlohmann::json;
  const SensHeader& h = plan.header;
  json selection;
  if (rule.every > 0) selection = {{"rule", "every"}, {"every", rule.every}};
  else if (rule.frames > 0) selection = {{"rule", "seeded subset"}, {"frames", rule.frames}, {"seed", rule.seed}};
  else selection = {{"rule", "all"}};
  json images = json::array();
  for (size_t i = 0; i < plan.chosen.size(); ++i) {
    const ChosenFrame& c = plan.chosen[i];
    Eigen::Matrix4d world_from_cam;
    for (int k = 0; k < 16; ++k) world_from_cam(k / 4, k % 4) = c.camera_to_world[k];
    const Eigen::Matrix4d cam_from_world = world_from_cam.inverse();
    std::vector<double> w2c(16);
    for (int k = 0; k < 16; ++k) w2c[k] = cam_from_world(k / 4, k % 4);
    json im = {{"image", FrameName(i, ".jpg")},
               {"pose", FrameName(i, ".txt")},
               {"sens_frame", c.sens_index},
               {"timestamp_color", c.timestamp_color},
               {"timestamp_depth", c.timestamp_depth},
               {"camera_to_world", MatrixJson(c.camera_to_world)},
               {"world_to_camera", w2c}};
    if (depth) im["depth"] = FrameName(i, ".png");
    images.push_back(std::move(im));
  }
  json j = {{"format", "gtforge scannet images 1"},
            {"scene", plan.scan.scene},
            {"sens", plan.sens.string()},
            {"sens_frames", h.num_frames},
            {"invalid_poses", plan.invalid_poses},
            {"selection", selection},
            {"color_width", h.color_width},
            {"color_height", h.color_height},
            {"depth_width", h.depth_width},
            {"depth_height", h.depth_height},
            {"depth_shift", h.depth_shift},
            {"intrinsic_color", MatrixJson(h.intrinsic_color)},
            {"intrinsic_depth", MatrixJson(h.intrinsic_depth)},
            {"axis_align_matrix", std::vector<double>(plan.axis_align.begin(), plan.axis_align.end())},
            {"axis_align_note", plan.axis_align_note},
            {"images", images}};
  return j;
}

struct PendingFrame {
  size_t out_index;
  uint64_t sens_index;
  SensFrame frame;
};

void WriteFrame(const ScenePlan& plan, const fs::path& dir, const PendingFrame& p, bool depth) {
  const std::string& jpeg = p.frame.color_bytes;
  CheckSensColorJpeg(plan.header, jpeg, plan.full_jpeg_decode,
                     plan.sens.string() + ": frame " + std::to_string(p.sens_index));
  WriteFileAtomic(dir / FrameName(p.out_index, ".jpg"), jpeg);
  WriteFileAtomic(dir / FrameName(p.out_index, ".txt"), MatrixText(p.frame.camera_to_world));
  if (depth) {
    const Image16 d =
        DecodeSensDepth(plan.header, p.frame.depth_bytes, plan.sens.string() + ": frame " + std::to_string(p.sens_index));
    WritePng16(dir / FrameName(p.out_index, ".png"), d, /*compression=*/1);  // lossless; level 3 takes 1.5x as long
  }
}

// Pass 2: streams the file again and writes the chosen frames into `dir`, `threads` at a time.
void ExportScene(const ScenePlan& plan, const ScannetFrameRule& rule, const fs::path& dir, bool depth, int threads,
                 const std::function<void(size_t)>& advance) {
  fs::create_directories(dir);
  WriteFileAtomic(dir / "intrinsic.txt", MatrixText(plan.header.intrinsic_color));
  SensReader reader(plan.sens);
  const SensPayload payload = depth ? SensPayload::kColorAndDepth : SensPayload::kColor;
  const size_t batch_size = 8 * static_cast<size_t>(threads);
  std::vector<PendingFrame> batch;
  auto flush = [&] {
    ParallelFor(static_cast<int>(batch.size()), threads, [&](int i) { WriteFrame(plan, dir, batch[i], depth); });
    advance(batch.size());
    batch.clear();
  };
  size_t next = 0;  // position in plan.chosen
  SensFrame f;
  while (next < plan.chosen.size()) {
    const uint64_t index = reader.next_frame();
    const bool wanted = plan.chosen[next].sens_index == index;
    if (!reader.Next(f, wanted ? payload : SensPayload::kNone))
      throw std::runtime_error(plan.sens.string() + ": ended before frame " + std::to_string(plan.chosen[next].sens_index) +
                               " (the file changed while reading?)");
    if (!wanted) continue;
    batch.push_back({next++, index, std::move(f)});
    if (batch.size() == batch_size) flush();
  }
  flush();
  WriteFileAtomic(dir / "index.json", SceneIndex(plan, rule, depth).dump(1) + "\n");
}

// Everything that shapes the files: the scan list, the frame rule, depth.
std::string ImagesFingerprint(const ScannetImagesOptions& a) {
  std::string s = "scannet images|frames=" + std::to_string(a.rule.frames) + "|seed=" + std::to_string(a.rule.seed) +
                  "|every=" + std::to_string(a.rule.every) + "|depth=" + std::to_string(a.depth) + "|scans=";
  for (const ScannetScanFolder& scan : a.scans) s += scan.scene + ",";
  return JobFingerprint(s);
}

}  // namespace

std::vector<ScannetImagesScene> RunScannetImages(const ScannetImagesOptions& a, ProgressReporter& reporter) {
  const std::vector<ScannetScanFolder> scans = a.shard ? ShardItems(a.scans, *a.shard) : a.scans;
  std::optional<ShardOutput> shard_out;
  if (a.shard) shard_out.emplace(a.output, *a.shard, a.overwrite);
  const fs::path out = shard_out ? shard_out->path() : a.output;
  // Every scene is staged and moved into place only when all succeeded: bad input leaves
  // nothing behind, --overwrite replaces only scene folders gtforge wrote.
  std::vector<fs::path> parts;
  for (const ScannetScanFolder& s : scans) parts.push_back(s.scene);
  StagedParts staged(out, parts, a.overwrite);
  const int outer = std::max(1, std::min<int>(a.threads, static_cast<int>(scans.size())));
  const int inner = std::max(1, a.threads / outer);

  std::vector<ScenePlan> plans(scans.size());
  ParallelFor(static_cast<int>(scans.size()), outer, [&](int i) { plans[i] = PlanScene(scans[i], a.rule, a.decode_jpeg); });
  size_t total = 0;
  for (const ScenePlan& p : plans) total += p.chosen.size();

  ProgressTask progress(reporter, "scannet images", static_cast<long long>(total));
  auto advance = [&](size_t n) { progress.Advance(static_cast<long long>(n)); };
  ParallelFor(static_cast<int>(plans.size()), outer, [&](int i) {
    ExportScene(plans[i], a.rule, staged.path(plans[i].scan.scene), a.depth, inner, advance);
  });
  progress.Finish();
  staged.Commit();
  if (shard_out)
    shard_out->Commit(ListShardRecord("scannet images", *a.shard, static_cast<int>(a.scans.size()),
                                      ImagesFingerprint(a), a.rerun_command));
  std::vector<ScannetImagesScene> result;
  for (const ScenePlan& p : plans) {
    result.push_back({p.scan.scene, p.header.num_frames, p.invalid_poses, p.chosen.size(), p.axis_align_note});
    if (!p.axis_align_note.empty()) reporter.Note("note: " + p.scan.scene + ": " + p.axis_align_note);
    if (!p.trailing_note.empty()) reporter.Note("warning: " + p.trailing_note);
  }
  return result;
}

}  // namespace gtforge
