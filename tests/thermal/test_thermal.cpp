// Fieldscale and the NUC/freeze detector on real raw thermal frames.
#include <gtest/gtest.h>

#include <opencv2/imgproc.hpp>

#include <cstdio>
#include <string>
#include <vector>

#include "core/config/config.hpp"
#include "core/io/image_io.hpp"
#include "core/thermal/fieldscale.hpp"
#include "core/thermal/freeze_detector.hpp"
#include "tests/support/test_support.hpp"

namespace vti::thermal {
namespace {

std::string frame_name(int i) {
  char b[32];
  std::snprintf(b, sizeof b, "/%04d.tiff", i);
  return b;
}

double mean_sobel(const cv::Mat& img8) {
  cv::Mat f, gx, gy, mag;
  img8.convertTo(f, CV_32F);
  cv::Sobel(f, gx, CV_32F, 1, 0);
  cv::Sobel(f, gy, CV_32F, 0, 1);
  cv::magnitude(gx, gy, mag);
  return cv::mean(mag)[0];
}

TEST(Fieldscale, OutputIsFullRange8BitAndDeterministic) {
  VTI_REQUIRE_SHARED_DATA(path, "thermal_raw/fieldscale/thermal_14bit.png");
  const cv::Mat raw = io::read_image(path);
  Fieldscale a, b;
  const cv::Mat out = a.process(raw);
  ASSERT_EQ(out.type(), CV_8U);
  ASSERT_EQ(out.size(), raw.size());
  double lo, hi;
  cv::minMaxLoc(out, &lo, &hi);
  EXPECT_LE(lo, 10);
  EXPECT_GE(hi, 245);
  cv::Scalar mean, sd;
  cv::meanStdDev(out, mean, sd);
  EXPECT_GT(sd[0], 40.0);
  EXPECT_EQ(cv::norm(out, b.process(raw), cv::NORM_INF), 0.0);  // fresh instance
  EXPECT_EQ(cv::norm(out, a.process(raw), cv::NORM_INF), 0.0);  // single-image mode keeps no state
  // The fields bracket the data: min field below max field everywhere.
  cv::Mat diff = a.fields().max_grid - a.fields().min_grid;
  double dmin;
  cv::minMaxLoc(diff, &dmin, nullptr);
  EXPECT_GT(dmin, 0.0);
}

TEST(Fieldscale, SuppressionAndMessagePassingFollowTheirDefinitions) {
  cv::Mat g(8, 8, CV_64F, cv::Scalar(1000.0));
  g.at<double>(3, 4) = 3000.0;  // a hot spot, 2000 counts above its neighbours
  cv::Mat s = g.clone();
  suppress_local_extrema(s, 2, 100.0, true);
  EXPECT_DOUBLE_EQ(s.at<double>(3, 4), 1100.0);  // pulled to neighbour mean + T
  EXPECT_DOUBLE_EQ(s.at<double>(0, 0), 1000.0);
  cv::Mat cold = g.clone();
  suppress_local_extrema(cold, 2, 100.0, false);  // a maximum is not a minimum
  EXPECT_DOUBLE_EQ(cold.at<double>(3, 4), 3000.0);
  // Message passing: the max field never decreases, spreads the spot, and stays bounded.
  cv::Mat up = g.clone();
  message_passing(up, 7, true);
  EXPECT_DOUBLE_EQ(up.at<double>(3, 4), 3000.0);
  EXPECT_GT(up.at<double>(3, 5), 1000.0);
  EXPECT_GT(up.at<double>(0, 0), 1000.0);  // 7 iterations reach across the 8x8 grid
  double hi;
  cv::minMaxLoc(up, nullptr, &hi);
  EXPECT_LE(hi, 3000.0);
  cv::Mat down = g.clone();
  message_passing(down, 7, false);
  EXPECT_DOUBLE_EQ(down.at<double>(0, 0), 1000.0);
  EXPECT_LE(cv::norm(down, g, cv::NORM_INF), 2000.0);
  EXPECT_LE(down.at<double>(3, 4), 3000.0);
  EXPECT_LT(down.at<double>(3, 4), 1500.0);  // the min field takes the neighbours' mean
}

TEST(Fieldscale, VideoModeSmoothsTheFieldsOverTime) {
  VTI_REQUIRE_SHARED_DATA(dir, "thermal_raw/fieldscale/video");
  FieldscaleOptions vopt;
  vopt.video = true;
  Fieldscale video(vopt), single;
  double jump_video = 0, jump_single = 0, flicker_video = 0, flicker_single = 0;
  cv::Mat prev_v, prev_s, prev_vmax, prev_smax;
  for (int i = 0; i < 12; ++i) {
    const cv::Mat raw = io::read_image(dir + frame_name(i));
    const cv::Mat ov = video.process(raw), os = single.process(raw);
    if (i > 0) {
      jump_video += cv::norm(video.fields().max_grid, prev_vmax, cv::NORM_L1);
      jump_single += cv::norm(single.fields().max_grid, prev_smax, cv::NORM_L1);
      flicker_video += cv::norm(ov, prev_v, cv::NORM_L1);
      flicker_single += cv::norm(os, prev_s, cv::NORM_L1);
    }
    prev_v = ov;
    prev_s = os;
    prev_vmax = video.fields().max_grid.clone();
    prev_smax = single.fields().max_grid.clone();
  }
  EXPECT_LT(jump_video, 0.5 * jump_single);
  EXPECT_LT(flicker_video, flicker_single);
  // One step of the filter is exactly 0.1 new + 0.9 previous: feed a brighter copy.
  const cv::Mat raw = io::read_image(dir + frame_name(12));
  Fieldscale fresh;
  fresh.process(raw + 500);
  const cv::Mat expected_max = 0.1 * fresh.fields().max_grid + 0.9 * video.fields().max_grid;
  video.process(raw + 500);
  EXPECT_LT(cv::norm(video.fields().max_grid, expected_max, cv::NORM_INF), 1e-6);
  video.reset();
  video.process(raw);
  Fieldscale again;
  again.process(raw);
  EXPECT_EQ(cv::norm(video.fields().max_grid, again.fields().max_grid, cv::NORM_INF), 0.0);
}

TEST(Fieldscale, LowContrastFrameIsStretchedWithoutBlowingUp) {
  VTI_REQUIRE_SHARED_DATA(path, "thermal_raw/flir_duo_pro_r/example_radiometric.tiff");
  const cv::Mat raw = io::read_image(path);
  ASSERT_EQ(raw.type(), CV_16U);
  double rlo, rhi;
  cv::minMaxLoc(raw, &rlo, &rhi);
  ASSERT_LT(rhi - rlo, 400.0);  // the property this test is about: ~334 counts in the frame
  const cv::Mat out = Fieldscale().process(raw);
  double lo, hi;
  cv::minMaxLoc(out, &lo, &hi);
  EXPECT_LE(lo, 10);
  EXPECT_GE(hi, 245);
  // A global 14-bit -> 8-bit mapping (counts / 64) leaves ~5 grey levels: almost no structure.
  cv::Mat global8;
  raw.convertTo(global8, CV_8U, 255.0 / 16383.0);
  double glo, ghi;
  cv::minMaxLoc(global8, &glo, &ghi);
  EXPECT_LE(ghi - glo, 6);
  // Fieldscale gives the matcher local contrast; and more than a global min-max stretch does.
  cv::Mat minmax8;
  raw.convertTo(minmax8, CV_8U, 255.0 / (rhi - rlo), -rlo * 255.0 / (rhi - rlo));
  EXPECT_GT(mean_sobel(out), mean_sobel(minmax8));
  EXPECT_GT(mean_sobel(out), 20.0 * mean_sobel(global8) + 1.0);
}

TEST(Fieldscale, OptionsRoundTrip) {
  FieldscaleOptions o;
  o.max_diff = 400;
  o.video = true;
  FieldscaleOptions back;
  config::apply_json(back, config::to_json(o), "mem");
  EXPECT_EQ(back.max_diff, 400);
  EXPECT_TRUE(back.video);
  EXPECT_THROW(config::apply_json(back, config::json{{"grid", 0}}, "mem"), Error);
}

TEST(FreezeDetector, FlagsRepeatedNearIdenticalAndGappedFrames) {
  VTI_REQUIRE_SHARED_DATA(dir, "thermal_raw/fieldscale/video");
  FreezeDetector det;
  const int64_t dt = 40'000'000;
  std::vector<cv::Mat> frames;
  for (int i = 0; i < 6; ++i) frames.push_back(io::read_image(dir + frame_name(i)));
  int64_t t = 1'000'000'000;
  EXPECT_FALSE(det.update(t, frames[0]).frozen);
  for (int i = 1; i < 6; ++i) {
    t += dt;
    const FreezeStatus s = det.update(t, frames[i]);
    EXPECT_FALSE(s.frozen) << i << " diff " << s.mean_abs_diff;  // live frames differ by noise
    EXPECT_FALSE(s.gap);
    EXPECT_GT(s.mean_abs_diff, 2.0);
  }
  // NUC: the camera repeats frame 5, exactly and then with a few +-1 count flips.
  t += dt;
  FreezeStatus s = det.update(t, frames[5]);
  EXPECT_TRUE(s.frozen);
  EXPECT_FALSE(s.usable());
  EXPECT_EQ(s.frozen_run, 1);
  cv::Mat jitter = frames[5].clone();
  for (int y = 0; y < jitter.rows; y += 7)
    for (int x = 0; x < jitter.cols; x += 5) jitter.at<uint16_t>(y, x) += 1;
  t += dt;
  s = det.update(t, jitter);
  EXPECT_TRUE(s.frozen);
  EXPECT_EQ(s.frozen_run, 2);
  // The stream pauses 1.2 s and resumes with a live frame.
  t += 1'200'000'000;
  s = det.update(t, frames[0]);
  EXPECT_FALSE(s.frozen);
  EXPECT_TRUE(s.gap);
  EXPECT_EQ(s.frozen_run, 0);
  // 1.375 periods is jitter, not a gap.
  t += 55'000'000;
  EXPECT_FALSE(det.update(t, frames[1]).gap);
  EXPECT_THROW(det.update(t, frames[2]), Error);
}

TEST(FreezeDetector, LearnsThePeriodWhenNotGiven) {
  FreezeDetectorOptions opt;
  opt.frame_period_ns = 0;
  FreezeDetector det(opt);
  cv::Mat a(32, 32, CV_16U);
  cv::RNG rng(1);
  int64_t t = 0;
  for (int i = 0; i < 10; ++i) {
    rng.fill(a, cv::RNG::UNIFORM, 1000, 1100);
    t += 33'333'333;  // 30 Hz
    EXPECT_FALSE(det.update(t, a.clone()).gap);
  }
  rng.fill(a, cv::RNG::UNIFORM, 1000, 1100);
  t += 60'000'000;  // 1.8 periods at 30 Hz, but not at 25 Hz
  EXPECT_TRUE(det.update(t, a.clone()).gap);
}

}  // namespace
}  // namespace vti::thermal
