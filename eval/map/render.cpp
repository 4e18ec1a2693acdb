#include "eval/map/render.hpp"

#include <algorithm>
#include <cmath>

#include <fmt/format.h>
#include <opencv2/imgproc.hpp>

#include "core/common/error.hpp"

namespace vti::map {

namespace {
const cv::Scalar kBackground(38, 34, 30), kText(235, 235, 235), kEstimate(255, 220, 60), kTruth(90, 230, 90);

double point_value(const ColouredPoint& p, bool calibrated) { return calibrated ? p.temperature_k : p.counts; }

double quantile(std::vector<double> v, double q) {
  if (v.empty()) return 0;
  const size_t k = std::min(v.size() - 1, static_cast<size_t>(q * static_cast<double>(v.size())));
  std::nth_element(v.begin(), v.begin() + static_cast<long>(k), v.end());
  return v[k];
}

cv::Vec3b colour_of(double f) {
  cv::Mat one(1, 1, CV_8UC1, cv::Scalar(std::clamp(static_cast<int>(std::lround(255 * f)), 0, 255)));
  cv::Mat c;
  cv::applyColorMap(one, c, cv::COLORMAP_INFERNO);
  return c.at<cv::Vec3b>(0, 0);
}

// A view: rotation of world into screen axes (x right, y up, z towards the viewer).
struct View {
  Mat3 R;
  const char* name;
};

View top_view() { return {Mat3::Identity(), "top"}; }
View oblique_view() {
  const Mat3 yaw = Eigen::AngleAxisd(-0.6, Vec3::UnitZ()).toRotationMatrix();
  const Mat3 tilt = Eigen::AngleAxisd(-0.95, Vec3::UnitX()).toRotationMatrix();
  return {tilt * yaw, "oblique"};
}

void draw_panel(cv::Mat& img, const cv::Rect& panel, const View& view, const RenderInput& in,
                const std::vector<cv::Vec3b>& colours) {
  // Fit the points' central 98 % and the whole trajectory into the panel.
  std::vector<double> xs, ys;
  for (const auto& p : in.points) {
    const Vec3 s = view.R * p.p;
    xs.push_back(s.x());
    ys.push_back(s.y());
  }
  double x0 = quantile(xs, 0.01), x1 = quantile(xs, 0.99), y0 = quantile(ys, 0.01), y1 = quantile(ys, 0.99);
  for (const auto* path : {&in.trajectory, &in.truth})
    for (const auto& q : *path) {
      const Vec3 s = view.R * q;
      x0 = std::min(x0, s.x()), x1 = std::max(x1, s.x()), y0 = std::min(y0, s.y()), y1 = std::max(y1, s.y());
    }
  const double margin = 30, span = std::max({x1 - x0, (y1 - y0) * panel.width / std::max(1, panel.height), 1e-3});
  const double scale = (panel.width - 2 * margin) / span;
  const double cx = 0.5 * (x0 + x1), cy = 0.5 * (y0 + y1);
  auto to_px = [&](const Vec3& w) {
    const Vec3 s = view.R * w;
    return cv::Point2d(panel.x + panel.width / 2.0 + scale * (s.x() - cx), panel.y + panel.height / 2.0 - scale * (s.y() - cy));
  };
  // Far points first so that near ones cover them.
  std::vector<size_t> order(in.points.size());
  for (size_t i = 0; i < order.size(); ++i) order[i] = i;
  std::vector<double> depth(in.points.size());
  for (size_t i = 0; i < depth.size(); ++i) depth[i] = (view.R * in.points[i].p).z();
  std::sort(order.begin(), order.end(), [&](size_t a, size_t b) { return depth[a] < depth[b]; });
  cv::Mat roi = img(panel);
  for (size_t i : order) {
    const cv::Point2d q = to_px(in.points[i].p) - cv::Point2d(panel.x, panel.y);
    if (q.x < 0 || q.y < 0 || q.x >= panel.width || q.y >= panel.height) continue;
    cv::circle(roi, cv::Point(static_cast<int>(q.x), static_cast<int>(q.y)), 1, cv::Scalar(colours[i]), cv::FILLED);
  }
  auto polyline = [&](const std::vector<Vec3>& path, const cv::Scalar& c, int thickness) {
    std::vector<cv::Point> px;
    for (const auto& w : path) px.push_back(to_px(w));
    if (px.size() >= 2) cv::polylines(img, px, false, c, thickness, cv::LINE_AA);
  };
  polyline(in.truth, kTruth, 4);  // wider, under the estimate: visible where the two agree
  polyline(in.trajectory, kEstimate, 2);
  cv::putText(img, view.name, cv::Point(panel.x + 10, panel.y + 24), cv::FONT_HERSHEY_SIMPLEX, 0.7, kText, 1, cv::LINE_AA);
  // A scale bar of a round length near a fifth of the panel.
  const double want = panel.width / 5.0 / scale;
  const double step = std::pow(10.0, std::floor(std::log10(want)));
  const double len = want >= 5 * step ? 5 * step : want >= 2 * step ? 2 * step : step;
  const cv::Point a(panel.x + 12, panel.y + panel.height - 14), b(a.x + static_cast<int>(len * scale), a.y);
  cv::line(img, a, b, kText, 2);
  cv::putText(img, fmt::format("{:g} m", len), cv::Point(b.x + 6, b.y + 5), cv::FONT_HERSHEY_SIMPLEX, 0.5, kText, 1,
              cv::LINE_AA);
}
}  // namespace

cv::Mat render_views(const RenderInput& in, int width) {
  require(!in.points.empty(), "nothing to render: the map has no points");
  const int bar_w = 110, title_h = 40;
  const int panel_w = (width - bar_w) / 2, panel_h = static_cast<int>(panel_w * 0.8);
  cv::Mat img(panel_h + title_h, width, CV_8UC3, kBackground);
  std::vector<double> v;
  for (const auto& p : in.points) v.push_back(point_value(p, in.calibrated));
  const double lo = quantile(v, 0.02), hi = std::max(quantile(v, 0.98), lo + 1e-3);
  std::vector<cv::Vec3b> colours;
  for (size_t i = 0; i < v.size(); ++i) {
    const auto& c = in.points[i].rgb;
    colours.push_back(in.by_rgb ? cv::Vec3b(c[2], c[1], c[0]) : colour_of((v[i] - lo) / (hi - lo)));
  }
  draw_panel(img, cv::Rect(0, title_h, panel_w, panel_h), top_view(), in, colours);
  draw_panel(img, cv::Rect(panel_w, title_h, panel_w, panel_h), oblique_view(), in, colours);
  cv::putText(img, in.title, cv::Point(10, 27), cv::FONT_HERSHEY_SIMPLEX, 0.7, kText, 1, cv::LINE_AA);
  // Legend of the lines, then the colour bar.
  int lx = width - bar_w - 330;
  cv::line(img, cv::Point(lx, 22), cv::Point(lx + 30, 22), kEstimate, 2);
  cv::putText(img, "estimate", cv::Point(lx + 36, 27), cv::FONT_HERSHEY_SIMPLEX, 0.55, kText, 1, cv::LINE_AA);
  if (!in.truth.empty()) {
    lx += 140;
    cv::line(img, cv::Point(lx, 22), cv::Point(lx + 30, 22), kTruth, 2);
    cv::putText(img, "ground truth", cv::Point(lx + 36, 27), cv::FONT_HERSHEY_SIMPLEX, 0.55, kText, 1, cv::LINE_AA);
  }
  if (in.by_rgb) return img;
  const int bx = width - bar_w + 15, by0 = title_h + 30, by1 = title_h + panel_h - 30;
  for (int y = by0; y <= by1; ++y) {
    const double f = static_cast<double>(by1 - y) / (by1 - by0);
    cv::line(img, cv::Point(bx, y), cv::Point(bx + 22, y), cv::Scalar(colour_of(f)), 1);
  }
  const double offset = in.calibrated ? -273.15 : 0.0;
  for (int k = 0; k <= 4; ++k) {
    const double f = k / 4.0;
    const int y = static_cast<int>(by1 - f * (by1 - by0));
    cv::putText(img, fmt::format("{:.1f}", lo + f * (hi - lo) + offset), cv::Point(bx + 27, y + 5),
                cv::FONT_HERSHEY_SIMPLEX, 0.45, kText, 1, cv::LINE_AA);
  }
  cv::putText(img, in.calibrated ? "deg C" : "counts", cv::Point(bx - 5, by0 - 12), cv::FONT_HERSHEY_SIMPLEX, 0.5, kText,
              1, cv::LINE_AA);
  return img;
}

}  // namespace vti::map
