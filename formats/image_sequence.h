// A captured image sequence: a folder of image files (PNG, JPEG, BMP, TIFF; sorted by file name)
// or a video file decoded through OpenCV. Frames come out as 8-bit RGB (or grey) Image8.
#pragma once

#include <filesystem>
#include <memory>
#include <string>
#include <vector>

#include "libdata/image.h"

namespace gtforge {

class ImageSequence {
 public:
  // A folder opens as a folder of images, a file as a video. Throws std::runtime_error naming the
  // path when it does not exist, holds no image or cannot be decoded.
  explicit ImageSequence(const std::filesystem::path& source);
  ~ImageSequence();
  ImageSequence(ImageSequence&&) noexcept;
  bool is_video() const;
  const std::filesystem::path& source() const;
  int size() const;
  // "000012.png" for a folder (the file name), "frame 12" for a video.
  std::string Name(int i) const;
  // The file of frame i (folder only; empty for a video).
  std::filesystem::path Path(int i) const;
  // Frame i. Folder frames can be read in any order and from many threads; video frames must be
  // read from one thread, fastest in increasing order (going back reopens the file).
  Image8 Read(int i) const;

  // Size of frame i as stored, and the EXIF orientation of a JPEG (1 = none). PNG and JPEG sizes
  // come from their headers without decoding; other files and video frames are decoded.
  // gtforge reads pixels as stored and never applies the EXIF orientation (it is a display hint;
  // the stored pixels are the sensor's, for which one K holds whichever way the phone was held).
  struct StoredInfo {
    int width = 0, height = 0, exif_orientation = 1;
  };
  StoredInfo Info(int i) const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace gtforge
