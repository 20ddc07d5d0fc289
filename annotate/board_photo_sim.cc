#include "annotate/board_photo_sim.h"

#include <opencv2/calib3d.hpp>
#include <opencv2/imgproc.hpp>

#include <algorithm>
#include <cmath>

#include "annotate/aruco.h"
#include "libdata/random.h"

namespace gtforge {

namespace {

constexpr uint64_t kViewStream = 0x7E3A1, kPhotoNoiseStream = 0x9F0E5;

// Camera intrinsics of the supersampled image: pixel centres map as x_s = s * (x + 0.5) - 0.5.
cv::Matx33d SupersampledK(const PinholeCamera& c, int s) {
  return {c.fx * s, 0, s * (c.cx + 0.5) - 0.5, 0, c.fy * s, s * (c.cy + 0.5) - 0.5, 0, 0, 1};
}

// Normalized camera coordinates (z = 1) of a board texture pixel centre (u, v):
// board point X = (u + 0.5 - margin) / ppm, then [r1 r2 t].
cv::Matx33d NormalizedFromTexture(const BoardPhotoOptions& o, const Rigid3& cam_from_board) {
  const double inv = 1.0 / o.px_per_metre, shift = (0.5 - o.margin_px) * inv;
  const cv::Matx33d board_from_tex(inv, 0, shift, 0, inv, shift, 0, 0, 1);
  const Eigen::Matrix3d& r = cam_from_board.rotation;
  const Eigen::Vector3d& t = cam_from_board.translation;
  const cv::Matx33d plane(r(0, 0), r(0, 1), t.x(), r(1, 0), r(1, 1), t.y(), r(2, 0), r(2, 1), t.z());
  return plane * board_from_tex;
}

}  // namespace

Rigid3 RandomBoardView(const ArucoBoardSpec& board, const RandomViewOptions& o, uint64_t seed, int index) {
  Random rng = Random::For({seed, static_cast<uint64_t>(index), kViewStream});
  const double tilt = std::acos(1 - rng.Uniform() * (1 - std::cos(o.max_tilt_deg * M_PI / 180)));  // uniform on the cap
  const double azimuth = rng.Uniform(0, 2 * M_PI), roll = rng.Uniform(0, 2 * M_PI);
  const double distance = rng.Uniform(o.min_distance, o.max_distance);
  const Eigen::Vector3d target(board.Width() * (0.5 + o.offset_fraction * rng.Uniform(-1, 1)),
                               board.Height() * (0.5 + o.offset_fraction * rng.Uniform(-1, 1)), 0);
  // Above the printed face is z < 0.
  const Eigen::Vector3d dir(std::sin(tilt) * std::cos(azimuth), std::sin(tilt) * std::sin(azimuth), -std::cos(tilt));
  const Eigen::Vector3d eye = target + distance * dir;
  const Eigen::Vector3d z = -dir;  // optical axis, towards the target
  const Eigen::Vector3d helper = std::abs(z.x()) < 0.9 ? Eigen::Vector3d::UnitX() : Eigen::Vector3d::UnitY();
  const Eigen::Vector3d x0 = z.cross(helper).normalized(), y0 = z.cross(x0);
  const Eigen::Vector3d x = std::cos(roll) * x0 + std::sin(roll) * y0, y = z.cross(x);
  Eigen::Matrix3d cam_from_board_r;
  cam_from_board_r.row(0) = x.transpose();
  cam_from_board_r.row(1) = y.transpose();
  cam_from_board_r.row(2) = z.transpose();
  return Rigid3(cam_from_board_r, -(cam_from_board_r * eye));
}

BoardPhotoSimulator::BoardPhotoSimulator(const BoardPhotoOptions& options) : options_(options) {
  CheckBoard(options.board);
  options.camera.pinhole.Check();
  texture_ = DrawBoard(options.board, options.px_per_metre, options.margin_px);
  if (options.camera.distortion.empty()) return;
  // Each supersampled pixel's ray: undistort its position in the original pixel grid.
  const PinholeCamera& c = options.camera.pinhole;
  const int s = options.supersample, w = c.width * s, h = c.height * s;
  std::vector<cv::Point2f> pixels;
  pixels.reserve(static_cast<size_t>(w) * h);
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x)
      pixels.emplace_back(static_cast<float>((x + 0.5) / s - 0.5), static_cast<float>((y + 0.5) / s - 0.5));
  const cv::Matx33d k(c.fx, 0, c.cx, 0, c.fy, c.cy, 0, 0, 1);
  std::vector<cv::Point2f> normalized;
  cv::undistortPoints(pixels, normalized, k, options.camera.distortion, cv::noArray(), cv::noArray(),
                      cv::TermCriteria(cv::TermCriteria::COUNT | cv::TermCriteria::EPS, 50, 1e-9));
  rays_.resize(normalized.size() * 2);
  for (size_t i = 0; i < normalized.size(); ++i) rays_[2 * i] = normalized[i].x, rays_[2 * i + 1] = normalized[i].y;
}

