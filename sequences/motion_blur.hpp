#pragma once
// Exposure integration along the true trajectory. A frame is the time integral of what the pixel
// sees over a kernel: a box over the exposure (RGB, stamp at mid-exposure, as camera drivers
// report it) or the causal exponential of a microbolometer's thermal time constant (TIR). Each
// pixel's surface point (its depth at the stamp) is re-projected with the sub-frame camera poses;
// the pixel then averages the stamp's radiance along that path. The tap count follows the path
// length, so blur costs nothing where the image does not move. Not modelled: disocclusion at depth
// edges (the path reads the stamp's image) and rolling shutter (the Blackfly class is global).
#include <opencv2/core.hpp>
#include <vector>

#include "core/geometry/calibration.hpp"

namespace vti::sequences {

/// Weights over time relative to the stamp [s]: support [t_begin, t_end].
struct TimeKernel {
  enum class Kind { kBox, kExponential };
  Kind kind = Kind::kBox;
  double t_begin = 0, t_end = 0;
  double tau = 0;  ///< exponential: weight exp((t - t_end) / tau) on [t_end - 4 tau, t_end]
  static TimeKernel box(double exposure_s);           ///< centred on the stamp
  static TimeKernel exponential(double tau_s);        ///< ends at the stamp
  double weight(double t) const;
  /// The weighted mean time of the kernel relative to the stamp: when the image content is, to
  /// first order (0 for a box centred on the stamp; -0.925 tau for the truncated exponential).
  double centroid() const;
  bool empty() const { return t_end - t_begin <= 0; }
};

struct BlurStats {
  double median_path_px = 0;  ///< median over pixels of the path length over the kernel support
  double mean_path_px = 0;
};

class MotionBlur {
 public:
  static constexpr int kKnots = 5;  ///< sub-frame poses along the support (the path is piecewise linear)
  explicit MotionBlur(const CameraCalibration& cam);

  /// radiance (CV_32FC3 or CV_32FC1) and depth (CV_32F Z-depth, 0 = sky) at the stamp;
  /// T_c_ck[i]: camera at knot i (times spread evenly over the kernel support) -> camera at the
  /// stamp. Writes the integrated radiance to *out (not in place).
  void apply(const cv::Mat& radiance, const cv::Mat& depth, const std::vector<SE3>& T_c_ck, const TimeKernel& kernel,
             cv::Mat* out, BlurStats* stats) const;

  /// The knot times of a kernel (kKnots of them, evenly spaced over the support).
  static std::vector<double> knot_times(const TimeKernel& kernel);

 private:
  CameraModel model_;
  std::vector<float> rx_, ry_;  // normalised ray (z = 1) per pixel centre
};

}  // namespace vti::sequences
