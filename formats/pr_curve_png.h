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

// Axes of a general curve plot: a PrCurve's `recall` is then x and `precision` y.
struct PlotAxes {
  std::string x_label = "recall", y_label = "precision";
  double x_min = 0, x_max = 1, y_min = 0, y_max = 1;
};
// Any curves (recall-vs-threshold, histograms drawn as steps) on `axes`, as PNG bytes.
std::string EncodeCurvePlotPng(const std::string& title, const std::vector<PrCurve>& curves, const PlotAxes& axes,
                               int width = 1000, int height = 700);

// The plot image as PNG bytes (width x height pixels, RGB).
std::string EncodePrCurvePng(const std::string& title, const std::vector<PrCurve>& curves,
                             int width = 1000, int height = 700);
// Writes EncodePrCurvePng(...) to `path` atomically.
void WritePrCurvePng(const std::filesystem::path& path, const std::string& title,
                     const std::vector<PrCurve>& curves);

}  // namespace gtforge
