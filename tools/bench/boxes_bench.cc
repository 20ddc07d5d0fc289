#include "tools/bench/benches.h"

#include <Eigen/Geometry>
#include <cmath>
#include <cstdio>
#include <opencv2/imgproc.hpp>
#include <vector>

#include "annotate/instance_boxes.h"
#include "libdata/parallel.h"
#include "libdata/random.h"
#include "tools/bench/bench_timing.h"

namespace gtforge {

namespace {

// `instances` cuboids of random size (0.2..2 m), yaw and a small tilt, `per_instance` points
// each, uniform on their surfaces.
std::vector<std::vector<Eigen::Vector3d>> MakeCloud(int instances, int per_instance) {
  std::vector<std::vector<Eigen::Vector3d>> out;
  for (int k = 0; k < instances; ++k) {
    Random rng = Random::For({0xB0C5, static_cast<uint64_t>(k)});
    const Eigen::Vector3d size(rng.Uniform(0.2, 2), rng.Uniform(0.2, 2), rng.Uniform(0.2, 2));
    const Eigen::Matrix3d r = (Eigen::AngleAxisd(rng.Uniform(0, 2 * M_PI), Eigen::Vector3d::UnitZ()) *
                               Eigen::AngleAxisd(rng.Uniform(-0.2, 0.2), Eigen::Vector3d::UnitX()))
                                  .toRotationMatrix();
    const Eigen::Vector3d c(rng.Uniform(-4, 4), rng.Uniform(-4, 4), rng.Uniform(0, 2));
    std::vector<Eigen::Vector3d> pts;
    for (int i = 0; i < per_instance; ++i) {
      Eigen::Vector3d q(rng.Uniform(-0.5, 0.5), rng.Uniform(-0.5, 0.5), rng.Uniform(-0.5, 0.5));
      q[rng.Below(3)] = rng.Below(2) ? 0.5 : -0.5;  // onto a face
      pts.push_back(c + r * q.cwiseProduct(size));
    }
    out.push_back(std::move(pts));
  }
  return out;
}

int BenchBoxes(int instances, int per_instance, int threads, int repeats) {
  const auto cloud = MakeCloud(instances, per_instance);
  std::vector<Eigen::Vector3d> all;
  std::vector<long long> ins, lab;
  for (size_t k = 0; k < cloud.size(); ++k)
    for (const auto& p : cloud[k]) all.push_back(p), ins.push_back(static_cast<long long>(k) + 1), lab.push_back(5);
  std::printf("cloud: %zu points, %d instances of %d surface points (tilted, yawed cuboids); median of %d\n",
              all.size(), instances, per_instance, repeats);

  std::vector<UprightBox> up(cloud.size());
  std::vector<cv::RotatedRect> cv_rect(cloud.size());
  std::vector<std::vector<cv::Point2f>> xy(cloud.size());
  for (size_t k = 0; k < cloud.size(); ++k)
    for (const auto& p : cloud[k]) xy[k].emplace_back(static_cast<float>(p.x()), static_cast<float>(p.y()));
  const double t_aabb = MedianSeconds(repeats, [&] {
    for (const auto& pts : cloud) MinMaxBox(pts);
  });
  const auto [t_up, t_cv] = MedianSecondsInterleaved(
      repeats, [&] { for (size_t k = 0; k < cloud.size(); ++k) up[k] = MinAreaUprightBox(cloud[k]); },
      [&] { for (size_t k = 0; k < cloud.size(); ++k) cv_rect[k] = cv::minAreaRect(xy[k]); });
  const double t_obb = MedianSeconds(repeats, [&] {
    for (size_t k = 0; k < cloud.size(); ++k) MinVolumeOrientedBox(cloud[k], up[k]);
  }, 0);
  InstanceBoxOptions o;
  o.threads = 1;
  const double t_all1 = MedianSeconds(repeats, [&] { ComputeInstanceBoxes(all, ins, lab, o); }, 0);
  o.threads = threads;
  const double t_alln = MedianSeconds(repeats, [&] { ComputeInstanceBoxes(all, ins, lab, o); }, 0);

  double worst = 0;  // relative area difference to OpenCV's (float32) rectangles
  for (size_t k = 0; k < cloud.size(); ++k) {
    const double a = up[k].size.x() * up[k].size.y();
    const double b = static_cast<double>(cv_rect[k].size.width) * cv_rect[k].size.height;
    worst = std::max(worst, std::abs(a - b) / b);
  }
  const double per = 1e3 / instances;
  std::printf("axis-aligned (min/max), 1 thread:         %9.3f ms/instance\n", t_aabb * per);
  std::printf("upright (hull + calipers, f64), 1 thread: %9.3f ms/instance\n", t_up * per);
  std::printf("reference cv::minAreaRect (f32), 1 thread:%9.3f ms/instance  (upright / reference: %.2fx time)\n",
              t_cv * per, t_up / t_cv);
  std::printf("oriented (CGAL OBB + refit), 1 thread:    %9.3f ms/instance\n", t_obb * per);
  std::printf("all three boxes, whole cloud:             %9.1f ms (1 thread), %.1f ms (%d threads)\n", t_all1 * 1e3,
              t_alln * 1e3, threads);
  std::printf("upright rectangle areas vs cv::minAreaRect: max relative difference %.2e (float32 reference)\n", worst);
  return worst < 1e-4 ? 0 : 1;
}

}  // namespace

void AddBoxesBench(CLI::App& bench, int& exit_code) {
  auto* cmd = bench.add_subcommand("boxes",
                                   "gtforge boxes on a ScanNet-sized cloud, per box kind, vs cv::minAreaRect");
  struct Args {
    int instances = 50, points = 3000, threads = DefaultThreadCount(), repeats = 5;
  };
  auto args = std::make_shared<Args>();
  cmd->add_option("--instances", args->instances, "instances in the cloud")->check(CLI::PositiveNumber);
  cmd->add_option("--points", args->points, "points per instance (>= 4)")->check(CLI::Range(4, 100000000));
  cmd->add_option("-j,--threads", args->threads, "threads for the all-threads figure")->check(CLI::PositiveNumber);
  cmd->add_option("--repeats", args->repeats, "timed repetitions (the median is reported)")->check(CLI::PositiveNumber);
  cmd->callback([args, &exit_code] {
    exit_code = BenchBoxes(args->instances, args->points, args->threads, args->repeats);
  });
}

}  // namespace gtforge
