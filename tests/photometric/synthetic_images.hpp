#pragma once
// Smooth synthetic textures for photometric tests (a sum of sinusoids: band-limited, so
// interpolated gradients approximate the true derivative and tracking has a wide basin).
#include <cmath>
#include <opencv2/core.hpp>

namespace vti::test {

inline double texture_value(double x, double y, int seed = 0) {
  const double s = 0.37 * seed;
  return 128.0 + 40.0 * std::sin(0.21 * x + 0.5 + s) * std::cos(0.17 * y - 0.3) +
         25.0 * std::sin(0.05 * x + 0.09 * y + 1.0 + s) + 20.0 * std::cos(0.33 * x - 0.27 * y + 2.0 * s) +
         12.0 * std::sin(0.6 * x + 0.45 * y);
}

inline cv::Mat render_texture(int w, int h, int seed = 0) {
  cv::Mat img(h, w, CV_32FC1);
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x) img.at<float>(y, x) = static_cast<float>(texture_value(x, y, seed));
  return img;
}

}  // namespace vti::test
