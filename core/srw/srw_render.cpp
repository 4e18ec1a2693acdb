#include "core/srw/srw_render.hpp"

#include <opencv2/imgproc.hpp>

#include <algorithm>
#include <cmath>

#include "core/common/error.hpp"

namespace vti::srw {

cv::Mat dog_response(const cv::Mat& unit, double sigma) {
  cv::Mat a, b, d;
  cv::GaussianBlur(unit, a, cv::Size(), sigma);
  cv::GaussianBlur(unit, b, cv::Size(), 1.6 * sigma);
  cv::absdiff(a, b, d);
  return d;
}

cv::Mat colourise(const cv::Mat& map, double percentile) {
  cv::Mat f;
  map.convertTo(f, CV_32F);
  std::vector<float> v(f.begin<float>(), f.end<float>());
  const size_t k = std::min(v.size() - 1, static_cast<size_t>(percentile / 100.0 * (v.size() - 1)));
  std::nth_element(v.begin(), v.begin() + k, v.end());
  const float top = std::max(v[k], 1e-12f);
  cv::Mat u8;
  f.convertTo(u8, CV_8U, 255.0 / top);
  cv::Mat bgr;
  cv::applyColorMap(u8, bgr, cv::COLORMAP_INFERNO);
  return bgr;
}

cv::Mat display_image(const cv::Mat& raw) {
  cv::Mat out;
  if (raw.depth() == CV_8U) {
    out = raw;
  } else {
    double lo, hi;
    cv::Mat grey = raw;
    if (raw.channels() != 1) cv::cvtColor(raw, grey, cv::COLOR_BGR2GRAY);
    cv::minMaxLoc(grey, &lo, &hi);
    grey.convertTo(out, CV_8U, 255.0 / std::max(hi - lo, 1e-9), -lo * 255.0 / std::max(hi - lo, 1e-9));
  }
  if (out.channels() == 1) cv::cvtColor(out, out, cv::COLOR_GRAY2BGR);
  return out;
}

cv::Mat compose_grid(const std::vector<Panel>& panels, int columns, double scale) {
  require(!panels.empty() && columns >= 1, "compose_grid: no panels");
  cv::Size cell(0, 0);
  std::vector<cv::Mat> scaled;
  for (const Panel& p : panels) {
    cv::Mat s;
    cv::resize(p.image, s, cv::Size(), scale, scale, cv::INTER_AREA);
    cell.width = std::max(cell.width, s.cols);
    cell.height = std::max(cell.height, s.rows);
    scaled.push_back(s);
  }
  const int rows = (static_cast<int>(panels.size()) + columns - 1) / columns;
  const int label_h = 22, gap = 4;
  // Labels shrink with small panels (low-resolution sequence profiles) so they do not overlap.
  const double font = 0.45 * std::min(1.0, cell.width / 330.0);
  cv::Mat out((cell.height + label_h + gap) * rows, (cell.width + gap) * columns, CV_8UC3, cv::Scalar(255, 255, 255));
  for (size_t i = 0; i < panels.size(); ++i) {
    const int r = static_cast<int>(i) / columns, c = static_cast<int>(i) % columns;
    const cv::Point o(c * (cell.width + gap), r * (cell.height + label_h + gap));
    cv::putText(out, panels[i].label, o + cv::Point(4, 16), cv::FONT_HERSHEY_SIMPLEX, font, cv::Scalar(0, 0, 0), 1,
                cv::LINE_AA);
    scaled[i].copyTo(out(cv::Rect(o.x, o.y + label_h, scaled[i].cols, scaled[i].rows)));
  }
  return out;
}

cv::Mat render_srw_figure(const cv::Mat& rgb_raw, const cv::Mat& tir_raw, const cv::Mat& tir_display8,
                          const SrwOptions& options, double scale) {
  const cv::Mat rgb_unit = to_unit(rgb_raw, 8), tir_unit = to_unit(tir_raw, 14);
  const SrwMap rgb = compute_srw_unit(rgb_unit, 8, options);
  const SrwMap tir = compute_srw_unit(tir_unit, 14, options);
  // Each map on its own colour scale (99th percentile): the [0,1] gradients of a 14-bit scene
  // are ~10x smaller than those of an 8-bit one, and a shared scale would show TIR as black.
  // The labels carry the frame weights.
  const cv::Mat rgb_c = colourise(rgb.srw), tir_c = colourise(tir.srw);
  std::vector<Panel> panels{
      {display_image(rgb_raw), "RGB"},
      {rgb_c, cv::format("SRW RGB, HNR %.4f", rgb.hnr)},
      {colourise(dog_response(rgb_unit)), "DoG RGB"},
      {display_image(tir_display8), "TIR (Fieldscale view)"},
      {tir_c, cv::format("SRW TIR (raw), HNR %.4f", tir.hnr)},
      {colourise(dog_response(tir_unit)), "DoG TIR"},
  };
  return compose_grid(panels, 3, scale);
}

}  // namespace vti::srw
