#include "annotate/board_capture_sim.h"

#include <opencv2/imgproc.hpp>

#include <algorithm>
#include <cmath>

#include "annotate/aruco.h"
#include "libdata/random.h"
#include "render/renderer.h"

namespace gtforge {

namespace {

constexpr uint64_t kJitterStream = 0xB0A2D, kNoiseStream = 0x7015E;

Image8 GrayToRgb(const Image8& gray) {
  Image8 rgb(gray.width, gray.height, 3);
  for (size_t i = 0; i < gray.data.size(); ++i)
    for (int k = 0; k < 3; ++k) rgb.data[i * 3 + k] = gray.data[i];
  return rgb;
}

// The printed board: a plane textured with the board image, whose model frame (x right, y up,
// normal +z, v = 0 at the image top) maps to the board frame by a half turn about x.
TriangleMesh BoardPlane(const BoardCaptureOptions& o) {
  const Image8 image = DrawBoard(o.board, o.px_per_metre, o.margin_px);
  TriangleMesh plane = MakePlane(static_cast<float>(image.width / o.px_per_metre),
                                 static_cast<float>(image.height / o.px_per_metre));
  plane.name = "board";
  plane.texture = GrayToRgb(image);
  return plane;
}

Rigid3 BoardFromPlane(const BoardCaptureOptions& o) {
  // The image is the grid plus equal margins, so its centre is the grid's centre.
  return Rigid3(Eigen::Vector3d(1, -1, -1).asDiagonal(),
                Eigen::Vector3d(o.board.Width() / 2, o.board.Height() / 2, 0));
}

}  // namespace

BoardCaptureSimulator::BoardCaptureSimulator(const BoardCaptureOptions& options,
                                             std::vector<BoardCaptureObject> objects)
    : options_(options), objects_(std::move(objects)), library_({}) {
  options_.camera.Check();
  std::vector<TriangleMesh> meshes;
  for (const BoardCaptureObject& o : objects_) meshes.push_back(o.mesh);
  meshes.push_back(BoardPlane(options_));
  TriangleMesh occluder = MakeBox(Eigen::Vector3f(1, 1, 0.002f));
  occluder.name = "occluder";
  occluder.base_color = {0.25f, 0.2f, 0.18f};
  meshes.push_back(std::move(occluder));
  library_ = MeshLibrary(std::move(meshes));
}

Rigid3 BoardCaptureSimulator::CameraPose(int frame) const {
  const BoardCaptureOptions& o = options_;
  const double s = o.frames > 1 ? static_cast<double>(frame) / (o.frames - 1) : 0.5;
  const double azimuth = 2 * M_PI * frame / std::max(1, o.frames);
  const double sweep = 0.5 - 0.5 * std::cos(2 * M_PI * s);  // 0 -> 1 -> 0 over the orbit
  const double distance = o.min_distance + (o.max_distance - o.min_distance) * sweep;
  const double elevation = (o.max_elevation_deg + (o.min_elevation_deg - o.max_elevation_deg) * sweep) * M_PI / 180;
  const Eigen::Vector3d centre(o.board.Width() / 2, o.board.Height() / 2, 0);
  // Above the printed face means z < 0 in the board frame.
  const Eigen::Vector3d eye = centre + distance * Eigen::Vector3d(std::cos(elevation) * std::cos(azimuth),
                                                                  std::cos(elevation) * std::sin(azimuth),
                                                                  -std::sin(elevation));
  // A hand-held wobble: a seeded rotation of up to 1 degree about a random axis of the camera.
  Random rng = Random::For({o.seed, static_cast<uint64_t>(frame), kJitterStream});
  const Eigen::Vector3d axis = Eigen::Vector3d(rng.Normal(), rng.Normal(), rng.Normal()).normalized();
  const Eigen::Matrix3d wobble = Eigen::AngleAxisd(rng.Uniform() * M_PI / 180, axis).toRotationMatrix();
  const Rigid3 look = LookAt(eye, centre, -Eigen::Vector3d::UnitZ());
  return Rigid3(wobble, Eigen::Vector3d::Zero()) * look;
}

BoardCaptureFrame BoardCaptureSimulator::Render(int frame) const {
  const BoardCaptureOptions& o = options_;
  BoardCaptureFrame out;
  out.cam_from_board = CameraPose(frame);
  out.occluded = std::find(o.occluded_frames.begin(), o.occluded_frames.end(), frame) != o.occluded_frames.end();
  std::vector<MeshInstance> instances;
  for (size_t i = 0; i < objects_.size(); ++i) instances.push_back({static_cast<int>(i), objects_[i].board_from_model});
  const int plane = static_cast<int>(objects_.size());
  instances.push_back({plane, BoardFromPlane(o)});
  if (out.occluded) {
    // Four dark cards 15 cm in front of the lens leave only a window of a quarter of the image's
    // width and height at its centre: a few markers of the board stay in view.
    const double z = 0.15, half = 0.5;  // the card is 1 m square
    const double left = (0.375 * o.camera.width - o.camera.cx) / o.camera.fx * z;
    const double right = (0.625 * o.camera.width - o.camera.cx) / o.camera.fx * z;
    const double top = (0.375 * o.camera.height - o.camera.cy) / o.camera.fy * z;
    const double bottom = (0.625 * o.camera.height - o.camera.cy) / o.camera.fy * z;
    const Rigid3 board_from_cam = Inverse(out.cam_from_board);
    for (const Eigen::Vector3d& at : {Eigen::Vector3d(left - half, 0, z), Eigen::Vector3d(right + half, 0, z),
                                      Eigen::Vector3d(0, top - half, z), Eigen::Vector3d(0, bottom + half, z)})
      instances.push_back({plane + 1, board_from_cam * Rigid3(Eigen::Matrix3d::Identity(), at)});
  }
  const RayScene scene(library_, instances);
  RenderOptions ro;
  ro.threads = o.threads;
  ro.supersample = o.supersample;
  ro.ambient = 0.45;
  ro.lights = {{Eigen::Vector3d(o.board.Width() * 0.3, o.board.Height() * 0.4, -1.2), 0.75}};
  ro.background = {0.35f, 0.33f, 0.3f};
  FrameBuffers buffers = RenderFrame(scene, o.camera, out.cam_from_board, ro);
  out.depth = std::move(buffers.depth);

  cv::Mat rgb(buffers.rgb.height, buffers.rgb.width, CV_8UC3, buffers.rgb.data.data()), blurred;
  if (o.blur_sigma_px > 0) cv::GaussianBlur(rgb, blurred, cv::Size(0, 0), o.blur_sigma_px);
  else blurred = rgb;
  Random rng = Random::For({o.seed, static_cast<uint64_t>(frame), kNoiseStream});
  out.rgb = Image8(buffers.rgb.width, buffers.rgb.height, 3);
  const uint8_t* src = blurred.ptr<uint8_t>(0);
  for (size_t i = 0; i < out.rgb.data.size(); ++i) {
    const double v = src[i] + o.noise_sigma * rng.Normal();
    out.rgb.data[i] = static_cast<uint8_t>(std::clamp(std::lround(v), 0L, 255L));
  }
  return out;
}

}  // namespace gtforge
