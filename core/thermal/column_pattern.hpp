#pragma once
// Column fixed-pattern noise ("stripes") of uncooled microbolometers: every column carries its
// own offset, drifting between NUCs. The pattern spans whole columns while scene edges do not,
// so each column's median (over rows) of the horizontal high-pass is the stripe estimate.
#include <opencv2/core.hpp>

namespace vti::thermal {

/// Per-column stripe estimate of a single-channel image: a 1 x cols CV_32F row. `sigma_px` is
/// the horizontal Gaussian scale separating stripes (narrower) from scene shading (wider).
cv::Mat column_pattern(const cv::Mat& image, double sigma_px);

/// The image as CV_32F with its column pattern subtracted.
cv::Mat remove_column_pattern(const cv::Mat& image, double sigma_px);

}  // namespace vti::thermal
