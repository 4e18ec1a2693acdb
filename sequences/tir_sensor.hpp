#pragma once
// The thermal camera (FLIR A65 class): radiometric signal -> optics blur -> per-pixel gain and
// offset, column and row stripes, an offset that drifts with time since the last NUC ->
// temporal noise at the NETD -> 14-bit counts.
//
//   y_ij = S_ij + (g_ij + k_j - 1) (S_ij - S_ref) + O + o_ij + c_j + r_i + drift_ij(t - t_nuc) + n,
//   n ~ N(0, NETD * dS/dT)
//
// The gain errors act on the difference to the NUC shutter's signal S_ref (the flat field the
// camera calibrates on), so the pattern is weak on scenes near the camera's own temperature and
// strong on the cold sky: per-pixel gain g_ij and per-column readout gain k_j. That is what the
// real raw frames show: in the mean of the 50 video frames of ../shared/data/thermal_raw/fieldscale
// (temporal noise averaged out), the sky about 2060 counts below the shutter level carries about
// 12 counts of pixel-to-pixel pattern and 9 counts of column stripes (horizontal and vertical
// second differences), i.e. about 0.6 % pixel and 0.45 % column gain spread.
// A NUC (flat-field correction) re-estimates the offsets: the residual pattern is re-drawn and
// the drift restarts from zero.
#include <opencv2/core.hpp>

#include "sequences/render.hpp"

namespace vti::sequences {

struct TirSensorOptions {
  /// Optics blur at 640x512 (RGB is sharper): a 10-90 % edge width of 2.56 sigma = 2.8 px, as the
  /// roof/sky edge of the real raw frame shows (about 3 px).
  double blur_sigma_px = 1.1;
  /// Temporal noise [K] (A65 specification; the static car bonnet in the real video shows about
  /// 4.5 counts frame to frame, about 70 mK at its temperature).
  double netd_k = 0.050;
  double gain_sigma = 0.006;         ///< per-pixel gain non-uniformity (relative, on S - S_ref)
  double column_gain_sigma = 0.0045; ///< per-column readout gain non-uniformity (relative)
  /// Residual per-pixel offset after NUC [counts]: the same 50-frame mean shows about 4.4 counts
  /// (robust, per 16x16 block) where the scene is near the shutter level and gain errors vanish.
  double offset_sigma = 4.4;
  double column_sigma = 1.0;        ///< residual column stripes after NUC [counts]
  double row_sigma = 0.3;
  double drift_rate = 0.4;          ///< global offset drift [counts/s since NUC]
  double drift_column_rate = 0.06;  ///< growth of the column-stripe amplitude [counts/s]
  double drift_radial_rate = 0.3;   ///< housing-induced radial offset growth [counts/s at the corners]
  /// Thermal time constant of the microbolometer pixels (uncooled VOx: 8-12 ms): each frame is
  /// the exponentially weighted past, which smears and delays a moving scene.
  double time_constant_s = 0.010;
  /// The strong-FPN variant (sequences with the FPN factor).
  static TirSensorOptions strong_fpn();
};

class TirSensor {
 public:
  TirSensor(const CameraModel& model, const TirSensorOptions& options, double image_scale, uint64_t seed);
  /// Starts a new NUC epoch: re-draws the residual offsets.
  void nuc(int epoch);
  /// Signal (CV_32F, from the renderer) -> CV_16U counts in [0, 16383].
  cv::Mat capture(const cv::Mat& signal, double seconds_since_nuc, uint64_t noise_key) const;

 private:
  TirSensorOptions o_;
  Radiometry radiometry_;
  double blur_px_;
  uint64_t seed_;
  cv::Mat gain_, offset_, drift_pattern_, column_drift_;  // CV_32F maps (gain_ includes the column gain)
};

}  // namespace vti::sequences
