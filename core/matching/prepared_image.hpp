#pragma once
// One rectified 8-bit image prepared for the search, and the candidates picked in it.
#include <algorithm>
#include <cmath>
#include <memory>
#include <opencv2/core.hpp>
#include <vector>

#include "core/matching/cpu_matcher_options.hpp"
#include "core/matching/dense_descriptor.hpp"

namespace vti::matching {

/// Which image a search picks its candidates in. The TIR side runs the same search on the
/// mirrored pair with the roles swapped; the sensor floors follow the modality, not the side.
enum class SearchSide { kRgb, kTir };

/// Robust pixel-noise standard deviation of an 8-bit image (grey levels), from the image itself:
/// Immerkaer's Laplacian-difference mask (blind to linear intensity ramps) with a median of its
/// absolute response instead of the mean, so edges do not count as noise. `valid` (optional,
/// CV_8U) restricts it to image content.
double estimate_noise_sigma(const cv::Mat& img, const cv::Mat& valid = cv::Mat());

/// What the search needs of one rectified image that does not depend on the other image. The
/// TIR-side search takes mirrored() views instead of preparing mirrored images anew.
struct PreparedImage {
  cv::Mat image;                 ///< CV_8UC1
  cv::Mat valid;                 ///< CV_8U where the image has content (empty: everywhere)
  cv::Mat inner;                 ///< CV_8U: the whole descriptor window (and gradient support) lies on content
  cv::Mat gx, gy;                ///< CV_32F Sobel/8 of the sigma-1 image (candidate ranking, centre check)
  double noise_sigma = NAN;      ///< estimate_noise_sigma over the content
  std::shared_ptr<const DenseDescriptor> descriptor;
  /// The coarse check's descriptors of the image's pyramid levels 1..coarse_levels (pyrDown of
  /// the level above; empty when the check is off).
  std::vector<std::shared_ptr<const DenseDescriptor>> coarse;
  /// Integral image (CV_32S) of the pixels at or above clipped_level (the clipped-window
  /// check; empty when it is off).
  cv::Mat clipped_integral;
  double clipped_level = NAN;
  double ngf_eps = 0, ngf2_coarse_weight = 0;  ///< what the descriptor was built with (checked against the options)

  /// The same image mirrored (x -> cols - 1 - x): every field flipped, g_x negated.
  PreparedImage mirrored() const;
  /// A descriptor at the sub-pixel column x of row y (interpolated between floor(x) and the next
  /// column) has both columns' full windows on image content.
  bool subpixel_window_on_content(double x, int y) const {
    const int x0 = static_cast<int>(std::floor(x));
    return descriptor->valid(x0, y) && descriptor->valid(x0 + 1, y) && inner.at<uint8_t>(y, x0) && inner.at<uint8_t>(y, x0 + 1);
  }
};
/// `valid` (CV_8U, optional): where the image has content.
PreparedImage prepare_image(const cv::Mat& image, const cv::Mat& valid, const CpuMatcherOptions& options);

/// A candidate's rank: only the gradient across the epipolar line (x) constrains a row search;
/// an edge parallel to the row slides along it (aperture problem), so |g_x| counts, with a
/// penalty when the edge runs near-horizontally.
inline float ranked_gradient(float gx, float gy) {
  return std::abs(gx) * std::min(1.f, 2.f * std::abs(gx) / (std::abs(gy) + 1e-3f));
}

/// The candidates of `left` (the RGB image, or the mirrored TIR image for SearchSide::kTir): in
/// each grid cell the pixel with the strongest gradient across the row, above the side's floor,
/// in row order.
std::vector<cv::Point> select_candidates(const PreparedImage& left, const CpuMatcherOptions& options,
                                         SearchSide side = SearchSide::kRgb);

/// Integral image (CV_32S) of a 0/255 mask: counts of set pixels in any box.
cv::Mat integral_of_mask(const cv::Mat& mask);

}  // namespace vti::matching
