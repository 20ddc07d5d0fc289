#include "formats/image_sequence.h"

#include <opencv2/imgproc.hpp>
#include <opencv2/videoio.hpp>
#include <opencv2/videoio/registry.hpp>

#include <algorithm>
#include <cctype>
#include <cstring>
#include <mutex>
#include <stdexcept>

#include "formats/atomic_file.h"
#include "formats/image_check.h"
#include "formats/image_io.h"

namespace gtforge {

namespace fs = std::filesystem;

struct ImageSequence::Impl {
  fs::path source;
  std::vector<fs::path> files;  // folder
  int video_frames = 0;         // video
  mutable cv::VideoCapture video;
  mutable int next_video_frame = 0;
  mutable std::mutex video_mutex;
};

namespace {

bool IsImageFile(const fs::path& p) {
  std::string ext = p.extension().string();
  std::transform(ext.begin(), ext.end(), ext.begin(), [](unsigned char c) { return std::tolower(c); });
  return ext == ".png" || ext == ".jpg" || ext == ".jpeg" || ext == ".bmp" || ext == ".tif" || ext == ".tiff";
}

// The backends that decode video files. CAP_ANY would also try GPHOTO2 (it enumerates every USB
// device looking for a camera, slow and leaking in libgphoto2), V4L2 (devices) and CV_IMAGES (file
// name patterns), none of which reads a video file.
bool IsVideoFileBackend(cv::VideoCaptureAPIs backend) {
  return backend == cv::CAP_FFMPEG || backend == cv::CAP_GSTREAMER || backend == cv::CAP_INTEL_MFX ||
         backend == cv::CAP_OPENCV_MJPEG;
}

void OpenVideo(cv::VideoCapture& video, const fs::path& path) {
  QuietOpenCvLogging();  // GStreamer / FFmpeg backend warnings would leak onto stderr
  for (const cv::VideoCaptureAPIs backend : cv::videoio_registry::getStreamBackends()) {
    if (!IsVideoFileBackend(backend)) continue;
    try {
      if (video.open(path.string(), backend) && video.isOpened()) return;
    } catch (const cv::Exception&) {
      // this backend cannot read it; the next may
    }
  }
  throw std::runtime_error(path.string() + ": cannot open as a video (OpenCV found no decoder for it)");
}

}  // namespace

ImageSequence::ImageSequence(const fs::path& source) : impl_(std::make_unique<Impl>()) {
  impl_->source = source;
  std::error_code ec;
  if (fs::is_directory(source, ec)) {
    for (const auto& e : fs::directory_iterator(source))
      if (e.is_regular_file() && IsImageFile(e.path())) impl_->files.push_back(e.path());
    std::sort(impl_->files.begin(), impl_->files.end());
    if (impl_->files.empty())
      throw std::runtime_error(source.string() + ": no image files (.png, .jpg, .jpeg, .bmp, .tif) in the folder");
  } else if (fs::is_regular_file(source, ec)) {
    // Frame counts in containers are unreliable: count by grabbing every frame once.
    OpenVideo(impl_->video, source);
    while (impl_->video.grab()) ++impl_->video_frames;
    if (impl_->video_frames == 0) throw std::runtime_error(source.string() + ": the video has no frames");
    OpenVideo(impl_->video, source);
  } else {
    throw std::runtime_error(source.string() + ": no such folder or video file");
  }
}

ImageSequence::~ImageSequence() = default;
ImageSequence::ImageSequence(ImageSequence&&) noexcept = default;

bool ImageSequence::is_video() const { return impl_->files.empty(); }
const fs::path& ImageSequence::source() const { return impl_->source; }
int ImageSequence::size() const { return is_video() ? impl_->video_frames : static_cast<int>(impl_->files.size()); }

std::string ImageSequence::Name(int i) const {
  return is_video() ? "frame " + std::to_string(i) : impl_->files.at(i).filename().string();
}

fs::path ImageSequence::Path(int i) const { return is_video() ? fs::path() : impl_->files.at(i); }

ImageSequence::StoredInfo ImageSequence::Info(int i) const {
  StoredInfo info;
  if (!is_video()) {
    const std::string bytes = ReadFileBytes(impl_->files.at(i));
    if (LooksLikeJpeg(bytes)) {
      JpegInfo jpeg;
      const std::string problem = JpegStructureProblem(bytes, &jpeg);
      if (!problem.empty()) throw std::runtime_error(impl_->files[i].string() + ": corrupt JPEG: " + problem);
      return {jpeg.width, jpeg.height, jpeg.orientation};
    }
    if (LooksLikePng(bytes) && bytes.size() >= 24) {  // IHDR: width and height, big-endian, at 16
      auto be32 = [&](size_t at) {
        int v = 0;
        for (size_t k = 0; k < 4; ++k) v = (v << 8) | static_cast<unsigned char>(bytes[at + k]);
        return v;
      };
      return {be32(16), be32(20), 1};
    }
  }
  const Image8 frame = Read(i);
  info.width = frame.width;
  info.height = frame.height;
  return info;
}

Image8 ImageSequence::Read(int i) const {
  if (i < 0 || i >= size()) throw std::out_of_range(impl_->source.string() + ": no frame " + std::to_string(i));
  if (!is_video()) return ReadPng8(impl_->files[i]);
  std::lock_guard<std::mutex> lock(impl_->video_mutex);
  if (i < impl_->next_video_frame) {
    OpenVideo(impl_->video, impl_->source);
    impl_->next_video_frame = 0;
  }
  while (impl_->next_video_frame < i) {
    impl_->video.grab();
    ++impl_->next_video_frame;
  }
  cv::Mat bgr;
  bool ok = false;
  try {
    ok = impl_->video.read(bgr) && !bgr.empty();
  } catch (const cv::Exception&) {
    ok = false;
  }
  if (!ok)
    throw std::runtime_error(impl_->source.string() + ": cannot decode frame " + std::to_string(i));
  ++impl_->next_video_frame;
  cv::Mat rgb;
  if (bgr.channels() == 3) cv::cvtColor(bgr, rgb, cv::COLOR_BGR2RGB);
  else rgb = bgr;
  Image8 out(rgb.cols, rgb.rows, rgb.channels());
  for (int y = 0; y < rgb.rows; ++y)
    std::memcpy(&out.data[static_cast<size_t>(y) * rgb.cols * rgb.channels()], rgb.ptr<uint8_t>(y),
                static_cast<size_t>(rgb.cols) * rgb.channels());
  return out;
}

}  // namespace gtforge
