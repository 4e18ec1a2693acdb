#include "sequences/tir_sensor.hpp"

#include <opencv2/core/utility.hpp>
#include <opencv2/imgproc.hpp>

#include <algorithm>
#include <cmath>

#include "sequences/noise.hpp"

namespace vti::sequences {

TirSensorOptions TirSensorOptions::strong_fpn() {
  TirSensorOptions o;
  o.gain_sigma = 0.015;
  o.column_gain_sigma = 0.008;
  o.offset_sigma = 8.0;
  o.column_sigma = 5.0;
  o.row_sigma = 0.8;
  o.drift_rate = 1.2;
  o.drift_column_rate = 0.45;
  o.drift_radial_rate = 1.0;
  return o;
}

TirSensor::TirSensor(const CameraModel& m, const TirSensorOptions& options, double image_scale, uint64_t seed)
    : o_(options), blur_px_(options.blur_sigma_px * image_scale), seed_(seed) {
  const int h = m.height, w = m.width;
  // The physical drift pattern is a property of the camera (fixed over the sequence).
  drift_pattern_.create(h, w, CV_32F);
  column_drift_.create(1, w, CV_32F);
  const CounterRng rng(seed, 0xD41F7);
  for (int u = 0; u < w; ++u) column_drift_.at<float>(0, u) = static_cast<float>(rng.normal(u));
  for (int v = 0; v < h; ++v)
    for (int u = 0; u < w; ++u) {
      const double x = (u - 0.5 * w) / (0.5 * w), y = (v - 0.5 * h) / (0.5 * h);
      drift_pattern_.at<float>(v, u) = static_cast<float>(0.5 * (x * x + y * y));
    }
  nuc(0);
}

void TirSensor::nuc(int epoch) {
  const int h = drift_pattern_.rows, w = drift_pattern_.cols;
  gain_.create(h, w, CV_32F);
  offset_.create(h, w, CV_32F);
  // Gain non-uniformity is stable (factory calibration); offsets are re-estimated at every NUC.
  const CounterRng g(seed_, 0x6A1);
  const CounterRng off(hash_combine(seed_, static_cast<uint64_t>(epoch)), 0x0FF);
  std::vector<double> col(w), row(h), col_gain(w);
  for (int u = 0; u < w; ++u) col_gain[u] = o_.column_gain_sigma * g.normal(3000000 + u);
  for (int u = 0; u < w; ++u) col[u] = o_.column_sigma * off.normal(1000000 + u);
  for (int v = 0; v < h; ++v) row[v] = o_.row_sigma * off.normal(2000000 + v);
  for (int v = 0; v < h; ++v)
    for (int u = 0; u < w; ++u) {
      const uint64_t i = static_cast<uint64_t>(v) * w + u;
      gain_.at<float>(v, u) = static_cast<float>(1.0 + o_.gain_sigma * g.normal(i) + col_gain[u]);
      offset_.at<float>(v, u) = static_cast<float>(o_.offset_sigma * off.normal(i) + col[u] + row[v]);
    }
}

cv::Mat TirSensor::capture(const cv::Mat& signal, double dt, uint64_t noise_key) const {
  cv::Mat blurred;
  cv::GaussianBlur(signal, blurred, cv::Size(0, 0), std::max(0.3, blur_px_));
  const int h = signal.rows, w = signal.cols;
  cv::Mat out(h, w, CV_16U);
  const double sigma = o_.netd_k * radiometry_.slope(295.0);  // counts per NETD at room temperature
  const double O = radiometry_.O;
  // The NUC shutter sits near the camera's temperature: gain errors act on the difference to it.
  const double s_ref = radiometry_.signal(300.0);
  const CounterRng rng(noise_key, 0x7E5);
  cv::parallel_for_(cv::Range(0, h), [&](const cv::Range& rows) {
    for (int v = rows.start; v < rows.end; ++v) {
      const float* s = blurred.ptr<float>(v);
      const float* g = gain_.ptr<float>(v);
      const float* o = offset_.ptr<float>(v);
      const float* p = drift_pattern_.ptr<float>(v);
      const float* c = column_drift_.ptr<float>(0);
      uint16_t* out_row = out.ptr<uint16_t>(v);
      for (int u = 0; u < w; ++u) {
        const double drift = dt * (o_.drift_rate + o_.drift_radial_rate * p[u] + o_.drift_column_rate * c[u]);
        const double y = s[u] + (g[u] - 1.0) * (s[u] - s_ref) + O + o[u] + drift + sigma * rng.fast_normal(static_cast<uint64_t>(v) * w + u);
        out_row[u] = static_cast<uint16_t>(std::clamp(std::lround(y), 0L, 16383L));
      }
    }
  });
  return out;
}

}  // namespace vti::sequences
