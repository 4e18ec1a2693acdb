// Column fixed-pattern removal: stripes go, scene structure (including vertical edges that span
// only part of the image) stays.
#include <gtest/gtest.h>

#include <opencv2/imgproc.hpp>

#include <cmath>
#include <random>

#include "core/thermal/column_pattern.hpp"

namespace vti::thermal {
namespace {

TEST(ColumnPattern, RemovesStripesAndKeepsPartialVerticalEdges) {
  const int w = 160, h = 128;
  std::mt19937 rng(3);
  std::normal_distribution<float> stripe_noise(0.f, 6.f);
  std::vector<float> stripe(w);
  for (auto& s : stripe) s = stripe_noise(rng);
  cv::Mat scene(h, w, CV_32F), image(h, w, CV_32F);
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x) {
      // Smooth shading plus a warm pole (x 70..79) over the lower third of the image only.
      float v = 2000.f + 3.f * x + 2.f * y;
      if (x >= 70 && x < 80 && y > 2 * h / 3) v += 150.f;
      scene.at<float>(y, x) = v;
      image.at<float>(y, x) = v + stripe[x];
    }
  const cv::Mat cleaned = remove_column_pattern(image, 8.0);
  ASSERT_EQ(cleaned.type(), CV_32F);
  // Residual stripe: per-column mean of (cleaned - scene) minus its overall mean.
  auto stripe_rms = [&](const cv::Mat& img) {
    cv::Mat d = img - scene, col_mean;
    cv::reduce(d, col_mean, 0, cv::REDUCE_AVG);
    const double m = cv::mean(col_mean)[0];
    double s = 0;
    for (int x = 0; x < w; ++x) s += (col_mean.at<float>(0, x) - m) * (col_mean.at<float>(0, x) - m);
    return std::sqrt(s / w);
  };
  const double before = stripe_rms(image), after = stripe_rms(cleaned);
  EXPECT_GT(before, 4.0);
  EXPECT_LT(after, 0.25 * before) << "before " << before << " after " << after;
  // The pole's edge survives: its step stays within a few counts of 150.
  const float step = cleaned.at<float>(h - 5, 72) - cleaned.at<float>(h - 5, 66);
  EXPECT_NEAR(step, 150.f + 3.f * 6, 15.f);
}

TEST(ColumnPattern, RejectsBadInput) {
  EXPECT_THROW(column_pattern(cv::Mat(), 8.0), std::exception);
  EXPECT_THROW(column_pattern(cv::Mat::zeros(8, 8, CV_32F), 0.0), std::exception);
}

}  // namespace
}  // namespace vti::thermal
