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

RgbSensor::RgbSensor(const CameraModel& m, const RgbSensorOptions& options) : o_(options), model_(m) {
  vignette_.create(m.height, m.width, CV_32F);
  const double rmax2 = (m.cx * m.cx + m.cy * m.cy);
  for (int v = 0; v < m.height; ++v)
    for (int u = 0; u < m.width; ++u) {
      const double r2 = ((u - m.cx) * (u - m.cx) + (v - m.cy) * (v - m.cy)) / rmax2;
      vignette_.at<float>(v, u) = static_cast<float>(1.0 - o_.vignetting * r2);
    }
  // Unit rays of the 1/8-scale stray-light grid (its pixel centres in full-resolution pixels).
  const int w8 = std::max(1, m.width / 8), h8 = std::max(1, m.height / 8);
  rays8_.resize(static_cast<size_t>(w8) * h8);
  for (int y = 0; y < h8; ++y)
    for (int x = 0; x < w8; ++x) {
      Vec3 ray(0, 0, 1);
      const Vec2 uv((x + 0.5) * m.width / w8 - 0.5, (y + 0.5) * m.height / h8 - 0.5);
      if (!m.unproject(uv, &ray)) ray = Vec3(uv.x() - m.cx, uv.y() - m.cy, m.fx);
      rays8_[static_cast<size_t>(y) * w8 + x] = ray.normalized();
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

void RgbSensor::add_stray_light(const Exposure& e, const OpticsInput& in) const {
  Workspace& ws = *ws_;
  const int w8 = ws.small8.cols, h8 = ws.small8.rows;
  const double scale8 = static_cast<double>(w8) / model_.width;
  if (in.ghosts && o_.ghost_fraction > 0) {
    // Ghost i at pixel p shows the source at c + (p - c) / m_i, spread over m_i^2 the area.
    const double cx = (model_.cx + 0.5) * scale8 - 0.5, cy = (model_.cy + 0.5) * scale8 - 0.5;
    for (int i = 0; i < 4; ++i) {
      const double m = o_.ghost_magnification[i], im = 1.0 / m;
      const cv::Matx23d M(im, 0, cx * (1 - im), 0, im, cy * (1 - im));
      cv::warpAffine(ws.small8, ws.ghost8, M, ws.small8.size(), cv::INTER_LINEAR | cv::WARP_INVERSE_MAP,
                     cv::BORDER_CONSTANT, cv::Scalar::all(0));
      const double sigma = std::max(0.5, o_.ghost_blur_px[i] * model_.width / 640.0 * scale8);
      cv::GaussianBlur(ws.ghost8, ws.ghost8, cv::Size(0, 0), sigma);
      cv::scaleAdd(ws.ghost8, o_.ghost_fraction / (m * m), ws.stray8, ws.stray8);
    }
  }
  if (in.sun_irradiance > 0 && o_.far_veil_fraction > 0) {
    // Normalised so that the far_veil_fraction share of the irradiance lands within far_veil_max_deg.
    const double t0 = o_.far_veil_theta0_deg * M_PI / 180.0, tmax = o_.far_veil_max_deg * M_PI / 180.0;
    const double norm = 1.0 / (M_PI * std::log(1.0 + tmax * tmax / (t0 * t0)));
    const double k = o_.sensitivity * e.exposure_s * in.sun_irradiance * o_.far_veil_fraction * norm;
    for (int y = 0; y < h8; ++y) {
      cv::Vec3f* row = ws.stray8.ptr<cv::Vec3f>(y);
      for (int x = 0; x < w8; ++x) {
        const double th = std::acos(std::clamp(rays8_[static_cast<size_t>(y) * w8 + x].dot(in.sun_dir_c), -1.0, 1.0));
        if (th >= tmax) continue;
        const float add = static_cast<float>(k / (th * th + t0 * t0));
        row[x] += cv::Vec3f(add, add, add);
      }
    }
  }
}

cv::Mat RgbSensor::capture(const cv::Mat& radiance, const Exposure& e, uint64_t noise_key, const OpticsInput& optics,
                           CaptureStats* stats) const {
  const int h = radiance.rows, w = radiance.cols;
  Workspace& ws = *ws_;
  // Optical stage: collected electrons (unbounded), with vignetting.
  ws.electrons.create(h, w, CV_32FC3);
  const float k = static_cast<float>(o_.sensitivity * e.exposure_s * optics.light_scale);
  cv::parallel_for_(cv::Range(0, h), [&](const cv::Range& rows) {
    for (int v = rows.start; v < rows.end; ++v) {
      const cv::Vec3f* in = radiance.ptr<cv::Vec3f>(v);
      const float* vig = vignette_.ptr<float>(v);
      cv::Vec3f* out = ws.electrons.ptr<cv::Vec3f>(v);
      for (int u = 0; u < w; ++u) out[u] = in[u] * (k * vig[u]);
    }
  });
  // Stray light at 1/8 resolution: the veiling-glare PSF, flare ghosts and the sun's far scatter.
  cv::resize(ws.electrons, ws.small8, cv::Size(std::max(1, w / 8), std::max(1, h / 8)), 0, 0, cv::INTER_AREA);
  cv::GaussianBlur(ws.small8, ws.stray8, cv::Size(0, 0), std::max(1.0, w / 128.0));
  ws.stray8 *= o_.veil_fraction;
  add_stray_light(e, optics);
  cv::resize(ws.stray8, ws.veil, ws.electrons.size(), 0, 0, cv::INTER_LINEAR);
  // The narrow halo (1/2 resolution) is the lens's near PSF, not stray light.
  cv::resize(ws.electrons, ws.small2, cv::Size(std::max(1, w / 2), std::max(1, h / 2)), 0, 0, cv::INTER_AREA);
  cv::GaussianBlur(ws.small2, ws.small2, cv::Size(0, 0), std::max(1.0, w / 320.0));
  cv::resize(ws.small2, ws.halo, ws.electrons.size(), 0, 0, cv::INTER_LINEAR);
  // Smear: each column collects the light of all its rows for one row-time per row while read out.
  ws.smear = cv::Mat::zeros(1, w, CV_32FC3);
  if (optics.smear && o_.smear_row_time_s > 0) {
    cv::reduce(ws.electrons, ws.smear, 0, cv::REDUCE_SUM, CV_32FC3);
    ws.smear *= o_.smear_row_time_s / std::max(1e-9, e.exposure_s);
  }
  const float keep = static_cast<float>(1.0 - o_.veil_fraction - o_.halo_fraction);
  const float hf = static_cast<float>(o_.halo_fraction);
  const float fw = static_cast<float>(o_.full_well_e);
  ws.excess.create(h, w, CV_32FC3);
  const cv::Vec3f* smear = ws.smear.ptr<cv::Vec3f>(0);
  cv::parallel_for_(cv::Range(0, h), [&](const cv::Range& rows) {
    for (int v = rows.start; v < rows.end; ++v) {
      cv::Vec3f* el = ws.electrons.ptr<cv::Vec3f>(v);
      cv::Vec3f* ve = ws.veil.ptr<cv::Vec3f>(v);
      const cv::Vec3f* ha = ws.halo.ptr<cv::Vec3f>(v);
      cv::Vec3f* ex = ws.excess.ptr<cv::Vec3f>(v);
      for (int u = 0; u < w; ++u) {
        ve[u] += smear[u];  // from here on `veil` holds all stray light (for the contrast figure)
        el[u] = el[u] * keep + ve[u] + ha[u] * hf;
        for (int c = 0; c < 3; ++c) ex[u][c] = std::max(0.f, el[u][c] - fw);
      }
    }
  });
  // Blooming: charge above full well spills into neighbouring pixels.
  cv::GaussianBlur(ws.excess, ws.spill, cv::Size(0, 0), std::max(0.8, w / 320.0));

  cv::Mat out(h, w, CV_8UC3);
  const CounterRng rng(noise_key, 0xC0105);
  const double dark = o_.dark_current_e_s * e.exposure_s;
  const double read = std::sqrt(o_.read_noise_e * o_.read_noise_e + dark), gain = e.gain, bloom = o_.bloom_fraction;
  cv::parallel_for_(cv::Range(0, h), [&](const cv::Range& rows) {
    for (int v = rows.start; v < rows.end; ++v) {
      const cv::Vec3f* in = ws.electrons.ptr<cv::Vec3f>(v);
      const cv::Vec3f* sp = ws.spill.ptr<cv::Vec3f>(v);
      cv::Vec3b* o = out.ptr<cv::Vec3b>(v);
      for (int u = 0; u < w; ++u)
        for (int c = 0; c < 3; ++c) {
          const double sig = std::min(in[u][c], fw) + bloom * sp[u][c];
          const uint64_t idx = (static_cast<uint64_t>(v) * w + u) * 3 + c;
          // Shot noise (Poisson, Gaussian approximation), then read and dark-current noise, before the gain.
          const double noisy = sig + std::sqrt(std::max(sig, 0.0)) * rng.fast_normal(2 * idx) +
                               read * rng.fast_normal(2 * idx + 1);
          const double y = lut_(noisy * gain / fw);
          o[u][2 - c] = static_cast<uint8_t>(std::min(255.0, std::max(0.0, y + 0.5)));  // RGB -> BGR
        }
    }
  });
  if (stats) {
    double share = 0;
    int n = 0;
    std::vector<float> snr;
    for (int v = 2; v < h; v += 4)
      for (int u = 2; u < w; u += 4) {
        const cv::Vec3f t = ws.electrons.at<cv::Vec3f>(v, u), s = ws.veil.at<cv::Vec3f>(v, u);
        const double g = std::min(t[1], fw);
        snr.push_back(static_cast<float>(g / std::sqrt(std::max(g, 0.0) + read * read)));
        if (t[0] >= fw || t[1] >= fw || t[2] >= fw) continue;
        share += (s[0] + s[1] + s[2]) / std::max(1e-6f, t[0] + t[1] + t[2]);
        ++n;
      }
    stats->contrast_loss = n > 0 ? share / n : 1.0;
    std::nth_element(snr.begin(), snr.begin() + snr.size() / 2, snr.end());
    stats->snr = snr.empty() ? 0.0 : snr[snr.size() / 2];
  }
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
