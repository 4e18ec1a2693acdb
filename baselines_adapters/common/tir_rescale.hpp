#pragma once
// 14-bit TIR counts -> 8-bit, with one fixed window per sequence (see TirRescaleOptions).
#include <opencv2/core.hpp>
#include <string>
#include <vector>

#include "baselines_adapters/baseline.hpp"

namespace vti::baselines {

struct TirWindow {
  double lo = 0.0, hi = 16383.0;  ///< raw counts mapped to 0 and 255
  int frames_sampled = 0;
};

/// Percentile window over `sample_frames` evenly spaced frames of each camera in `labels`
/// (all of them together, so a stereo pair keeps one mapping). Errors if no frame is readable.
TirWindow compute_tir_window(const io::Dataset& ds, const std::vector<std::string>& labels,
                             const TirRescaleOptions& options);

/// out = clamp(round(255 (v - lo) / (hi - lo)), 0, 255) as CV_8UC1. Accepts 8- or 16-bit grey.
cv::Mat rescale_tir(const cv::Mat& raw, const TirWindow& window);

}  // namespace vti::baselines
