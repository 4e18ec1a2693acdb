#include "core/srw/noise.hpp"

#include <algorithm>
#include <cmath>
#include <vector>

#include "core/common/error.hpp"

namespace vti::srw {

double estimate_noise_sigma(const cv::Mat& image) {
  require(image.type() == CV_32F && image.rows >= 2 && image.cols >= 2, "estimate_noise_sigma expects CV_32F");
  std::vector<float> hh;
  hh.reserve(static_cast<size_t>(image.rows / 2) * (image.cols / 2));
  for (int y = 0; y + 1 < image.rows; y += 2) {
    const float* r0 = image.ptr<float>(y);
    const float* r1 = image.ptr<float>(y + 1);
    for (int x = 0; x + 1 < image.cols; x += 2)
      hh.push_back(std::abs(0.5f * (r0[x] - r0[x + 1] - r1[x] + r1[x + 1])));
  }
  auto mid = hh.begin() + hh.size() / 2;
  std::nth_element(hh.begin(), mid, hh.end());
  return *mid / 0.6745;
}

}  // namespace vti::srw
