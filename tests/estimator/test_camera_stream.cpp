// Camera streams: roles from the configuration's camera list, the errors for what the estimator
// cannot run (each naming sensors.cameras), and the repetition check of a stream's raw images.
#include <gtest/gtest.h>

#include "core/estimator/camera_stream.hpp"
#include "tests/estimator/stage_fixtures.hpp"

namespace vti::estimator {
namespace {

Rig rig_of(std::vector<std::string> cams) {
  SensorOptions s;
  s.cameras = std::move(cams);
  return make_rig(test::test_calibration(), s, {});
}

std::string error_of(std::vector<std::string> cams) {
  try {
    rig_of(std::move(cams));
  } catch (const Error& e) {
    EXPECT_EQ(e.context().field, "sensors.cameras") << e.what();
    return e.what();
  }
  return {};
}

TEST(CameraStream, RolesFollowTheCameraListAndModality) {
  const Rig mono = rig_of({"cam2"});
  ASSERT_EQ(mono.cams.size(), 1u);
  EXPECT_EQ(mono.cams[0].role, CameraRole::kHost);
  EXPECT_EQ(mono.cams[0].modality, Modality::kThermal);
  EXPECT_EQ(mono.cams[0].bit_depth, 14);
  EXPECT_FALSE(mono.stereo());
  const Rig tir = rig_of({"cam3", "cam2"});  // any order, any label
  EXPECT_EQ(tir.cams[0].label, "cam3");
  EXPECT_EQ(tir.cams[1].role, CameraRole::kStereoPartner);
  EXPECT_TRUE(tir.stereo());
  EXPECT_NEAR(tir.T_c1_c0().translation().norm(), 0.3, 1e-12);
  const Rig cross = rig_of({"cam0", "cam3"});
  EXPECT_EQ(cross.cams[1].role, CameraRole::kCrossModalPartner);
  EXPECT_TRUE(cross.cross());
  EXPECT_FALSE(cross.stereo());
  EXPECT_TRUE(cross.traced()) << "no same-modality partner: new points are traced";
}

TEST(CameraStream, ConfigurationsTheEstimatorCannotRunAreErrors) {
  EXPECT_NE(error_of({}).find("1 to 4"), std::string::npos);
  EXPECT_NE(error_of({"cam0", "cam7"}).find("no camera 'cam7'"), std::string::npos);
  EXPECT_NE(error_of({"cam0", "cam0"}).find("listed twice"), std::string::npos);
  EXPECT_NE(error_of({"cam3", "cam0"}).find("RGB camera first"), std::string::npos);
  EXPECT_NE(error_of({"cam0", "cam1", "cam2"}).find("3 cameras"), std::string::npos);
}

TEST(CameraStream, RepeatDetectorFlagsOnlyRepeatedImages) {
  RepeatDetector d(0.01);
  cv::Mat a(8, 8, CV_16UC1, cv::Scalar(1000)), b = a.clone();
  b.at<uint16_t>(3, 3) = 1100;  // mean |diff| 100 / 64 counts: a new image
  EXPECT_FALSE(d.repeats(a));
  EXPECT_TRUE(d.repeats(a.clone()));
  EXPECT_FALSE(d.repeats(b));
  EXPECT_TRUE(d.repeats(b));
  EXPECT_FALSE(d.repeats(cv::Mat(4, 4, CV_16UC1, cv::Scalar(1000)))) << "a size change is a new image";
}

TEST(CameraStream, TrackingPyramidUndistortsTheStreamsIntensity) {
  const Rig rig = rig_of({"cam0"});
  const cv::Mat raw(256, 320, CV_8UC1, cv::Scalar(90));
  const auto pyr = rig.cams[0].pyramid(raw);
  ASSERT_GT(pyr.levels(), 1);
  EXPECT_EQ(pyr.image(0).cols, 320);
  EXPECT_NEAR(pyr.image(0).at<float>(128, 160), 90.0, 1e-3);
}

TEST(CameraStream, FixedWindowOnlyForThermalStreamsThatAskForIt) {
  const Rig rgb = rig_of({"cam0"});
  Rig tir = rig_of({"cam2"});
  cv::Mat counts(64, 80, CV_16UC1);
  cv::randu(counts, 7000, 9000);
  EXPECT_FALSE(rgb.cams[0].fixed_window(cv::Mat(64, 80, CV_8UC1, cv::Scalar(5))).set());
  ASSERT_TRUE(tir.cams[0].fixed_window(counts).set());
  // The pyramid through the window maps counts linearly: lo -> 0.
  const auto w = tir.cams[0].fixed_window(counts);
  cv::Mat flat(64, 80, CV_16UC1, cv::Scalar(w.lo));
  EXPECT_NEAR(tir.cams[0].pyramid(flat, w).image(0).at<float>(10, 10), 0.0, 1e-3);
  tir.cams[0].intensity.tir_mapping = "per-frame";
  EXPECT_FALSE(tir.cams[0].fixed_window(counts).set());
}

TEST(CameraStream, MatchingImageIsFieldscaledForTirAndGreyForRgb) {
  const Rig rig = rig_of({"cam0"});
  const Rig tir = rig_of({"cam2"});
  thermal::Fieldscale fs_rgb, fs_tir;
  cv::Mat bgr(64, 80, CV_8UC3, cv::Scalar(10, 20, 30));
  const cv::Mat grey = rig.cams[0].matching_image(bgr, fs_rgb);
  ASSERT_EQ(grey.type(), CV_8UC1);
  EXPECT_NEAR(grey.at<uint8_t>(5, 5), 0.114 * 10 + 0.587 * 20 + 0.299 * 30, 1.0);
  // A 14-bit ramp spans the 8-bit range after Fieldscale, whatever its absolute counts.
  cv::Mat counts(64, 80, CV_16UC1);
  for (int y = 0; y < counts.rows; ++y)
    for (int x = 0; x < counts.cols; ++x) counts.at<uint16_t>(y, x) = static_cast<uint16_t>(8000 + 10 * x);
  const cv::Mat tir8 = tir.cams[0].matching_image(counts, fs_tir);
  ASSERT_EQ(tir8.type(), CV_8UC1);
  double lo = 0, hi = 0;
  cv::minMaxLoc(tir8, &lo, &hi);
  EXPECT_LT(lo, 40);
  EXPECT_GT(hi, 215);
}

}  // namespace
}  // namespace vti::estimator
