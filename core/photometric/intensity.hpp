#pragma once
// Raw camera images -> float intensities on the 0..255-like scale every DSO threshold assumes.
// RGB: 8-bit grey as float. TIR: raw 14-bit counts, stretched per frame between robust
// percentiles; the per-frame affine brightness parameters absorb what the stretch leaves.
#include <opencv2/core.hpp>

#include "core/geometry/calibration.hpp"

namespace vti::photometric {

struct IntensityOptions {
  double tir_low_percentile = 1.0;    ///< counts at this percentile map to 0
  double tir_high_percentile = 99.0;  ///< counts at this percentile map to 255
  double tir_min_span = 64.0;         ///< minimum count span, so a flat frame is not amplified into noise
  template <class V>
  void visit(V& v) {
    v.field("tir_low_percentile", tir_low_percentile, "TIR count percentile mapped to intensity 0", 0.0, 50.0);
    v.field("tir_high_percentile", tir_high_percentile, "TIR count percentile mapped to intensity 255", 50.0, 100.0);
    v.field("tir_min_span", tir_min_span, "smallest count span the TIR stretch may use", 1.0, 16384.0);
  }
};

/// 8-bit 1/3-channel or 16-bit image -> CV_32FC1. `modality` chooses the mapping.
cv::Mat to_intensity(const cv::Mat& raw, Modality modality, int bit_depth, const IntensityOptions& options);

/// Percentile (0..100) of a 16-bit single-channel image's values, by histogram.
double percentile_u16(const cv::Mat& img16, double pct, int bit_depth);

}  // namespace vti::photometric
