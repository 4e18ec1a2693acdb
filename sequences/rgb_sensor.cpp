#include "sequences/rgb_sensor.hpp"

#include <opencv2/core/utility.hpp>
#include <opencv2/imgproc.hpp>

#include <algorithm>
#include <cmath>

#include "sequences/noise.hpp"

namespace vti::sequences {

double response_curve(double x) {
  x = std::clamp(x, 0.0, 1.0);
  return x <= 0.0031308 ? 12.92 * x : 1.055 * std::pow(x, 1.0 / 2.4) - 0.055;
}

ResponseLut::ResponseLut() {
  for (int i = 0; i < kSize; ++i) table_[i] = 255.0 * response_curve(static_cast<double>(i) / (kSize - 1));
}

RgbSensor::RgbSensor(const CameraModel& m, const RgbSensorOptions& options) : o_(options) {
  vignette_.create(m.height, m.width, CV_32F);
  const double rmax2 = (m.cx * m.cx + m.cy * m.cy);
  for (int v = 0; v < m.height; ++v)
    for (int u = 0; u < m.width; ++u) {
      const double r2 = ((u - m.cx) * (u - m.cx) + (v - m.cy) * (v - m.cy)) / rmax2;
      vignette_.at<float>(v, u) = static_cast<float>(1.0 - o_.vignetting * r2);
    }
}

double RgbSensor::predicted_mean(const cv::Mat& radiance, const Exposure& e) const {
  double sum = 0;
  int n = 0;
  const double k = o_.sensitivity * e.exposure_s * e.gain / o_.full_well_e;
  for (int v = 0; v < radiance.rows; v += 4)
    for (int u = 0; u < radiance.cols; u += 4) {
      const cv::Vec3f c = radiance.at<cv::Vec3f>(v, u);
      const double l = (0.299 * c[0] + 0.587 * c[1] + 0.114 * c[2]) * vignette_.at<float>(v, u);
      sum += lut_(l * k);
      ++n;
    }
  return sum / std::max(1, n);
}

cv::Mat RgbSensor::capture(const cv::Mat& radiance, const Exposure& e, uint64_t noise_key) const {
  const int h = radiance.rows, w = radiance.cols;
  Workspace& ws = *ws_;
  // Optical stage: collected electrons (unbounded), with vignetting.
  ws.electrons.create(h, w, CV_32FC3);
  const float k = static_cast<float>(o_.sensitivity * e.exposure_s);
  cv::parallel_for_(cv::Range(0, h), [&](const cv::Range& rows) {
    for (int v = rows.start; v < rows.end; ++v) {
      const cv::Vec3f* in = radiance.ptr<cv::Vec3f>(v);
      const float* vig = vignette_.ptr<float>(v);
      cv::Vec3f* out = ws.electrons.ptr<cv::Vec3f>(v);
      for (int u = 0; u < w; ++u) out[u] = in[u] * (k * vig[u]);
    }
  });
  // Veiling glare: a wide PSF (computed at 1/8 resolution) and a narrower halo (1/2 resolution).
  cv::resize(ws.electrons, ws.small8, cv::Size(std::max(1, w / 8), std::max(1, h / 8)), 0, 0, cv::INTER_AREA);
  cv::GaussianBlur(ws.small8, ws.small8, cv::Size(0, 0), std::max(1.0, w / 128.0));
  cv::resize(ws.small8, ws.veil, ws.electrons.size(), 0, 0, cv::INTER_LINEAR);
  cv::resize(ws.electrons, ws.small2, cv::Size(std::max(1, w / 2), std::max(1, h / 2)), 0, 0, cv::INTER_AREA);
  cv::GaussianBlur(ws.small2, ws.small2, cv::Size(0, 0), std::max(1.0, w / 320.0));
  cv::resize(ws.small2, ws.halo, ws.electrons.size(), 0, 0, cv::INTER_LINEAR);
  const float keep = static_cast<float>(1.0 - o_.veil_fraction - o_.halo_fraction);
  const float vf = static_cast<float>(o_.veil_fraction), hf = static_cast<float>(o_.halo_fraction);
  const float fw = static_cast<float>(o_.full_well_e);
  ws.excess.create(h, w, CV_32FC3);
  cv::parallel_for_(cv::Range(0, h), [&](const cv::Range& rows) {
    for (int v = rows.start; v < rows.end; ++v) {
      cv::Vec3f* el = ws.electrons.ptr<cv::Vec3f>(v);
      const cv::Vec3f* ve = ws.veil.ptr<cv::Vec3f>(v);
      const cv::Vec3f* ha = ws.halo.ptr<cv::Vec3f>(v);
      cv::Vec3f* ex = ws.excess.ptr<cv::Vec3f>(v);
      for (int u = 0; u < w; ++u) {
        el[u] = el[u] * keep + ve[u] * vf + ha[u] * hf;
        for (int c = 0; c < 3; ++c) ex[u][c] = std::max(0.f, el[u][c] - fw);
      }
    }
  });
  // Blooming: charge above full well spills into neighbouring pixels.
  cv::GaussianBlur(ws.excess, ws.spill, cv::Size(0, 0), std::max(0.8, w / 320.0));

  cv::Mat out(h, w, CV_8UC3);
  const CounterRng rng(noise_key, 0xC0105);
  const double read = o_.read_noise_e, gain = e.gain, bloom = o_.bloom_fraction;
  cv::parallel_for_(cv::Range(0, h), [&](const cv::Range& rows) {
    for (int v = rows.start; v < rows.end; ++v) {
      const cv::Vec3f* in = ws.electrons.ptr<cv::Vec3f>(v);
      const cv::Vec3f* sp = ws.spill.ptr<cv::Vec3f>(v);
      cv::Vec3b* o = out.ptr<cv::Vec3b>(v);
      for (int u = 0; u < w; ++u)
        for (int c = 0; c < 3; ++c) {
          const double sig = std::min(in[u][c], fw) + bloom * sp[u][c];
          const uint64_t idx = (static_cast<uint64_t>(v) * w + u) * 3 + c;
          // Shot noise (Poisson, Gaussian approximation) and read noise, both before the gain.
          const double noisy = sig + std::sqrt(std::max(sig, 0.0)) * rng.fast_normal(2 * idx) +
                               read * rng.fast_normal(2 * idx + 1);
          const double y = lut_(noisy * gain / fw);
          o[u][2 - c] = static_cast<uint8_t>(std::min(255.0, std::max(0.0, y + 0.5)));  // RGB -> BGR
        }
    }
  });
  return out;
}

Exposure auto_exposure_step(const Exposure& cur, double measured_mean, const RgbSensorOptions& o) {
  // The error is measured in the linear domain (inverting the ~2.2 gamma of the response).
  const double m = std::clamp(measured_mean, 1.0, 254.0);
  const double log_err = 2.2 * std::log(o.ae_target / m);
  const double step = std::clamp(o.ae_rate * log_err, -o.ae_max_step, o.ae_max_step);
  const double product = std::clamp(cur.exposure_s * cur.gain * std::exp(step), o.min_exposure_s,
                                    o.max_exposure_s * o.max_gain);
  Exposure next;
  next.exposure_s = std::min(product, o.max_exposure_s);
  next.gain = std::max(1.0, product / next.exposure_s);
  return next;
}

}  // namespace vti::sequences
