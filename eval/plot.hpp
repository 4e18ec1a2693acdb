#pragma once
// Small line-plot renderer on OpenCV: axes with "nice" ticks, grid, labels, title and legend,
// so figures read like matplotlib's without a Python dependency.
#include <cmath>
#include <opencv2/core.hpp>
#include <string>
#include <vector>

namespace vti::eval {

struct PlotSeries {
  std::string label;
  std::vector<double> x, y;
  cv::Scalar color{0, 0, 0};  ///< BGR
  int thickness = 2;
  bool dashed = false;
  bool mark_start = false;  ///< a circle at the first point (trajectory plots)
  bool markers = false;     ///< a dot at each point and no line (values that do not run on between points)
};

struct PlotOptions {
  int width = 1000, height = 760;
  std::string title, x_label, y_label;
  bool equal_aspect = false;  ///< same metres per pixel on both axes (top views)
  double y_lo = NAN, y_hi = NAN;  ///< a fixed y range when both are finite (else the data's)
  bool legend_bottom_left = false;  ///< the legend in the lower left corner of the axes (else upper right)
};

/// The i-th colour of matplotlib's "tab10" cycle, in BGR.
cv::Scalar palette_color(size_t i);

/// Tick positions: 1/2/5 x 10^k steps, about `target` ticks covering [lo, hi].
std::vector<double> nice_ticks(double lo, double hi, int target = 6);

cv::Mat render_line_plot(const std::vector<PlotSeries>& series, const PlotOptions& options);

/// Writes a PNG; throws vti::Error naming the file on failure.
void write_png(const std::string& path, const cv::Mat& image);

}  // namespace vti::eval
