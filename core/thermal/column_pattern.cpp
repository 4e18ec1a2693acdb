#include "core/thermal/column_pattern.hpp"

#include <opencv2/imgproc.hpp>

#include <algorithm>
#include <vector>

#include "core/common/error.hpp"

namespace vti::thermal {

cv::Mat column_pattern(const cv::Mat& image, double sigma_px) {
  require(!image.empty() && image.channels() == 1, "column_pattern expects a non-empty single-channel image");
  require(sigma_px > 0, "column_pattern needs a positive scale", {"", 0, "sigma_px"});
  cv::Mat f, smooth;
  image.convertTo(f, CV_32F);
  cv::GaussianBlur(f, smooth, cv::Size(0, 0), sigma_px, 0.1, cv::BORDER_REPLICATE);
  const cv::Mat hp = f - smooth;
  // Column access through a transposed copy keeps the median's reads contiguous.
  const cv::Mat cols = hp.t();
  cv::Mat stripe(1, f.cols, CV_32F);
  std::vector<float> col(static_cast<size_t>(f.rows));
  for (int x = 0; x < f.cols; ++x) {
    const float* c = cols.ptr<float>(x);
    std::copy(c, c + f.rows, col.begin());
    std::nth_element(col.begin(), col.begin() + col.size() / 2, col.end());
    stripe.at<float>(0, x) = col[col.size() / 2];
  }
  return stripe;
}

cv::Mat remove_column_pattern(const cv::Mat& image, double sigma_px) {
  cv::Mat f;
  image.convertTo(f, CV_32F);
  const cv::Mat stripe = column_pattern(f, sigma_px);
  for (int y = 0; y < f.rows; ++y) f.row(y) -= stripe;
  return f;
}

}  // namespace vti::thermal
