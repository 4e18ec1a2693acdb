// Rectification with a real calibration and real images: EuRoC V1_01 cam0/cam1 from the Kalibr
// file. After rectification, textured patches of the left image are found by NCC on the same
// row of the right image (a row search of +-4 px picks offset 0 or +-1).
#include <gtest/gtest.h>

#include <algorithm>
#include <opencv2/imgproc.hpp>

#include "core/geometry/rectify.hpp"
#include "core/io/asl.hpp"
#include "core/io/image_io.hpp"
#include "core/io/kalibr.hpp"
#include "tests/support/test_support.hpp"

namespace vti::io {
namespace {

TEST(EurocRectify, RealPairIsRowAligned) {
  VTI_REQUIRE_SHARED_DATA(cams, "euroc/V1_01_gt_kalibr/kalibr_imucam_chain_euroc.yaml");
  VTI_REQUIRE_SHARED_DATA(imu, "euroc/V1_01_gt_kalibr/kalibr_imu_chain_euroc.yaml");
  VTI_REQUIRE_SHARED_DATA(left_png, "euroc/V1_01_micro/mav0/cam0/data/1403715273262142976.png");
  VTI_REQUIRE_SHARED_DATA(right_png, "euroc/V1_01_micro/mav0/cam1/data/1403715273262142976.png");
  const Calibration calib = read_kalibr(cams, imu);
  const auto& c0 = calib.camera("cam0");
  const auto& c1 = calib.camera("cam1");
  const StereoRectification rect = StereoRectification::compute(c0.model, c0.T_b_c, c1.model, c1.T_b_c);
  EXPECT_NEAR(rect.baseline(), 0.1101, 0.0005);  // EuRoC's stereo baseline
  const cv::Mat L = rect.rectify_image(StereoSide::kLeft, read_grey_float(left_png, {752, 480, CV_8U, 1}));
  const cv::Mat R = rect.rectify_image(StereoSide::kRight, read_grey_float(right_png, {752, 480, CV_8U, 1}));

  const int half = 7, max_disp = 90, max_dy = 4;
  int confident = 0, aligned = 0;
  for (int v = 40; v < L.rows - 40; v += 24)
    for (int u = max_disp + 20; u < L.cols - 20; u += 24) {
      const cv::Rect box(u - half, v - half, 2 * half + 1, 2 * half + 1);
      const cv::Mat patch = L(box);
      cv::Scalar mean, stddev;
      cv::meanStdDev(patch, mean, stddev);
      if (stddev[0] < 12) continue;  // texture-less: NCC would be arbitrary
      const cv::Rect search(u - half - max_disp, v - half - max_dy, 2 * half + 1 + max_disp, 2 * half + 1 + 2 * max_dy);
      cv::Mat score;
      cv::matchTemplate(R(search), patch, score, cv::TM_CCOEFF_NORMED);
      double best;
      cv::Point at;
      cv::minMaxLoc(score, nullptr, &best, nullptr, &at);
      if (best < 0.9) continue;
      ++confident;
      if (std::abs(at.y - max_dy) <= 1) ++aligned;
    }
  ASSERT_GT(confident, 30);
  EXPECT_GT(static_cast<double>(aligned) / confident, 0.9) << aligned << " of " << confident;
}

}  // namespace
}  // namespace vti::io