Image8 BoardPhotoSimulator::Render(const Rigid3& cam_from_board, PhotoDefect defect, uint64_t seed, int index) const {
  const BoardPhotoOptions& o = options_;
  const PinholeCamera& c = o.camera.pinhole;
  const int s = o.supersample, w = c.width * s, h = c.height * s;
  const cv::Mat texture(texture_.height, texture_.width, CV_8UC1, const_cast<uint8_t*>(texture_.data.data()));
  const cv::Matx33d norm_from_tex = NormalizedFromTexture(o, cam_from_board);
  cv::Mat big;
  if (rays_.empty()) {
    cv::warpPerspective(texture, big, cv::Mat(SupersampledK(c, s) * norm_from_tex), cv::Size(w, h), cv::INTER_LINEAR,
                        cv::BORDER_CONSTANT, o.background);
  } else {
    const cv::Matx33d tex_from_norm = norm_from_tex.inv();
    cv::Mat map_x(h, w, CV_32F), map_y(h, w, CV_32F);
    for (int y = 0; y < h; ++y) {
      float* mx = map_x.ptr<float>(y);
      float* my = map_y.ptr<float>(y);
      for (int x = 0; x < w; ++x) {
        const size_t i = static_cast<size_t>(y) * w + x;
        const cv::Vec3d t = tex_from_norm * cv::Vec3d(rays_[2 * i], rays_[2 * i + 1], 1);
        const bool in_front = t[2] > 0;  // a ray that meets the plane behind the camera sees background
        mx[x] = in_front ? static_cast<float>(t[0] / t[2]) : -1e6f;
        my[x] = in_front ? static_cast<float>(t[1] / t[2]) : -1e6f;
      }
    }
    cv::remap(texture, big, map_x, map_y, cv::INTER_LINEAR, cv::BORDER_CONSTANT, o.background);
  }
  cv::Mat photo;
  if (s > 1) cv::resize(big, photo, cv::Size(c.width, c.height), 0, 0, cv::INTER_AREA);
  else photo = big;
  if (defect == PhotoDefect::kOccluder) {
    Random rng = Random::For({seed, static_cast<uint64_t>(index), kPhotoNoiseStream, 1});
    const int ww = static_cast<int>(0.15 * c.width), wh = static_cast<int>(0.15 * c.height);
    const int wx = static_cast<int>(rng.Uniform(0.25, 0.6) * c.width), wy = static_cast<int>(rng.Uniform(0.25, 0.6) * c.height);
    cv::Mat card(photo.size(), CV_8UC1, cv::Scalar(45));
    photo(cv::Rect(wx, wy, ww, wh)).copyTo(card(cv::Rect(wx, wy, ww, wh)));
    photo = card;
  }
  cv::Mat blurred;
  if (o.blur_sigma_px > 0) cv::GaussianBlur(photo, blurred, cv::Size(0, 0), o.blur_sigma_px);
  else blurred = photo;
  Random rng = Random::For({seed, static_cast<uint64_t>(index), kPhotoNoiseStream});
  Image8 out(c.width, c.height, 1);
  for (int y = 0; y < c.height; ++y) {
    const uint8_t* src = blurred.ptr<uint8_t>(y);
    for (int x = 0; x < c.width; ++x) {
      const double v = src[x] + o.noise_sigma * rng.Normal();
      out.data[static_cast<size_t>(y) * c.width + x] = static_cast<uint8_t>(std::clamp(std::lround(v), 0L, 255L));
    }
  }
  return out;
}

}  // namespace gtforge
