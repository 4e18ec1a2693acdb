#include "core/thermal/fieldscale.hpp"

#include <algorithm>
#include <cmath>

#include "core/common/error.hpp"

namespace vti::thermal {

void grid_min_max(const cv::Mat& raw, int grid, cv::Mat* min_grid, cv::Mat* max_grid) {
  require(raw.type() == CV_64F && raw.rows >= grid && raw.cols >= grid, "grid_min_max: image smaller than the grid");
  // Cells of floor(size / grid) pixels, as the reference; the remainder rows/columns are ignored.
  const int ch = raw.rows / grid, cw = raw.cols / grid;
  *min_grid = cv::Mat(grid, grid, CV_64F);
  *max_grid = cv::Mat(grid, grid, CV_64F);
  for (int i = 0; i < grid; ++i)
    for (int j = 0; j < grid; ++j) {
      double lo, hi;
      cv::minMaxLoc(raw(cv::Rect(j * cw, i * ch, cw, ch)), &lo, &hi);
      min_grid->at<double>(i, j) = lo;
      max_grid->at<double>(i, j) = hi;
    }
}

void suppress_local_extrema(cv::Mat& g, int distance, double threshold, bool maxima) {
  if (distance <= 0 || threshold <= 0) return;
  // Sequential, in place, in raster order: a cell sees the already suppressed cells before it
  // (the behaviour of the reference implementation).
  for (int i = 0; i < g.rows; ++i)
    for (int j = 0; j < g.cols; ++j) {
      double sum = 0, lo = 1e300, hi = -1e300;
      int n = 0;
      for (int a = std::max(0, i - distance); a <= std::min(g.rows - 1, i + distance); ++a)
        for (int b = std::max(0, j - distance); b <= std::min(g.cols - 1, j + distance); ++b) {
          if (a == i && b == j) continue;
          const double v = g.at<double>(a, b);
          sum += v;
          lo = std::min(lo, v);
          hi = std::max(hi, v);
          ++n;
        }
      if (n == 0) continue;
      const double mean = sum / n;
      double& c = g.at<double>(i, j);
      if (maxima && c >= hi && c - mean > threshold) c = mean + threshold;
      if (!maxima && c <= lo && mean - c > threshold) c = mean - threshold;
    }
}

void message_passing(cv::Mat& g, int iterations, bool increase) {
  for (int it = 0; it < iterations; ++it) {
    cv::Mat next(g.size(), CV_64F);
    for (int i = 0; i < g.rows; ++i)
      for (int j = 0; j < g.cols; ++j) {
        double sum = 0;
        int n = 0;
        for (int a = std::max(0, i - 1); a <= std::min(g.rows - 1, i + 1); ++a)
          for (int b = std::max(0, j - 1); b <= std::min(g.cols - 1, j + 1); ++b) {
            sum += g.at<double>(a, b);
            ++n;
          }
        const double mean = sum / n, self = g.at<double>(i, j);
        next.at<double>(i, j) = increase ? std::max(mean, self) : std::min(mean, self);
      }
    g = next;
  }
}

cv::Mat rescale_with_fields(const cv::Mat& raw, const cv::Mat& min_grid, const cv::Mat& max_grid) {
  cv::Mat lo, hi;
  cv::resize(min_grid, lo, raw.size(), 0, 0, cv::INTER_LINEAR);
  cv::resize(max_grid, hi, raw.size(), 0, 0, cv::INTER_LINEAR);
  cv::Mat out(raw.size(), CV_8U);
  for (int y = 0; y < raw.rows; ++y) {
    const double* r = raw.ptr<double>(y);
    const double* l = lo.ptr<double>(y);
    const double* h = hi.ptr<double>(y);
    uint8_t* o = out.ptr<uint8_t>(y);
    for (int x = 0; x < raw.cols; ++x) {
      const double a = std::min(l[x], h[x]), b = std::max(l[x], h[x]);
      const double span = b - a;
      // A degenerate field (a perfectly flat cell) maps to black rather than dividing by zero.
      o[x] = span > 1e-9 ? static_cast<uint8_t>((std::clamp(r[x], a, b) - a) / span * 255.0) : 0;
    }
  }
  return out;
}

Fieldscale::Fieldscale(const FieldscaleOptions& options) : options_(options) {
  require(options.grid >= 1, "Fieldscale grid must be >= 1", {"", 0, "grid"});
  require(options.gamma >= 0, "Fieldscale gamma must be >= 0", {"", 0, "gamma"});
  if (options_.clahe)
    clahe_ = cv::createCLAHE(options_.clahe_clip, cv::Size(options_.clahe_tiles, options_.clahe_tiles));
  gamma_lut_ = cv::Mat(1, 256, CV_8U);
  for (int i = 0; i < 256; ++i) {
    const double v = options_.gamma > 0 ? 255.0 * std::pow(i / 255.0, options_.gamma) : i;
    gamma_lut_.at<uint8_t>(0, i) = cv::saturate_cast<uint8_t>(std::floor(v));  // truncation, as the reference
  }
}

void Fieldscale::reset() {
  has_previous_ = false;
  fields_ = {};
}

cv::Mat Fieldscale::process(const cv::Mat& raw) {
  require(!raw.empty() && raw.channels() == 1, "Fieldscale expects a single-channel raw image");
  cv::Mat img;
  raw.convertTo(img, CV_64F);
  cv::Mat min_grid, max_grid;
  grid_min_max(img, options_.grid, &min_grid, &max_grid);
  suppress_local_extrema(max_grid, options_.suppression_distance, options_.max_diff, true);
  suppress_local_extrema(min_grid, options_.suppression_distance, options_.min_diff, false);
  message_passing(min_grid, options_.iterations, false);
  message_passing(max_grid, options_.iterations, true);
  if (options_.video && has_previous_) {
    const double a = options_.video_new_weight;
    min_grid = a * min_grid + (1.0 - a) * fields_.min_grid;
    max_grid = a * max_grid + (1.0 - a) * fields_.max_grid;
  }
  fields_.min_grid = min_grid;
  fields_.max_grid = max_grid;
  has_previous_ = true;
  cv::Mat out = rescale_with_fields(img, min_grid, max_grid);
  if (options_.gamma > 0) cv::LUT(out, gamma_lut_, out);
  if (clahe_) clahe_->apply(out, out);
  return out;
}

}  // namespace vti::thermal
