// `gtforge bench NAME`: one measurement per capability, each printing its figures beside a
// reference measured in the same run, as a ratio; medians of repeats. One file per benchmark,
// one registry (benches.cc); each function adds its subcommand under `bench`.
#pragma once

#include <CLI/CLI.hpp>

namespace gtforge {

// Adds `gtforge bench` and every benchmark below under it.
void AddBenchCommand(CLI::App& app, int& exit_code);

// render: the GT pass (depth + instance) against raw Embree primary rays on the same scene,
// thread scaling, shaded frames, full BOP frames/s with every file written.
void AddRenderBench(CLI::App& bench, int& exit_code);
// fruxel: fruxel volumes/s on the sample scene (all-hits slicing, with and without writing),
// against one Embree parity ray per cell (Open3D RaycastingScene.compute_occupancy).
void AddFruxelBench(CLI::App& bench, int& exit_code);
// eval-det: EvaluateDetections on a ScanNet-val-sized random problem (312 scenes x 1000
// predictions, 18 classes), plus reading the predictions JSON.
void AddEvalDetBench(CLI::App& bench, int& exit_code);
// keypoints: FPS for K keypoints on a 1M-vertex mesh against a brute-force O(N*K^2) reference.
void AddKeypointsBench(CLI::App& bench, int& exit_code);
// boxes: per-instance boxes of a ScanNet-sized labelled cloud, per box kind, against OpenCV's
// cv::minAreaRect for the upright rectangles.
void AddBoxesBench(CLI::App& bench, int& exit_code);
// scannet: scannet export and scannet images on a ScanNet-sized synthetic scan against the I/O
// floor (reading the same bytes, zlib decode alone for depth).
void AddScannetBench(CLI::App& bench, int& exit_code);
// aruco: aruco track and label frames/s on the simulated capture against OpenCV's marker
// detection alone and raw Embree rays of the same frames.
void AddArucoBench(CLI::App& bench, int& exit_code);
// codecs: gtforge's own codecs against the Debian library made for each: the 16-bit PNG encoder
// vs libspng and OpenCV (libpng), the PLY reader vs assimp, NPY vs one fwrite/fread.
void AddCodecsBench(CLI::App& bench, int& exit_code);
// eval-pose: BOP19 pose errors/s per type over a rendered dataset, VSD against its renders alone,
// the whole error pass on 1 and N threads.
void AddEvalPoseBench(CLI::App& bench, int& exit_code);
// validate: frames validated/s (every check, GT re-rendered) against the render pass of the same
// frames in the same run.
void AddValidateBench(CLI::App& bench, int& exit_code);

// path: the path tracer (render mode "path") against raw Embree incoherent rays on the same
// scene: Mpaths/s, Mrays/s and their ratio, seconds per frame at 16/64/256 spp.
void AddPathBench(CLI::App& bench, int& exit_code);
// sample: ImVoxelNet training samples/s against the read+decode floor of the same images and a
// numpy implementation of the same encoder.
void AddSampleBench(CLI::App& bench, int& exit_code);
// eval-mask: mask IoU on RLE runs against a per-pixel loop, and the whole eval mask scoring.
void AddEvalMaskBench(CLI::App& bench, int& exit_code);
// eval-voxel: eval voxel's IoU and surface distance against naive loops of the same metrics.
void AddEvalVoxelBench(CLI::App& bench, int& exit_code);
// decode: distance and vector voting instances/s (640x480, 8 keypoints) against the same voting
// in numpy (tools/bench/decode_bench.cc).
void AddDecodeBench(CLI::App& bench, int& exit_code);

}  // namespace gtforge
