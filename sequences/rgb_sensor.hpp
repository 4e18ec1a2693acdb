#pragma once
// The RGB camera: optics (vignetting, veiling glare, halo), sensor (full well, blooming, shot and
// read noise, analogue gain), response curve and 8-bit clipping, plus an auto-exposure loop that
// reacts to the previous frame (so it lags behind sudden light changes).
#include <memory>
#include <opencv2/core.hpp>

#include "core/geometry/camera.hpp"

namespace vti::sequences {

struct RgbSensorOptions {
  double full_well_e = 10000;     ///< electrons at saturation (gain 1)
  double sensitivity = 1.0e7;     ///< electrons per (scene radiance unit * second)
  double read_noise_e = 6.0;
  double vignetting = 0.30;       ///< relative fall-off at normalised radius 1
  double veil_fraction = 0.012;   ///< share of light scattered into the wide veiling-glare PSF
  double halo_fraction = 0.03;    ///< share in the narrow halo around bright sources
  double bloom_fraction = 0.6;    ///< share of excess charge that spills into neighbours
  double max_exposure_s = 0.020;
  double min_exposure_s = 20e-6;
  double max_gain = 16.0;         ///< 24 dB
  double ae_target = 105.0;       ///< mean 8-bit grey the auto-exposure aims at
  double ae_rate = 0.35;          ///< fraction of the log error corrected per frame
  double ae_max_step = 0.7;       ///< largest log change per frame
};

struct Exposure {
  double exposure_s = 1e-3;
  double gain = 1.0;
};

/// 255 * response_curve(x), tabulated (the curve's pow is too slow per pixel). Below 1/4096 the
/// table interpolates linearly, which matches the curve's linear toe.
class ResponseLut {
 public:
  ResponseLut();
  /// Inline: it runs three times per pixel.
  double operator()(double x) const {
    if (x <= 0) return 0.0;
    if (x >= 1) return 255.0;
    const double f = x * (kSize - 1);
    const int i = static_cast<int>(f);
    return table_[i] + (f - i) * (table_[i + 1] - table_[i]);
  }

 private:
  static constexpr int kSize = 16385;
  double table_[kSize];
};

class RgbSensor {
 public:
  RgbSensor(const CameraModel& model, const RgbSensorOptions& options);
  /// Linear radiance (CV_32FC3, RGB) -> 8-bit BGR image. `noise_key` selects the noise draw.
  cv::Mat capture(const cv::Mat& radiance, const Exposure& exposure, uint64_t noise_key) const;
  /// Mean 8-bit grey the sensor would produce without noise (for exposure convergence).
  double predicted_mean(const cv::Mat& radiance, const Exposure& exposure) const;

 private:
  RgbSensorOptions o_;
  cv::Mat vignette_;  // CV_32F
  std::shared_ptr<ResponseLut> lut_ptr_ = std::make_shared<ResponseLut>();
  // Buffers reused across frames (large allocations cost page faults every frame). Not for
  // concurrent capture() calls on one sensor.
  struct Workspace {
    cv::Mat electrons, small8, veil, small2, halo, excess, spill;
  };
  std::shared_ptr<Workspace> ws_ = std::make_shared<Workspace>();
  const ResponseLut& lut_ = *lut_ptr_;
};

/// Auto-exposure: one step per frame towards the target, exposure first, then gain.
Exposure auto_exposure_step(const Exposure& current, double measured_mean, const RgbSensorOptions& o);

/// sRGB-like response on [0, 1].
double response_curve(double x);

}  // namespace vti::sequences
