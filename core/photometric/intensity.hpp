#pragma once
// Raw camera images -> float intensities on the 0..255-like scale every DSO threshold assumes.
// RGB: 8-bit grey as float. TIR: raw 14-bit counts mapped linearly, either by a stretch between
// robust percentiles of each frame, or by one fixed window per stream (set from its first frame,
// then kept: the counts of a surface keep their intensity from frame to frame, as brightness
// constancy wants; the affine brightness parameters absorb the drift). Values are not clipped.
#include <string>

#include <opencv2/core.hpp>

#include "core/geometry/calibration.hpp"

namespace vti::photometric {

/// A linear map of counts to intensity: I = (counts - lo) * scale.
struct IntensityWindow {
  double lo = 0, scale = 0;
  bool set() const { return scale > 0; }
};

struct IntensityOptions {
  /// "fixed": one window per TIR stream from its first frame; "per-frame": a stretch per frame.
  std::string tir_mapping = "fixed";
  double tir_low_percentile = 1.0;    ///< counts at this percentile map to 0
  double tir_high_percentile = 99.0;  ///< counts at this percentile map to 255
  double tir_min_span = 64.0;         ///< minimum count span, so a flat frame is not amplified into noise
  template <class V>
  void visit(V& v) {
    v.choice("tir_mapping", tir_mapping,
             "TIR counts to intensity: fixed (one window per stream, from its first frame) or per-frame (stretch each frame)",
             {"fixed", "per-frame"});
    v.field("tir_low_percentile", tir_low_percentile, "TIR count percentile mapped to intensity 0", 0.0, 50.0);
    v.field("tir_high_percentile", tir_high_percentile, "TIR count percentile mapped to intensity 255", 50.0, 100.0);
    v.field("tir_min_span", tir_min_span, "smallest count span the TIR stretch may use", 1.0, 16384.0);
  }
};

/// 8-bit 1/3-channel or 16-bit image -> CV_32FC1. `modality` chooses the mapping; a thermal
/// image uses `window` when it is set, else its own percentile stretch.
cv::Mat to_intensity(const cv::Mat& raw, Modality modality, int bit_depth, const IntensityOptions& options,
                     const IntensityWindow& window = {});
/// The percentile stretch of a thermal frame as a window (to fix it for a stream).
IntensityWindow thermal_window(const cv::Mat& raw, int bit_depth, const IntensityOptions& options);

/// Percentile (0..100) of a 16-bit single-channel image's values, by histogram.
double percentile_u16(const cv::Mat& img16, double pct, int bit_depth);

}  // namespace vti::photometric
