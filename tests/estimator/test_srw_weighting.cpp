// The estimator's SRW weighting of host patches: a disabled weighting leaves patches as they are;
// an enabled one gives a point at the median xi the frame weight, clips strong edges, and scales
// each pattern pixel's sqrt weight by sqrt(w).
#include <gtest/gtest.h>

#include "core/estimator/srw_weighting.hpp"
#include "tests/estimator/stage_fixtures.hpp"

namespace vti::estimator {
namespace {

photometric::HostPatch patch_at(double u, double v) {
  photometric::HostPatch p;
  p.uv = Vec2(u, v);
  p.sqrt_weight.fill(0.5);
  return p;
}

PatchWeighting ramp_weighting(double hnr) {
  PatchWeighting w;
  w.enabled = true;
  w.hnr = hnr;
  w.xi = cv::Mat(40, 60, CV_32F);
  for (int y = 0; y < w.xi.rows; ++y)
    for (int x = 0; x < w.xi.cols; ++x) w.xi.at<float>(y, x) = 0.01f * static_cast<float>(x);  // xi grows along x
  return w;
}

TEST(SrwWeighting, DisabledWeightingChangesNothing) {
  const PatchWeighting off;
  auto p = patch_at(10, 10);
  off.apply(&p, 4.0);
  for (double s : p.sqrt_weight) EXPECT_EQ(s, 0.5);
  EXPECT_EQ(off.weight(Vec2(10, 10), 0, 4.0), 1.0);
}

TEST(SrwWeighting, MedianPointGetsTheFrameWeightAndStrongEdgesAreClipped) {
  PatchWeighting w = ramp_weighting(0.4);
  const auto a = patch_at(10, 20), b = patch_at(20, 20), c = patch_at(40, 20);
  w.normalise({&a, &b, &c});
  EXPECT_NEAR(w.xi_median, 0.20, 1e-6) << "median of xi at the centres 10, 20, 40";
  const int centre = 4;  // kPattern[4] = (0, 0)
  EXPECT_NEAR(w.weight(b.uv, centre, 4.0), 0.4, 1e-6);
  EXPECT_NEAR(w.weight(a.uv, centre, 4.0), 0.4 * 0.5, 1e-6);
  EXPECT_NEAR(w.weight(c.uv, centre, 4.0), 0.4 * 2.0, 1e-6);
  EXPECT_NEAR(w.weight(c.uv, centre, 1.5), 0.4 * 1.5, 1e-6) << "clipped at max_point_weight";
  EXPECT_NEAR(w.weight(Vec2(0, 20), centre, 4.0), 0.0, 1e-9) << "no gradient, no weight";
  auto p = b;
  w.apply(&p, 4.0);
  for (int k = 0; k < photometric::kPatternSize; ++k)
    EXPECT_NEAR(p.sqrt_weight[k], 0.5 * std::sqrt(w.weight(b.uv, k, 4.0)), 1e-12) << k;
}

TEST(SrwWeighting, WithoutTexturedPointsTheFrameWeightAlone) {
  PatchWeighting w = ramp_weighting(0.3);
  const auto flat = patch_at(0, 5);
  w.normalise({&flat});
  EXPECT_EQ(w.xi_median, 0.0f);
  EXPECT_NEAR(w.weight(Vec2(30, 5), 0, 4.0), 0.3, 1e-12);
}

TEST(SrwWeighting, ThermalFramesCarryTheirHnrRgbOnlyWhenAskedTo) {
  SensorOptions s;
  s.cameras = {"cam0", "cam3"};
  const Rig rig = make_rig(test::test_calibration(), s, {});
  SrwWeightOptions o;
  o.enabled = true;
  cv::Mat rgb(64, 80, CV_8UC1), tir(64, 80, CV_16UC1);
  cv::randu(rgb, 0, 255);
  cv::randu(tir, 7000, 9000);
  EXPECT_EQ(make_patch_weighting(rig.cams[0], rgb, o).hnr, 1.0);
  const PatchWeighting t = make_patch_weighting(rig.cams[1], tir, o);
  EXPECT_TRUE(t.enabled);
  EXPECT_GE(t.hnr, 0.0);
  EXPECT_LE(t.hnr, 1.0);
  EXPECT_EQ(t.xi.size(), tir.size());
  o.rgb_hnr = true;
  EXPECT_LE(make_patch_weighting(rig.cams[0], rgb, o).hnr, 1.0);
  o.enabled = false;
  EXPECT_FALSE(make_patch_weighting(rig.cams[1], tir, o).enabled);
}

}  // namespace
}  // namespace vti::estimator
