#pragma once
// The RGB camera (FLIR Blackfly S class, global-shutter CMOS): optics (vignetting, veiling glare,
// halo, the sun's wide-angle scatter, flare ghosts), sensor (full well, blooming, smear columns,
// shot, dark and read noise, analogue gain up to 48 dB), response curve and 8-bit clipping, plus an
// auto-exposure loop that reacts to the previous frame (so it lags behind sudden light changes).
// docs/sequences.md gives the source of each constant.
#include <memory>
#include <vector>
#include <opencv2/core.hpp>

#include "core/geometry/camera.hpp"

namespace vti::sequences {

struct RgbSensorOptions {
  double full_well_e = 10000;     ///< electrons at saturation (gain 1)
  double sensitivity = 1.0e7;     ///< electrons per (scene radiance unit * second)
  double read_noise_e = 2.3;      ///< temporal dark noise of Sony Pregius gen-2 pixels
  double dark_current_e_s = 3.0;  ///< dark current [e-/s] (black-level clamped: only its shot noise stays)
  double vignetting = 0.30;       ///< relative fall-off at normalised radius 1
  double veil_fraction = 0.012;   ///< share of light scattered into the wide veiling-glare PSF
  double halo_fraction = 0.03;    ///< share in the narrow halo around bright sources
  double bloom_fraction = 0.6;    ///< share of excess charge that spills into neighbours
  /// Wide-angle scatter of the sun (lens and window): this share of the sun's irradiance spreads
  /// as 1 / (theta^2 + theta0^2) per steradian out to far_veil_max_deg from the sun's direction.
  double far_veil_fraction = 0.02;
  double far_veil_theta0_deg = 2.0;
  double far_veil_max_deg = 60.0;
  /// Flare ghosts: images of the bright sources mirrored through the image centre, magnified by
  /// ghost_magnification[i] (negative: mirrored), defocused, each carrying ghost_fraction of the
  /// light (one double reflection between multi-coated surfaces, R ~ 0.5 % each).
  double ghost_fraction = 2.5e-5;
  double ghost_magnification[4] = {-0.35, -0.75, -1.3, 0.55};
  double ghost_blur_px[4] = {6.0, 14.0, 24.0, 10.0};  ///< at 640 px width
  /// Smear: charge a column collects while the frame is read out, per row-time [s]; independent
  /// of the exposure, so it shows when a very bright source forces a short exposure.
  double smear_row_time_s = 2e-9;
  double max_exposure_s = 0.030;
  double min_exposure_s = 20e-6;
  double max_gain = 251.0;        ///< 48 dB
  double ae_target = 105.0;       ///< mean 8-bit grey the auto-exposure aims at
  double ae_rate = 0.35;          ///< fraction of the log error corrected per frame
  double ae_max_step = 0.7;       ///< largest log change per frame
};

struct Exposure {
  double exposure_s = 1e-3;
  double gain = 1.0;
};

/// Per-frame light the radiance image does not carry, and switches.
struct OpticsInput {
  Vec3 sun_dir_c = Vec3::Zero();  ///< unit vector towards the sun in the camera frame
  double sun_irradiance = 0;      ///< at the lens, scene units (0: no sun, night or hidden)
  double light_scale = 1.0;       ///< flicker of artificial light averaged over the exposure
  bool ghosts = false, smear = false;
};

/// What the frame suffered, for the challenge figures.
struct CaptureStats {
  double contrast_loss = 0;  ///< mean share of stray light (veil, ghosts, smear) in unsaturated pixels
  double snr = 0;            ///< median per-pixel signal / temporal noise (green, before the gain)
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
  cv::Mat capture(const cv::Mat& radiance, const Exposure& exposure, uint64_t noise_key,
                  const OpticsInput& optics = {}, CaptureStats* stats = nullptr) const;
  /// Mean 8-bit grey the sensor would produce without noise (for exposure convergence).
  double predicted_mean(const cv::Mat& radiance, const Exposure& exposure) const;

 private:
  void add_stray_light(const Exposure& e, const OpticsInput& optics) const;  // into ws_->stray (1/8 scale)

  RgbSensorOptions o_;
  CameraModel model_;
  cv::Mat vignette_;  // CV_32F
  std::vector<Vec3> rays8_;  // unit rays of the 1/8-scale stray-light grid
  std::shared_ptr<ResponseLut> lut_ptr_ = std::make_shared<ResponseLut>();
  // Buffers reused across frames (large allocations cost page faults every frame). Not for
  // concurrent capture() calls on one sensor.
  struct Workspace {
    cv::Mat electrons, small8, veil, small2, halo, excess, spill, stray8, ghost8, smear;
  };
  std::shared_ptr<Workspace> ws_ = std::make_shared<Workspace>();
  const ResponseLut& lut_ = *lut_ptr_;
};

/// Auto-exposure: one step per frame towards the target, exposure first, then gain.
Exposure auto_exposure_step(const Exposure& current, double measured_mean, const RgbSensorOptions& o);

/// sRGB-like response on [0, 1].
double response_curve(double x);

}  // namespace vti::sequences
