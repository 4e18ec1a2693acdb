#pragma once
// Robust sensor-noise estimate: sigma = median(|HH|) / 0.6745 over the finest Haar diagonal band
// (Donoho's MAD estimator). Scene edges barely touch the median, so it measures the noise floor.
#include <opencv2/core.hpp>

namespace vti::srw {

/// Noise standard deviation of a single-channel CV_32F image, in its own units.
double estimate_noise_sigma(const cv::Mat& image);

}  // namespace vti::srw
