// Pyramids, intensity normalisation and pixel selection.
#include <gtest/gtest.h>

#include <array>

#include <opencv2/imgproc.hpp>

#include "core/io/image_io.hpp"
#include "core/photometric/image_pyramid.hpp"
#include "core/photometric/intensity.hpp"
#include "core/photometric/pixel_selector.hpp"
#include "core/photometric/undistorter.hpp"
#include "synthetic_images.hpp"
#include "tests/support/test_support.hpp"

namespace vti::photometric {
namespace {

TEST(Pyramid, LevelRuleMatchesDso) {
  EXPECT_EQ(pyramid_levels(640, 512), 5);
  EXPECT_EQ(pyramid_levels(752, 480), 5);  // 47x30 = 1410: stops once under 5000 pixels
  EXPECT_EQ(pyramid_levels(321, 256), 1);  // odd width: cannot halve
  EXPECT_EQ(pyramid_levels(64, 64), 1);    // 4096 < 5000
}

TEST(Pyramid, BoxAverageAndCentralGradient) {
  cv::Mat img(64, 128, CV_32FC1);
  for (int y = 0; y < img.rows; ++y)
    for (int x = 0; x < img.cols; ++x) img.at<float>(y, x) = static_cast<float>(2.0 * x + 3.0 * y);
  const auto p = ImagePyramid::build(img);
  ASSERT_EQ(p.levels(), 2);
  // A linear ramp keeps its shape: level 1 pixel (x, y) averages level-0 pixels 2x..2x+1.
  EXPECT_NEAR(p.level(1).intensity(5, 7), 2.0 * 10.5 + 3.0 * 14.5, 1e-4);
  EXPECT_NEAR(p.level(0).at(10, 10)[1], 2.0, 1e-5);
  EXPECT_NEAR(p.level(0).at(10, 10)[2], 3.0, 1e-5);
  EXPECT_NEAR(p.level(1).at(10, 10)[1], 4.0, 1e-4);
  const Eigen::Vector3d v = interpolate(p.level(0), 10.25, 20.5);
  EXPECT_NEAR(v[0], 2.0 * 10.25 + 3.0 * 20.5, 1e-4);
}

TEST(Intensity, ThermalStretchUsesPercentiles) {
  cv::Mat raw(100, 100, CV_16UC1);
  for (int i = 0; i < 10000; ++i) raw.at<uint16_t>(i / 100, i % 100) = static_cast<uint16_t>(7000 + i / 10);
  raw.at<uint16_t>(0, 0) = 16000;  // a hot outlier must not set the scale
  const cv::Mat f = to_intensity(raw, Modality::kThermal, 14, IntensityOptions{});
  double lo = 0, hi = 0;
  cv::minMaxLoc(f, &lo, &hi);
  EXPECT_NEAR(f.at<float>(1, 0), 0.0, 3.0);              // ~1st percentile
  EXPECT_NEAR(f.at<float>(99, 99), 255.0 * 999 / 980, 4.0);  // ~99th percentile maps to ~255
  EXPECT_GT(hi, 1000.0);                                  // the outlier stays an outlier, not clipped
}

// A hot object entering the view shifts the per-frame stretch of every other pixel; a window
// fixed from the stream's first frame keeps a surface's counts at one intensity.
TEST(Intensity, FixedThermalWindowKeepsBrightnessConstant) {
  cv::Mat first(100, 100, CV_16UC1), second;
  for (int i = 0; i < 10000; ++i) first.at<uint16_t>(i / 100, i % 100) = static_cast<uint16_t>(7000 + i / 20);
  second = first.clone();
  second(cv::Rect(0, 0, 100, 30)).setTo(9000);  // a warm engine fills 30 % of the frame
  IntensityOptions o;
  const IntensityWindow w = thermal_window(first, 14, o);
  ASSERT_TRUE(w.set());
  const float fixed_a = to_intensity(first, Modality::kThermal, 14, o, w).at<float>(80, 50);
  const float fixed_b = to_intensity(second, Modality::kThermal, 14, o, w).at<float>(80, 50);
  EXPECT_EQ(fixed_a, fixed_b);
  EXPECT_GT(to_intensity(second, Modality::kThermal, 14, o, w).at<float>(10, 10), 300.0f) << "not clipped";
  const float stretched_a = to_intensity(first, Modality::kThermal, 14, o).at<float>(80, 50);
  const float stretched_b = to_intensity(second, Modality::kThermal, 14, o).at<float>(80, 50);
  EXPECT_GT(std::abs(stretched_a - stretched_b), 20.0f) << "the per-frame stretch moves the background";
}

TEST(Intensity, RealThermalFrameGetsUsableRange) {
  VTI_REQUIRE_SHARED_DATA(path, "thermal_raw/fieldscale/thermal_14bit.png");
  const cv::Mat raw = io::read_image(path);
  const cv::Mat f = to_intensity(raw, Modality::kThermal, 14, IntensityOptions{});
  cv::Scalar mean, sd;
  cv::meanStdDev(f, mean, sd);
  EXPECT_GT(mean[0], 40.0);
  EXPECT_LT(mean[0], 215.0);
  EXPECT_GT(sd[0], 20.0);
  const auto pyr = ImagePyramid::build(f);
  EXPECT_EQ(pyr.levels(), 5);
  const auto sel = select_pixels(pyr, PixelSelectorOptions{});
  EXPECT_GT(sel.size(), 600u);
}

TEST(GradientImage, IntensityInterpolationIsTheFullInterpolationsFirstChannel) {
  const auto pyr = ImagePyramid::build(vti::test::render_texture(96, 64, 5));
  const GradientImage& g = pyr.level(0);
  cv::RNG rng(3);
  for (int i = 0; i < 2000; ++i) {
    const double x = rng.uniform(1.0, g.w - 2.0), y = rng.uniform(1.0, g.h - 2.0);
    // Bit for bit: the searches that use it must give the same results as before.
    ASSERT_EQ(interpolate_intensity(g, x, y), interpolate(g, x, y)[0]) << x << " " << y;
  }
}

// The window's residuals read their targets through an IntensityImage (gradients on the fly):
// every value, at the edges included, must be the GradientImage's bit for bit.
TEST(IntensityImage, InterpolationIsTheGradientImagesBitForBit) {
  const cv::Mat img = vti::test::render_texture(96, 64, 5);
  const GradientImage g = make_gradient_image(img);
  const IntensityImage v = IntensityImage::of(img);
  ASSERT_EQ(v.w, g.w);
  ASSERT_EQ(v.h, g.h);
  for (int y = 0; y < g.h; ++y)
    for (int x = 0; x < g.w; ++x) ASSERT_EQ(v.at(x, y), g.at(x, y)) << x << " " << y;
  cv::RNG rng(4);
  for (int i = 0; i < 4000; ++i) {
    const double x = rng.uniform(0.0, g.w - 1.0001), y = rng.uniform(0.0, g.h - 1.0001);
    const bool exact = i % 2 == 1;
    ASSERT_EQ(interpolate(v, x, y, exact), interpolate(g, x, y, exact)) << x << " " << y;
  }
  EXPECT_THROW(IntensityImage::of(img(cv::Rect(1, 1, 40, 30))), std::exception);  // not continuous
}

TEST(PixelSelector, PicksTextureNotFlat) {
  // Left half textured, right half flat: candidates must concentrate on the left.
  cv::Mat img = vti::test::render_texture(320, 256, 4);
  img(cv::Rect(160, 0, 160, 256)).setTo(100.0f);
  const auto pyr = ImagePyramid::build(img);
  PixelSelectorOptions o;
  o.target_points = 600;
  const auto sel = select_pixels(pyr, o);
  int left = 0, right = 0;
  for (const auto& s : sel) (s.x < 158 ? left : right)++;
  EXPECT_GT(left, 300);
  EXPECT_LT(right, left / 10 + 5);
  EXPECT_LE(static_cast<int>(sel.size()), o.target_points);
}

TEST(PixelSelector, CountFollowsTarget) {
  const cv::Mat img = vti::test::render_texture(640, 512, 5);
  const auto pyr = ImagePyramid::build(img);
  for (int target : {500, 1500}) {
    PixelSelectorOptions o;
    o.target_points = target;
    const auto n = static_cast<int>(select_pixels(pyr, o).size());
    EXPECT_GT(n, target / 2) << target;
    EXPECT_LE(n, target) << target;
  }
}

CameraModel distorted_camera(Distortion d, std::array<double, 4> coeffs) {
  CameraModel cam;
  cam.width = 160;
  cam.height = 120;
  cam.fx = cam.fy = 120;
  cam.cx = 79.5;
  cam.cy = 59.5;
  cam.distortion = d;
  cam.coeffs = coeffs;
  return cam;
}

TEST(Undistorter, InvertsRadtan) {
  const CameraModel cam = distorted_camera(Distortion::kRadtan, {-0.2, 0.05, 0.001, -0.001});
  // Distorted image of a pinhole-ideal texture: sample the texture at the undistorted location.
  cv::Mat distorted(cam.height, cam.width, CV_32FC1), ideal = vti::test::render_texture(160, 120, 6);
  for (int y = 0; y < cam.height; ++y)
    for (int x = 0; x < cam.width; ++x) {
      Vec2 xn;
      ASSERT_TRUE(cam.undistort(Vec2((x - cam.cx) / cam.fx, (y - cam.cy) / cam.fy), &xn));
      distorted.at<float>(y, x) =
          static_cast<float>(vti::test::texture_value(cam.fx * xn.x() + cam.cx, cam.fy * xn.y() + cam.cy, 6));
    }
  const Undistorter u(cam);
  const cv::Mat out = u.apply(distorted);
  double err = 0;
  int n = 0;
  for (int y = 30; y < 90; ++y)
    for (int x = 40; x < 120; ++x, ++n) err += std::abs(out.at<float>(y, x) - ideal.at<float>(y, x));
  EXPECT_LT(err / n, 2.0);
  EXPECT_EQ(u.pinhole().distortion, Distortion::kNone);
  // A raw pixel maps to where apply() puts its content: back through distorted_pixel it is itself.
  for (const Vec2& raw : {Vec2(20.0, 15.0), Vec2(79.5, 59.5), Vec2(150.0, 100.0)}) {
    Vec2 pin;
    ASSERT_TRUE(u.to_pinhole(raw, &pin));
    EXPECT_LT((u.distorted_pixel(pin) - raw).norm(), 1e-6);
  }
  Vec2 corner;
  ASSERT_TRUE(u.to_pinhole(Vec2(0, 0), &corner));
  EXPECT_LT(corner.x(), 0.0) << "barrel distortion: the raw corner lies outside the pinhole image";
}

TEST(Undistorter, DistortedPixelIsWhereApplySamples) {
  const CameraModel cam = distorted_camera(Distortion::kEquidistant, {0.021, -0.004, 0, 0});
  // Raw images holding their own x and y coordinates: apply() reads back where it sampled.
  cv::Mat xs(cam.height, cam.width, CV_32FC1), ys(cam.height, cam.width, CV_32FC1);
  for (int y = 0; y < cam.height; ++y)
    for (int x = 0; x < cam.width; ++x) xs.at<float>(y, x) = x, ys.at<float>(y, x) = y;
  const Undistorter u(cam);
  const cv::Mat ux = u.apply(xs), uy = u.apply(ys);
  // cv::remap interpolates at 1/32 px: the positions agree within half of that.
  for (const Vec2& uv : {Vec2(20, 15), Vec2(80, 60), Vec2(140, 100)}) {
    const Vec2 d = u.distorted_pixel(uv);
    EXPECT_NEAR(d.x(), ux.at<float>(static_cast<int>(uv.y()), static_cast<int>(uv.x())), 1.0 / 64);
    EXPECT_NEAR(d.y(), uy.at<float>(static_cast<int>(uv.y()), static_cast<int>(uv.x())), 1.0 / 64);
  }
  EXPECT_GT((u.distorted_pixel(Vec2(20, 15)) - Vec2(20, 15)).norm(), 0.05) << "the corner moves";
  EXPECT_EQ(Undistorter(u.pinhole()).distorted_pixel(Vec2(3.5, 4.25)), Vec2(3.5, 4.25)) << "no distortion: identity";
}

}  // namespace
}  // namespace vti::photometric
