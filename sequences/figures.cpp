#include "sequences/figures.hpp"

#include <opencv2/imgproc.hpp>

#include <algorithm>
#include <cmath>
#include <vector>

namespace vti::sequences {

namespace {
double percentile(std::vector<float> v, double p) {
  if (v.empty()) return 0;
  const size_t k = static_cast<size_t>(std::clamp(p, 0.0, 1.0) * (v.size() - 1));
  std::nth_element(v.begin(), v.begin() + k, v.end());
  return v[k];
}
cv::Mat grey_of(const cv::Mat& bgr8) {
  cv::Mat g;
  if (bgr8.channels() == 3) cv::cvtColor(bgr8, g, cv::COLOR_BGR2GRAY);
  else g = bgr8;
  return g;
}
}  // namespace

double saturated_fraction(const cv::Mat& bgr8) {
  size_t n = 0;
  for (int v = 0; v < bgr8.rows; ++v) {
    const uint8_t* p = bgr8.ptr<uint8_t>(v);
    for (int u = 0; u < bgr8.cols; ++u) {
      bool sat = false;
      for (int c = 0; c < bgr8.channels(); ++c) sat |= p[u * bgr8.channels() + c] >= 250;
      n += sat;
    }
  }
  return static_cast<double>(n) / std::max<size_t>(1, bgr8.total());
}

double mean_intensity(const cv::Mat& bgr8) { return cv::mean(grey_of(bgr8))[0]; }

double gradient_density(const cv::Mat& bgr8, double threshold) {
  cv::Mat g;
  grey_of(bgr8).convertTo(g, CV_32F);
  cv::GaussianBlur(g, g, cv::Size(5, 5), 1.2);
  size_t n = 0, total = 0;
  for (int v = 1; v + 1 < g.rows; ++v)
    for (int u = 1; u + 1 < g.cols; ++u) {
      const float gx = 0.5f * (g.at<float>(v, u + 1) - g.at<float>(v, u - 1));
      const float gy = 0.5f * (g.at<float>(v + 1, u) - g.at<float>(v - 1, u));
      n += std::sqrt(gx * gx + gy * gy) > threshold;
      ++total;
    }
  return static_cast<double>(n) / std::max<size_t>(1, total);
}

double column_stripe_amplitude(const cv::Mat& counts16) {
  cv::Mat f;
  counts16.convertTo(f, CV_32F);
  // Rows where the scene is locally flat (a wide horizontal difference below kFlat counts): there
  // the horizontal second difference is the stripe pattern plus noise, not scene edges.
  constexpr float kFlat = 25.f;
  std::vector<float> stripes;
  std::vector<float> col;
  col.reserve(f.rows);
  for (int u = 4; u + 4 < f.cols; ++u) {
    col.clear();
    for (int v = 0; v < f.rows; ++v) {
      const float* r = f.ptr<float>(v);
      if (std::abs(r[u + 4] - r[u - 4]) > kFlat || std::abs(r[u + 2] - r[u - 2]) > kFlat) continue;
      col.push_back(r[u] - 0.5f * (r[u - 1] + r[u + 1]));
    }
    if (col.size() < static_cast<size_t>(f.rows / 5)) continue;  // too little flat scene in this column
    stripes.push_back(static_cast<float>(percentile(col, 0.5)));
  }
  if (stripes.size() < 8) return 0.0;
  double mean = 0, sq = 0;
  for (float s : stripes) mean += s;
  mean /= stripes.size();
  for (float s : stripes) sq += (s - mean) * (s - mean);
  return std::sqrt(sq / stripes.size()) / std::sqrt(1.5);
}

nlohmann::json ThermalStats::to_json() const {
  return {{"min", min},           {"max", max},           {"p1", p1},
          {"p50", p50},           {"p99", p99},           {"grad_p50", grad_p50},
          {"grad_p90", grad_p90}, {"grad_p99", grad_p99}, {"stripe_amplitude", stripe_amplitude}};
}

ThermalStats thermal_stats(const cv::Mat& counts16) {
  ThermalStats s;
  cv::Mat f;
  counts16.convertTo(f, CV_32F);
  double lo, hi;
  cv::minMaxLoc(f, &lo, &hi);
  s.min = lo, s.max = hi;
  std::vector<float> vals(f.begin<float>(), f.end<float>());
  s.p1 = percentile(vals, 0.01), s.p50 = percentile(vals, 0.5), s.p99 = percentile(vals, 0.99);
  std::vector<float> grad;
  grad.reserve(f.total());
  for (int v = 1; v + 1 < f.rows; ++v)
    for (int u = 1; u + 1 < f.cols; ++u) {
      const float gx = 0.5f * (f.at<float>(v, u + 1) - f.at<float>(v, u - 1));
      const float gy = 0.5f * (f.at<float>(v + 1, u) - f.at<float>(v - 1, u));
      grad.push_back(std::sqrt(gx * gx + gy * gy));
    }
  s.grad_p50 = percentile(grad, 0.5), s.grad_p90 = percentile(grad, 0.9), s.grad_p99 = percentile(grad, 0.99);
  s.stripe_amplitude = column_stripe_amplitude(counts16);
  return s;
}

}  // namespace vti::sequences
