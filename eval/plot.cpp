#include "eval/plot.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "core/common/error.hpp"

namespace vti::eval {

cv::Scalar palette_color(size_t i) {
  static const cv::Scalar kTab10[] = {
      {180, 119, 31}, {14, 127, 255}, {44, 160, 44},  {40, 39, 214},  {189, 103, 148},
      {75, 86, 140},  {194, 119, 227}, {127, 127, 127}, {34, 189, 188}, {207, 190, 23}};
  return kTab10[i % 10];
}

std::vector<double> nice_ticks(double lo, double hi, int target) {
  if (!(hi > lo)) return {lo};
  const double raw = (hi - lo) / std::max(1, target);
  const double mag = std::pow(10.0, std::floor(std::log10(raw)));
  double step = mag;
  for (double m : {1.0, 2.0, 2.5, 5.0, 10.0}) {
    step = m * mag;
    if (step >= raw) break;
  }
  std::vector<double> ticks;
  for (double v = std::ceil(lo / step - 1e-9) * step; v <= hi + step * 1e-9; v += step)
    ticks.push_back(std::abs(v) < step * 1e-9 ? 0.0 : v);
  return ticks;
}

namespace {

std::string tick_text(double v, const std::vector<double>& ticks) {
  double step = ticks.size() > 1 ? ticks[1] - ticks[0] : 1.0;
  int decimals = std::max(0, static_cast<int>(std::ceil(-std::log10(step) - 1e-9)));
  if (std::abs(step * std::pow(10.0, decimals) - std::round(step * std::pow(10.0, decimals))) > 1e-6) ++decimals;
  return fmt::format("{:.{}f}", v, std::min(decimals, 6));
}

/// Dashes along a polyline with the pattern carried across vertices, so short segments of a
/// densely sampled trajectory still show gaps.
void dashed_polyline(cv::Mat& img, const std::vector<cv::Point2d>& pts, const cv::Scalar& c, int th) {
  const double dash = 10, gap = 6, period = dash + gap;
  double phase = 0;  // distance travelled within the current period
  for (size_t i = 1; i < pts.size(); ++i) {
    const cv::Point2d a = pts[i - 1], d = pts[i] - pts[i - 1];
    const double len = cv::norm(d);
    double s = 0;
    while (s < len) {
      const double in_period = std::fmod(phase + s, period);
      double step = in_period < dash ? std::min(dash - in_period, len - s) : std::min(period - in_period, len - s);
      step = std::max(step, 1e-6);  // guards against fmod round-off stalling the walk
      if (in_period < dash) cv::line(img, a + d * (s / len), a + d * ((s + step) / len), c, th, cv::LINE_AA);
      s += step;
    }
    phase = std::fmod(phase + len, period);
  }
}

void dashed_line(cv::Mat& img, cv::Point2d a, cv::Point2d b, const cv::Scalar& c, int th) {
  dashed_polyline(img, {a, b}, c, th);
}

void put_text(cv::Mat& img, const std::string& text, cv::Point org, double scale, const cv::Scalar& color,
              int thickness = 1) {
  cv::putText(img, text, org, cv::FONT_HERSHEY_SIMPLEX, scale, color, thickness, cv::LINE_AA);
}

cv::Size text_size(const std::string& text, double scale, int thickness = 1) {
  int baseline = 0;
  return cv::getTextSize(text, cv::FONT_HERSHEY_SIMPLEX, scale, thickness, &baseline);
}

}  // namespace

cv::Mat render_line_plot(const std::vector<PlotSeries>& series, const PlotOptions& o) {
  cv::Mat img(o.height, o.width, CV_8UC3, cv::Scalar(255, 255, 255));
  const int left = 95, right = 30, top = o.title.empty() ? 30 : 60, bottom = 75;
  const cv::Rect area(left, top, o.width - left - right, o.height - top - bottom);

  double xmin = std::numeric_limits<double>::infinity(), xmax = -xmin, ymin = xmin, ymax = -xmin;
  for (const auto& s : series)
    for (size_t i = 0; i < std::min(s.x.size(), s.y.size()); ++i) {
      if (!std::isfinite(s.x[i]) || !std::isfinite(s.y[i])) continue;
      xmin = std::min(xmin, s.x[i]);
      xmax = std::max(xmax, s.x[i]);
      ymin = std::min(ymin, s.y[i]);
      ymax = std::max(ymax, s.y[i]);
    }
  if (!std::isfinite(xmin)) xmin = 0, xmax = 1, ymin = 0, ymax = 1;
  if (std::isfinite(o.y_lo) && std::isfinite(o.y_hi) && o.y_hi > o.y_lo) ymin = o.y_lo, ymax = o.y_hi;
  if (xmax - xmin < 1e-12) xmin -= 0.5, xmax += 0.5;
  if (ymax - ymin < 1e-12) ymin -= 0.5, ymax += 0.5;
  const double px = 0.04 * (xmax - xmin), py = 0.06 * (ymax - ymin);
  xmin -= px, xmax += px, ymin -= py, ymax += py;
  if (o.equal_aspect) {
    const double sx = (xmax - xmin) / area.width, sy = (ymax - ymin) / area.height;
    const double s = std::max(sx, sy);
    const double cx = 0.5 * (xmin + xmax), cy = 0.5 * (ymin + ymax);
    xmin = cx - 0.5 * s * area.width, xmax = cx + 0.5 * s * area.width;
    ymin = cy - 0.5 * s * area.height, ymax = cy + 0.5 * s * area.height;
  }
  auto to_px = [&](double x, double y) {
    return cv::Point2d(area.x + (x - xmin) / (xmax - xmin) * area.width,
                       area.y + area.height - (y - ymin) / (ymax - ymin) * area.height);
  };

  const cv::Scalar grid(225, 225, 225), axis(40, 40, 40), text(30, 30, 30);
  const auto xt = nice_ticks(xmin, xmax, 8), yt = nice_ticks(ymin, ymax, 7);
  for (double v : xt) {
    const auto p = to_px(v, ymin);
    cv::line(img, {static_cast<int>(p.x), area.y}, {static_cast<int>(p.x), area.y + area.height}, grid, 1);
    cv::line(img, {static_cast<int>(p.x), area.y + area.height}, {static_cast<int>(p.x), area.y + area.height + 6}, axis, 1);
    const std::string s = tick_text(v, xt);
    const cv::Size ts = text_size(s, 0.5);
    put_text(img, s, {static_cast<int>(p.x) - ts.width / 2, area.y + area.height + 8 + ts.height + 4}, 0.5, text);
  }
  for (double v : yt) {
    const auto p = to_px(xmin, v);
    cv::line(img, {area.x, static_cast<int>(p.y)}, {area.x + area.width, static_cast<int>(p.y)}, grid, 1);
    cv::line(img, {area.x - 6, static_cast<int>(p.y)}, {area.x, static_cast<int>(p.y)}, axis, 1);
    const std::string s = tick_text(v, yt);
    const cv::Size ts = text_size(s, 0.5);
    put_text(img, s, {area.x - 10 - ts.width, static_cast<int>(p.y) + ts.height / 2}, 0.5, text);
  }

  cv::Mat canvas = img(area);
  // Drawn back to front so the first series (the ground truth in top views) stays visible.
  for (auto it = series.rbegin(); it != series.rend(); ++it) {
    const PlotSeries& s = *it;
    std::vector<cv::Point2d> pts;
    for (size_t i = 0; i < std::min(s.x.size(), s.y.size()); ++i)
      if (std::isfinite(s.x[i]) && std::isfinite(s.y[i])) pts.push_back(to_px(s.x[i], s.y[i]) - cv::Point2d(area.x, area.y));
    if (s.markers) {
      for (const auto& q : pts) cv::circle(canvas, q, 2 + s.thickness, s.color, cv::FILLED, cv::LINE_AA);
    } else if (s.dashed) {
      dashed_polyline(canvas, pts, s.color, s.thickness);
    } else {
      for (size_t i = 1; i < pts.size(); ++i) cv::line(canvas, pts[i - 1], pts[i], s.color, s.thickness, cv::LINE_AA);
    }
    if (s.mark_start && !pts.empty()) cv::circle(canvas, pts.front(), 6, s.color, 2, cv::LINE_AA);
  }
  cv::rectangle(img, area, axis, 1);

  if (!o.title.empty()) {
    const cv::Size ts = text_size(o.title, 0.75, 2);
    put_text(img, o.title, {o.width / 2 - ts.width / 2, 20 + ts.height}, 0.75, text, 2);
  }
  if (!o.x_label.empty()) {
    const cv::Size ts = text_size(o.x_label, 0.6);
    put_text(img, o.x_label, {area.x + area.width / 2 - ts.width / 2, o.height - 18}, 0.6, text);
  }
  if (!o.y_label.empty()) {
    // Drawn horizontally on a strip and rotated, as OpenCV has no vertical text.
    const cv::Size ts = text_size(o.y_label, 0.6);
    cv::Mat strip(ts.height + 10, ts.width + 10, CV_8UC3, cv::Scalar(255, 255, 255));
    put_text(strip, o.y_label, {5, ts.height + 3}, 0.6, text);
    cv::Mat rotated;
    cv::rotate(strip, rotated, cv::ROTATE_90_COUNTERCLOCKWISE);
    const int y0 = std::max(0, area.y + area.height / 2 - rotated.rows / 2);
    if (y0 + rotated.rows <= img.rows && 8 + rotated.cols <= img.cols)
      rotated.copyTo(img(cv::Rect(8, y0, rotated.cols, rotated.rows)));
  }
  // Legend, top right inside the axes.
  int lw = 0;
  for (const auto& s : series) lw = std::max(lw, text_size(s.label, 0.5).width);
  if (!series.empty() && lw > 0) {
    const int row = 22, w = lw + 60, h = row * static_cast<int>(series.size()) + 10;
    const cv::Rect box = o.legend_bottom_left ? cv::Rect(area.x + 10, area.y + area.height - h - 10, w, h)
                                              : cv::Rect(area.x + area.width - w - 10, area.y + 10, w, h);
    cv::rectangle(img, box, cv::Scalar(255, 255, 255), cv::FILLED);
    cv::rectangle(img, box, cv::Scalar(180, 180, 180), 1);
    for (size_t i = 0; i < series.size(); ++i) {
      const int y = box.y + 5 + row * static_cast<int>(i) + row / 2;
      const cv::Point2d a(box.x + 8, y), b(box.x + 40, y);
      if (series[i].markers) cv::circle(img, (a + b) * 0.5, 2 + series[i].thickness, series[i].color, cv::FILLED, cv::LINE_AA);
      else if (series[i].dashed) dashed_line(img, a, b, series[i].color, series[i].thickness);
      else cv::line(img, a, b, series[i].color, series[i].thickness, cv::LINE_AA);
      put_text(img, series[i].label, {box.x + 48, y + 5}, 0.5, text);
    }
  }
  return img;
}

void write_png(const std::string& path, const cv::Mat& image) {
  bool ok = false;
  try {
    ok = cv::imwrite(path, image);
  } catch (const cv::Exception& e) {
    throw Error(std::string("cannot write PNG: ") + e.what(), {path});
  }
  require(ok, "cannot write PNG", {path});
}

}  // namespace vti::eval
