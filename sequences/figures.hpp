#pragma once
// Image statistics that show a challenge factor is present, and the thermal comparison with
// the real raw frames in ../shared/data/thermal_raw.
#include <nlohmann/json.hpp>
#include <opencv2/core.hpp>

namespace vti::sequences {

/// Fraction of pixels at or above 250 in any channel (8-bit image).
double saturated_fraction(const cv::Mat& bgr8);
/// Mean grey level (8-bit image).
double mean_intensity(const cv::Mat& bgr8);
/// Fraction of pixels whose central-difference gradient magnitude on the grey image exceeds
/// `threshold` (8-bit levels), after a 5x5 Gaussian (sigma 1.2) that keeps sensor noise from counting.
double gradient_density(const cv::Mat& bgr8, double threshold = 8.0);

/// Column-stripe amplitude [counts]: per column, the median over locally flat rows of the
/// horizontal second difference; the spread of those medians converted to the standard deviation
/// of iid column offsets (divide by sqrt(1.5)). Flat rows and the median keep scene edges out.
double column_stripe_amplitude(const cv::Mat& counts16);

struct ThermalStats {
  double min = 0, max = 0, p1 = 0, p50 = 0, p99 = 0;
  double grad_p50 = 0, grad_p90 = 0, grad_p99 = 0;  ///< central-difference magnitude [counts]
  double stripe_amplitude = 0;
  nlohmann::json to_json() const;
};
ThermalStats thermal_stats(const cv::Mat& counts16);

}  // namespace vti::sequences
