// The pipelines called as a library (no process, no argv): the job runs, reports its progress
// through ProgressReporter, and writes under the output policy.
#include <gtest/gtest.h>

#include <atomic>
#include <mutex>

#include "formats/atomic_file.h"
#include "formats/bop_io.h"
#include "formats/output_folder.h"
#include "formats/scene_spec_json.h"
#include "tests/test_util.h"
#include "tools/pipelines/dataset_generator.h"
#include "tools/pipelines/fruxel_dataset.h"
#include "tools/pipelines/keypoints_export.h"
#include "tools/pipelines/scannet_export.h"
#include "tools/pipelines/scannet_labels.h"

namespace gtforge {
namespace {

namespace fs = std::filesystem;
using testing::SourceDir;
using testing::TempDir;

// Records what a pipeline reports.
class RecordingReporter : public ProgressReporter {
 public:
  void Begin(const std::string& task, long long total) override {
    std::lock_guard<std::mutex> lock(mutex_);
    tasks.push_back(task);
    totals.push_back(total);
  }
  void Advance(long long steps) override { advanced += steps; }
  void End() override { ++ended; }
  void Note(const std::string& message) override {
    std::lock_guard<std::mutex> lock(mutex_);
    notes.push_back(message);
  }
  std::vector<std::string> tasks, notes;
  std::vector<long long> totals;
  std::atomic<long long> advanced{0};
  int ended = 0;

 private:
  std::mutex mutex_;
};

TEST(Pipelines, RenderReportsEveryFrameAndWritesAManifestedDataset) {
  TempDir dir;
  WriteFileAtomic(dir / "spec.json", testing::SmallSpec().dump());
  const DatasetGenerator generator(ParseSceneSpec(dir / "spec.json"));
  GeneratorOptions o;
  o.output = dir / "ds";
  o.threads = 2;
  bool saw_staged = false;
  o.before_commit = [&](const fs::path& staged) {
    saw_staged = fs::exists(staged / "camera.json") && !fs::exists(o.output);
  };
  RecordingReporter progress;
  const GenerationSummary s = generator.Run(o, progress);
  EXPECT_EQ(s.frames, 6);
  EXPECT_EQ(progress.tasks, std::vector<std::string>{"render"});
  EXPECT_EQ(progress.totals, std::vector<long long>{6});
  EXPECT_EQ(progress.advanced, 6);
  EXPECT_EQ(progress.ended, 1);
  EXPECT_TRUE(saw_staged) << "before_commit sees the complete dataset before it replaces OUT";
  const std::set<std::string> manifest = ReadManifest(o.output);
  EXPECT_TRUE(manifest.count("camera.json"));
  EXPECT_TRUE(manifest.count("train_pbr/000001/scene_gt_info.json"));
  EXPECT_EQ(manifest.size(), ListOutputFiles(o.output).size()) << "the manifest lists exactly what is there";

  // The fruxel pass adds its parts to the dataset and to its manifest.
  FruxelDatasetOptions f;
  f.dataset = o.output;
  f.slices = 8;
  f.downsample = 8;
  RecordingReporter fruxel_progress;
  const FruxelDatasetSummary fs_summary = RunFruxelDataset(f, fruxel_progress);
  EXPECT_EQ(fs_summary.frames, 6);
  EXPECT_EQ(fruxel_progress.advanced, 6);
  EXPECT_TRUE(ReadManifest(o.output).count("train_pbr/000000/fruxel/000002.npy"));
  EXPECT_EQ(ReadManifest(o.output).size(), ListOutputFiles(o.output).size());
  // So a later --overwrite of the whole dataset is allowed: everything in it is gtforge's.
  o.overwrite = true;
  o.before_commit = nullptr;
  EXPECT_NO_THROW(generator.Run(o));
  EXPECT_FALSE(fs::exists(o.output / "train_pbr" / "000000" / "fruxel")) << "replaced by the new dataset";
}

TEST(Pipelines, ScannetExportAndKeypointsAsFunctions) {
  TempDir dir;
  ScannetExportOptions e;
  e.scans = {{"scene0000_00", SourceDir() / "samples" / "scannet" / "scene0000_00"}};
  e.output = dir / "votenet";
  e.labels_tsv = DefaultScannetLabelsTsv();
  RecordingReporter progress;
  const std::vector<ScannetExportScan> scans = RunScannetExport(e, progress);
  ASSERT_EQ(scans.size(), 1u);
  EXPECT_GT(scans[0].vertices, 0u);
  EXPECT_GT(scans[0].boxes, 0u);
  EXPECT_EQ(progress.advanced, 1);
  EXPECT_EQ(ReadManifest(e.output), (std::set<std::string>{"scene0000_00_bbox.npy", "scene0000_00_ins_label.npy",
                                                           "scene0000_00_sem_label.npy", "scene0000_00_vert.npy"}));
  KeypointsExportOptions k;
  k.input = (SourceDir() / "samples" / "models" / "torus.ply").string();
  k.output = (dir / "kp").string();
  const KeypointsExportSummary r = RunKeypointsExport(k);
  ASSERT_EQ(r.keypoints.size(), 1u);
  EXPECT_EQ(r.keypoints.begin()->second.fps.size(), 8u);
  EXPECT_TRUE(fs::exists(dir / "kp" / "keypoints.json"));
  EXPECT_THROW(RunKeypointsExport(k), std::runtime_error) << "no silent replacement without overwrite";
}

}  // namespace
}  // namespace gtforge
