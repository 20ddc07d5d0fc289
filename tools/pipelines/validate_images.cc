// validate: image files read for every kind, checked before they are decoded (formats/image_check.h)
// so a truncated or damaged file is one finding naming it.
#include "formats/atomic_file.h"
#include "formats/image_check.h"
#include "tools/pipelines/validate_kinds.h"

namespace gtforge {

std::optional<std::string> CompleteImageFile(const std::filesystem::path& path, const std::string& file,
                                             const std::string& check, FindingSink& sink, bool decode_jpeg) {
  std::string bytes;
  try {
    bytes = ReadFileBytes(path);
  } catch (const std::exception& e) {
    sink.Add(MakeFinding(check, file, e.what()));
    return std::nullopt;
  }
  const bool jpg = LooksLikeJpeg(bytes) || path.extension() == ".jpg" || path.extension() == ".jpeg";
  std::string problem = jpg ? JpegStructureProblem(bytes) : PngStructureProblem(bytes);
  if (problem.empty() && jpg && decode_jpeg) problem = JpegDecodeProblem(bytes);
  if (!problem.empty()) {
    sink.Add(MakeFinding(check, file, std::string(jpg ? "JPEG " : "PNG ") + problem));
    return std::nullopt;
  }
  return bytes;
}

}  // namespace gtforge
