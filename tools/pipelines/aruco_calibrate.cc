#include "tools/pipelines/aruco_calibrate.h"

#include <filesystem>

#include "formats/aruco_io.h"
#include "formats/image_sequence.h"
#include "formats/output_folder.h"
#include "tools/pipelines/aruco_capture.h"

namespace gtforge {

namespace fs = std::filesystem;

BoardCalibration RunArucoCalibrate(const ArucoCalibrateOptions& options, ProgressReporter& reporter) {
  const ArucoCalibrateOptions& a = options;
  const ArucoBoardSpec board = ReadBoardSpec(a.board);
  CheckBoard(board);
  a.calibration.Check();
  TrackOptions detect = a.detect;
  detect.refinement = CornerRefinementFromName(a.refine);
  StagedFile output(a.output, a.overwrite);  // checked now, published at the end
  const ImageSequence sequence{fs::path(a.images)};
  ImageSetInfo set = CheckImageSet(sequence);
  if (sequence.is_video()) {
    const Image8 first = sequence.Read(0);
    set.width = first.width, set.height = first.height;
  }
  if (set.exif_rotated > 0)
    reporter.Note(std::to_string(set.exif_rotated) + " JPEG(s), first " + set.first_rotated +
                  ", carry an EXIF orientation: calibrated as stored (unrotated), as `aruco track` reads them");
  const BoardTracker detector(board, detect);
  SetOpenCvThreads(1);  // photos run in parallel instead
  std::vector<std::vector<MarkerDetection>> views(sequence.size());
  ProgressTask progress(reporter, "detect", sequence.size());
  ForEachFrameBatch(sequence, a.threads, [&](int i, const Image8& image) {
    if (image.width != set.width || image.height != set.height)
      throw std::runtime_error(FrameWhere(sequence, i) + ": frame is " + std::to_string(image.width) + "x" +
                               std::to_string(image.height) + ", the first " + std::to_string(set.width) + "x" +
                               std::to_string(set.height));
    views[i] = detector.Detect(image);
    progress.Advance();
  });
  progress.Finish();
  BoardCalibration result = CalibrateFromBoard(board, views, set.width, set.height, a.calibration);
  for (int i = 0; i < sequence.size(); ++i) result.images[i].image = sequence.Name(i);
  CameraCalibrationReport report;
  report.rms_px = result.rms_px;
  report.board = fs::absolute(a.board).lexically_normal().string();
  report.source = fs::absolute(a.images).lexically_normal().string();
  report.images = result.images;
  WriteCalibratedCamera(output.path(), result.camera, report);
  output.Commit();
  return result;
}

}  // namespace gtforge
