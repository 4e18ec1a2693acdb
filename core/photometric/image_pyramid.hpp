#pragma once
// Image pyramids per FACTS.md A: halve by 2x2 box average while both sides are even, the level
// has more than `min_pixels` pixels and there are fewer than `max_levels` levels.
#include <opencv2/core.hpp>
#include <vector>

#include "core/photometric/gradient_image.hpp"

namespace vti::photometric {

/// Number of levels the rule above gives for a w x h image.
int pyramid_levels(int w, int h, int max_levels = 6, int min_pixels = 5000);

/// Level from a single-channel float image, gradients by central differences (one-sided at the
/// border).
GradientImage make_gradient_image(const cv::Mat& grey_f32);

class ImagePyramid {
 public:
  ImagePyramid() = default;
  /// `grey_f32`: CV_32FC1 intensities on a 0..255-like scale.
  static ImagePyramid build(const cv::Mat& grey_f32, int max_levels = 6, int min_pixels = 5000);

  int levels() const { return static_cast<int>(levels_.size()); }
  const GradientImage& level(int l) const { return levels_[l]; }
  const cv::Mat& image(int l) const { return images_[l]; }
  bool empty() const { return levels_.empty(); }

 private:
  std::vector<GradientImage> levels_;
  std::vector<cv::Mat> images_;
};

}  // namespace vti::photometric
