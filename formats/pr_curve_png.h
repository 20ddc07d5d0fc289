// Precision-recall plots as PNG (drawn with OpenCV, written through WriteFileAtomic): axes with
// ticks and a grid, one coloured curve per class, a legend with each class's AP.
#pragma once

#include <filesystem>
#include <string>
#include <vector>

namespace gtforge {

struct PrCurve {
  std::string name;                       // legend text, e.g. "chair"
  std::string value;                      // legend's second column, e.g. "AP 88.7"
  std::vector<double> recall, precision;  // one point per score-sorted prediction
};

// The plot image as PNG bytes (width x height pixels, RGB).
std::string EncodePrCurvePng(const std::string& title, const std::vector<PrCurve>& curves,
                             int width = 1000, int height = 700);
// Writes EncodePrCurvePng(...) to `path` atomically.
void WritePrCurvePng(const std::filesystem::path& path, const std::string& title,
                     const std::vector<PrCurve>& curves);

}  // namespace gtforge
