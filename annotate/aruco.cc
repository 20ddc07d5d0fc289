#include "annotate/aruco.h"

#include "annotate/aruco_cv_internal.h"

#include <opencv2/aruco.hpp>
#include <opencv2/calib3d.hpp>
#include <opencv2/imgproc.hpp>

#include <cmath>
#include <cstdio>
#include <stdexcept>

namespace gtforge {

using namespace aruco_internal;

namespace {

struct DictionaryName {
  const char* name;
  cv::aruco::PREDEFINED_DICTIONARY_NAME id;
};
constexpr DictionaryName kDictionaries[] = {
    {"DICT_4X4_50", cv::aruco::DICT_4X4_50},       {"DICT_4X4_100", cv::aruco::DICT_4X4_100},
    {"DICT_4X4_250", cv::aruco::DICT_4X4_250},     {"DICT_4X4_1000", cv::aruco::DICT_4X4_1000},
    {"DICT_5X5_50", cv::aruco::DICT_5X5_50},       {"DICT_5X5_100", cv::aruco::DICT_5X5_100},
    {"DICT_5X5_250", cv::aruco::DICT_5X5_250},     {"DICT_5X5_1000", cv::aruco::DICT_5X5_1000},
    {"DICT_6X6_50", cv::aruco::DICT_6X6_50},       {"DICT_6X6_100", cv::aruco::DICT_6X6_100},
    {"DICT_6X6_250", cv::aruco::DICT_6X6_250},     {"DICT_6X6_1000", cv::aruco::DICT_6X6_1000},
    {"DICT_7X7_50", cv::aruco::DICT_7X7_50},       {"DICT_7X7_100", cv::aruco::DICT_7X7_100},
    {"DICT_7X7_250", cv::aruco::DICT_7X7_250},     {"DICT_7X7_1000", cv::aruco::DICT_7X7_1000},
    {"DICT_ARUCO_ORIGINAL", cv::aruco::DICT_ARUCO_ORIGINAL},
    {"DICT_APRILTAG_16h5", cv::aruco::DICT_APRILTAG_16h5},
    {"DICT_APRILTAG_25h9", cv::aruco::DICT_APRILTAG_25h9},
    {"DICT_APRILTAG_36h10", cv::aruco::DICT_APRILTAG_36h10},
    {"DICT_APRILTAG_36h11", cv::aruco::DICT_APRILTAG_36h11},
};

cv::Ptr<cv::aruco::Dictionary> Dictionary(const std::string& name) {
  for (const DictionaryName& d : kDictionaries)
    if (name == d.name) return cv::aruco::getPredefinedDictionary(d.id);
  std::string names;
  for (const DictionaryName& d : kDictionaries) names += std::string(names.empty() ? "" : ", ") + d.name;
  throw std::invalid_argument("board: unknown dictionary \"" + name + "\" (expected one of " + names + ")");
}

cv::Ptr<cv::aruco::GridBoard> MakeGridBoard(const ArucoBoardSpec& b) {
  return cv::aruco::GridBoard::create(b.markers_x, b.markers_y, static_cast<float>(b.marker_length),
                                      static_cast<float>(b.marker_separation), Dictionary(b.dictionary), b.first_id);
}

cv::Mat Gray(const Image8& image) {
  if (image.channels == 1) return AsMat(image);
  if (image.channels != 3) throw std::invalid_argument("tracking needs a gray or RGB image");
  cv::Mat gray;
  cv::cvtColor(AsMat(image), gray, cv::COLOR_RGB2GRAY);
  return gray;
}

}  // namespace

void SetOpenCvThreads(int threads) { cv::setNumThreads(threads); }

std::vector<std::string> ArucoDictionaryNames() {
  std::vector<std::string> names;
  for (const DictionaryName& d : kDictionaries) names.push_back(d.name);
  return names;
}

int ArucoDictionarySize(const std::string& name) { return Dictionary(name)->bytesList.rows; }

void CheckBoard(const ArucoBoardSpec& board) {
  board.Check();
  const int size = ArucoDictionarySize(board.dictionary);
  if (board.first_id + board.MarkerCount() > size)
    throw std::invalid_argument("board: ids " + std::to_string(board.first_id) + ".." +
                                std::to_string(board.first_id + board.MarkerCount() - 1) + " do not fit " +
                                board.dictionary + ", which holds " + std::to_string(size) + " markers");
}

Image8 DrawBoard(const ArucoBoardSpec& board, double px_per_metre, int margin_px) {
  CheckBoard(board);
  if (!(px_per_metre > 0)) throw std::invalid_argument("board image: px_per_metre must be > 0");
  if (margin_px < 0) throw std::invalid_argument("board image: margin must be >= 0 px");
  const int w = static_cast<int>(std::lround(board.Width() * px_per_metre)) + 2 * margin_px;
  const int h = static_cast<int>(std::lround(board.Height() * px_per_metre)) + 2 * margin_px;
  cv::Mat img;
  MakeGridBoard(board)->draw(cv::Size(w, h), img, margin_px, 1);
  return FromMat(img);
}

CornerRefinement CornerRefinementFromName(const std::string& name) {
  if (name == "none") return CornerRefinement::kNone;
  if (name == "subpix") return CornerRefinement::kSubpix;
  if (name == "contour") return CornerRefinement::kContour;
  if (name == "apriltag") return CornerRefinement::kApriltag;
  throw std::invalid_argument("corner refinement: expected none, subpix, contour or apriltag, got \"" + name + "\"");
}

void TrackOptions::Check() const {
  if (refinement_window < 1) throw std::invalid_argument("--refine-window must be >= 1 px");
  if (min_markers < 1) throw std::invalid_argument("--min-markers must be >= 1");
  if (!(max_rms_px > 0)) throw std::invalid_argument("--max-rms must be > 0 px");
  if (!(ambiguity_ratio >= 0)) throw std::invalid_argument("--flip-ratio must be >= 0");
  if (detect_max_side < 0) throw std::invalid_argument("--detect-max-side must be >= 0 px");
}

struct BoardTracker::Impl {
  ArucoBoardSpec spec;
  CaptureCamera camera;
  TrackOptions options;
  cv::Ptr<cv::aruco::GridBoard> board;
  cv::Ptr<cv::aruco::DetectorParameters> params;
  cv::Mat k, dist;  // empty without a camera
  bool has_camera = false;
};

BoardTracker::BoardTracker(const ArucoBoardSpec& board, const CaptureCamera& camera, const TrackOptions& options)
    : BoardTracker(board, options) {
  camera.pinhole.Check();
  impl_->camera = camera;
  impl_->k = CameraMatrix(camera);
  impl_->dist = DistortionVector(camera);
  impl_->has_camera = true;
}

BoardTracker::BoardTracker(const ArucoBoardSpec& board, const TrackOptions& options)
    : impl_(std::make_unique<Impl>()) {
  CheckBoard(board);
  options.Check();
  impl_->spec = board;
  impl_->options = options;
  impl_->board = MakeGridBoard(board);
  impl_->params = cv::aruco::DetectorParameters::create();
  switch (options.refinement) {
    case CornerRefinement::kNone: impl_->params->cornerRefinementMethod = cv::aruco::CORNER_REFINE_NONE; break;
    case CornerRefinement::kSubpix: impl_->params->cornerRefinementMethod = cv::aruco::CORNER_REFINE_SUBPIX; break;
    case CornerRefinement::kContour: impl_->params->cornerRefinementMethod = cv::aruco::CORNER_REFINE_CONTOUR; break;
    case CornerRefinement::kApriltag: impl_->params->cornerRefinementMethod = cv::aruco::CORNER_REFINE_APRILTAG; break;
  }
  impl_->params->cornerRefinementWinSize = options.refinement_window;
}

BoardTracker::~BoardTracker() = default;

int BoardTracker::DetectOnly(const Image8& image) const {
  std::vector<std::vector<cv::Point2f>> corners;
  std::vector<int> ids;
  cv::aruco::detectMarkers(Gray(image), impl_->board->dictionary, corners, ids, impl_->params);
  return static_cast<int>(ids.size());
}

namespace {

double RotationDegBetween(const cv::Mat& rvec_a, const cv::Mat& rvec_b) {
  const Rigid3 a = PoseFromRvecTvec(rvec_a, cv::Mat::zeros(3, 1, CV_64F));
  const Rigid3 b = PoseFromRvecTvec(rvec_b, cv::Mat::zeros(3, 1, CV_64F));
  return std::abs(Eigen::AngleAxisd(a.rotation.transpose() * b.rotation).angle()) * 180 / M_PI;
}


}  // namespace

std::vector<MarkerDetection> BoardTracker::Detect(const Image8& image, double* detect_scale) const {
  const Impl& s = *impl_;
  const cv::Mat gray = Gray(image);
  std::vector<std::vector<cv::Point2f>> corners, rejected;
  std::vector<int> ids;
  const int side = std::max(gray.cols, gray.rows);
  double scale = 1;
  if (s.options.detect_max_side > 0 && side > s.options.detect_max_side) {
    // Search on a downscaled copy, then bring every corner (and rejected candidate) back to full
    // resolution: pixel centres map as (x + 0.5) / scale - 0.5.
    scale = static_cast<double>(s.options.detect_max_side) / side;
    cv::Mat small;
    cv::resize(gray, small, cv::Size(), scale, scale, cv::INTER_AREA);
    cv::aruco::detectMarkers(small, s.board->dictionary, corners, ids, s.params, rejected);
    for (auto* list : {&corners, &rejected})
      for (std::vector<cv::Point2f>& quad : *list)
        for (cv::Point2f& p : quad) p = (p + cv::Point2f(0.5f, 0.5f)) / static_cast<float>(scale) - cv::Point2f(0.5f, 0.5f);
    if (s.options.refinement != CornerRefinement::kNone && !ids.empty()) {
      // The small image's corners are good to a fraction of its pixel: a window of the
      // refinement window in small pixels covers that at full resolution.
      const int win = static_cast<int>(std::ceil(s.options.refinement_window / scale));
      std::vector<cv::Point2f> flat;
      for (const auto& quad : corners) flat.insert(flat.end(), quad.begin(), quad.end());
      cv::cornerSubPix(gray, flat, cv::Size(win, win), cv::Size(-1, -1),
                       cv::TermCriteria(cv::TermCriteria::MAX_ITER | cv::TermCriteria::EPS, 30, 0.01));
      for (size_t m = 0; m < corners.size(); ++m)
        for (int c = 0; c < 4; ++c) corners[m][c] = flat[m * 4 + c];
    }
  } else {
    cv::aruco::detectMarkers(gray, s.board->dictionary, corners, ids, s.params, rejected);
  }
  if (s.options.refine_detected && !ids.empty()) {
    cv::aruco::refineDetectedMarkers(gray, s.board, corners, ids, rejected, s.k, s.dist, 10.f, 3.f, true,
                                     cv::noArray(), s.params);
  }
  if (detect_scale) *detect_scale = scale;
  std::vector<MarkerDetection> out;
  for (size_t m = 0; m < ids.size(); ++m) {
    if (s.spec.IndexOfId(ids[m]) < 0) continue;
    MarkerDetection det;
    det.id = ids[m];
    for (int c = 0; c < 4; ++c) det.corners[c] = {corners[m][c].x, corners[m][c].y};
    out.push_back(det);
  }
  return out;
}

BoardDetection BoardTracker::Track(const Image8& image) const {
  const Impl& s = *impl_;
  if (!s.has_camera) throw std::logic_error("BoardTracker::Track needs a camera");
  BoardDetection out;
  out.markers = Detect(image, &out.detect_scale);
  std::vector<cv::Point3d> object;
  std::vector<cv::Point2d> pixels;
  for (const MarkerDetection& det : out.markers) {
    for (const Eigen::Vector2d& c : det.corners) pixels.emplace_back(c.x(), c.y());
    for (const cv::Point3d& p : BoardCorners(s.spec, s.spec.IndexOfId(det.id))) object.push_back(p);
  }
  FrameTrack& t = out.track;
  t.markers = static_cast<int>(out.markers.size());
  if (t.markers == 0) {
    t.verdict = TrackVerdict::kNoMarkers;
    t.reason = "no marker of the board found";
    return out;
  }
  // IPPE gives both planar solutions; each is refined by Levenberg-Marquardt on every corner and
  // the better one is the pose. The other one measures how likely a flip is.
  std::vector<cv::Mat> rvecs, tvecs;
  cv::solvePnPGeneric(object, pixels, s.k, s.dist, rvecs, tvecs, false, cv::SOLVEPNP_IPPE);
  std::vector<double> rms(rvecs.size());
  for (size_t i = 0; i < rvecs.size(); ++i) {
    cv::solvePnPRefineLM(object, pixels, s.k, s.dist, rvecs[i], tvecs[i]);
    rms[i] = ReprojectionRms(object, pixels, rvecs[i], tvecs[i], s.k, s.dist);
  }
  const size_t best = rvecs.size() > 1 && rms[1] < rms[0] ? 1 : 0;
  t.rms_px = rms[best];
  t.cam_from_board = PoseFromRvecTvec(rvecs[best], tvecs[best]);
  if (rvecs.size() > 1) {
    out.flip_rms_px = rms[1 - best];
    out.flip_deg = RotationDegBetween(rvecs[0], rvecs[1]);
  }
  char reason[200];
  if (t.markers < s.options.min_markers) {
    t.verdict = TrackVerdict::kTooFewMarkers;
    std::snprintf(reason, sizeof(reason), "%d board markers found, at least %d needed", t.markers,
                  s.options.min_markers);
    t.reason = reason;
  } else if (t.rms_px > s.options.max_rms_px) {
    t.verdict = TrackVerdict::kHighRms;
    std::snprintf(reason, sizeof(reason), "reprojection RMS %.3f px above the limit %.3f px", t.rms_px,
                  s.options.max_rms_px);
    t.reason = reason;
  } else {
    t.verdict = TrackVerdict::kAccepted;
    if (s.options.ambiguity_ratio > 1 && rvecs.size() > 1 && out.flip_deg > s.options.ambiguity_min_deg &&
        out.flip_rms_px <= s.options.ambiguity_ratio * t.rms_px) {
      // Small: the detected corners' bounding box diagonal against the image diagonal. Frontal:
      // the board normal (its z axis) against the ray to the detected corners' centroid.
      double min_x = 1e300, min_y = 1e300, max_x = -1e300, max_y = -1e300;
      Eigen::Vector3d centroid = Eigen::Vector3d::Zero();
      for (size_t i = 0; i < pixels.size(); ++i) {
        min_x = std::min(min_x, pixels[i].x), max_x = std::max(max_x, pixels[i].x);
        min_y = std::min(min_y, pixels[i].y), max_y = std::max(max_y, pixels[i].y);
        centroid += *t.cam_from_board * Eigen::Vector3d(object[i].x, object[i].y, object[i].z);
      }
      const double extent = std::hypot(max_x - min_x, max_y - min_y) / std::hypot(image.width, image.height);
      const Eigen::Vector3d normal = t.cam_from_board->rotation.col(2);
      const double view_deg = std::acos(std::min(1.0, std::abs(normal.dot(centroid.normalized())))) * 180 / M_PI;
      if (extent < s.options.ambiguity_small_fraction || view_deg < s.options.ambiguity_frontal_deg) {
        t.verdict = TrackVerdict::kAmbiguousPose;
        std::snprintf(reason, sizeof(reason),
                      "the flipped planar pose (%.1f deg away) fits almost as well: RMS %.3f vs %.3f px (ratio "
                      "limit %.2f); board spans %.0f %% of the image diagonal, seen %.0f deg off its normal",
                      out.flip_deg, out.flip_rms_px, t.rms_px, s.options.ambiguity_ratio, extent * 100, view_deg);
        t.reason = reason;
      }
    }
  }
  return out;
}

}  // namespace gtforge
