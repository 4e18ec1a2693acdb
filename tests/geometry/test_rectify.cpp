// Rectification of an RGB/TIR pair with different intrinsics, resolution and distortion.
#include <gtest/gtest.h>

#include <opencv2/imgproc.hpp>
#include <random>

#include "core/common/error.hpp"
#include "core/config/config.hpp"
#include "core/geometry/rectify.hpp"
#include "tests/geometry/rig_fixture.hpp"

namespace vti {
namespace {

using test::rgb_like_camera;
using test::T_b_left;
using test::T_b_right;
using test::tir_like_camera;

StereoRectification make(const RectifyOptions& o = {}) {
  return StereoRectification::compute(rgb_like_camera(), T_b_left(), tir_like_camera(), T_b_right(), o);
}

TEST(Rectify, BasicsOfTheSharedPinhole) {
  const auto r = make();
  EXPECT_NEAR(r.baseline(), (T_b_left().inverse() * T_b_right()).translation().norm(), 1e-12);
  EXPECT_NEAR(r.baseline(), 0.3, 0.001);
  EXPECT_DOUBLE_EQ(r.focal(), std::min(0.5 * (458.654 + 457.296), 0.5 * (410.0 + 411.5)));
  EXPECT_EQ(r.rectified_camera().distortion, Distortion::kNone);
  EXPECT_GT(r.rectified_camera().width, 200);
  EXPECT_GT(r.rectified_camera().height, 200);
  // The right rectified camera sits at (B, 0, 0) of the left rectified frame, with no rotation.
  const SE3 T_rl_rr = r.T_b_rc(StereoSide::kLeft).inverse() * r.T_b_rc(StereoSide::kRight);
  EXPECT_LT((T_rl_rr.translation() - Vec3(r.baseline(), 0, 0)).norm(), 1e-12);
  EXPECT_LT(so3::angle(T_rl_rr.rotation()), 1e-12);
  for (StereoSide s : {StereoSide::kLeft, StereoSide::kRight}) {
    EXPECT_LT((r.R_c_rc(s).transpose() * r.R_c_rc(s) - Mat3::Identity()).norm(), 1e-12);
    EXPECT_NEAR(r.R_c_rc(s).determinant(), 1.0, 1e-12);
  }
  RectifyOptions o;
  o.focal_policy = "max";
  EXPECT_DOUBLE_EQ(make(o).focal(), 0.5 * (458.654 + 457.296));
  o.focal = 300;
  EXPECT_DOUBLE_EQ(make(o).focal(), 300);
}

// The requirement: a 3D point seen by both cameras lands on the same rectified row (< 0.1 px),
// and its disparity gives its depth in the left rectified frame.
TEST(Rectify, PointsSeenByBothCamerasShareTheRow) {
  const auto r = make();
  const CameraModel cl = rgb_like_camera(), cr = tir_like_camera();
  const SE3 T_cr_cl = T_b_right().inverse() * T_b_left();
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> ux(-0.6, 0.6), uy(-0.45, 0.45), depth(0.8, 40.0);
  int tested = 0;
  double worst_row = 0, worst_depth_rel = 0;
  for (int i = 0; i < 3000; ++i) {
    const double z = depth(rng);
    const Vec3 p_cl(ux(rng) * z, uy(rng) * z, z);
    Vec2 uv_l, uv_r;
    if (!cl.project(p_cl, &uv_l) || !cl.in_image(uv_l)) continue;
    if (!cr.project(T_cr_cl * p_cl, &uv_r) || !cr.in_image(uv_r)) continue;
    Vec2 rl, rr;
    ASSERT_TRUE(r.original_to_rectified(StereoSide::kLeft, uv_l, &rl));
    ASSERT_TRUE(r.original_to_rectified(StereoSide::kRight, uv_r, &rr));
    worst_row = std::max(worst_row, std::abs(rl.y() - rr.y()));
    const double z_rect = (r.R_c_rc(StereoSide::kLeft).transpose() * p_cl).z();
    const double rho = r.inverse_depth_from_disparity(rl.x() - rr.x());
    worst_depth_rel = std::max(worst_depth_rel, std::abs(1.0 / rho - z_rect) / z_rect);
    ++tested;
  }
  EXPECT_GT(tested, 500);
  EXPECT_LT(worst_row, 0.1);
  EXPECT_LT(worst_depth_rel, 1e-6);
}

TEST(Rectify, PixelMappingRoundTripsAndMatchesTheRemapMaps) {
  const auto r = make();
  for (StereoSide s : {StereoSide::kLeft, StereoSide::kRight}) {
    const CameraModel& cam = r.original_camera(s);
    for (int v = 10; v < cam.height; v += 37)
      for (int u = 10; u < cam.width; u += 41) {
        Vec2 rect, back;
        ASSERT_TRUE(r.original_to_rectified(s, Vec2(u, v), &rect));
        ASSERT_TRUE(r.rectified_to_original(s, rect, &back));
        EXPECT_LT((back - Vec2(u, v)).norm(), 1e-6);
      }
    const cv::Mat& mx = r.map_x(s);
    const cv::Mat& my = r.map_y(s);
    ASSERT_EQ(mx.type(), CV_32FC1);
    ASSERT_EQ(mx.cols, r.rectified_camera().width);
    ASSERT_EQ(my.rows, r.rectified_camera().height);
    int invalid = 0;
    for (int v = 0; v < mx.rows; ++v)
      for (int u = 0; u < mx.cols; ++u) {
        if (mx.at<float>(v, u) < 0) {
          ++invalid;
          continue;
        }
        if ((u % 23) || (v % 19)) continue;
        Vec2 orig;
        ASSERT_TRUE(r.rectified_to_original(s, Vec2(u, v), &orig));
        EXPECT_NEAR(mx.at<float>(v, u), orig.x(), 1e-3);
        EXPECT_NEAR(my.at<float>(v, u), orig.y(), 1e-3);
      }
    // "inner" keeps only the common view, so (almost) every rectified pixel has a source.
    EXPECT_LT(invalid, 0.01 * mx.total()) << "side " << static_cast<int>(s);
  }
}

TEST(Rectify, OuterRegionKeepsEveryOriginalPixel) {
  RectifyOptions o;
  o.region = "outer";
  const auto r = make(o);
  const CameraModel& rc = r.rectified_camera();
  EXPECT_GT(rc.width, make().rectified_camera().width);
  for (StereoSide s : {StereoSide::kLeft, StereoSide::kRight}) {
    const CameraModel& cam = r.original_camera(s);
    for (int i = 0; i <= 20; ++i) {
      for (const Vec2& uv : {Vec2(0, i * (cam.height - 1) / 20.0), Vec2(cam.width - 1, i * (cam.height - 1) / 20.0),
                            Vec2(i * (cam.width - 1) / 20.0, 0), Vec2(i * (cam.width - 1) / 20.0, cam.height - 1)}) {
        Vec2 rect;
        ASSERT_TRUE(r.original_to_rectified(s, uv, &rect));
        EXPECT_TRUE(rc.in_image(rect, -1.0)) << uv.transpose() << " -> " << rect.transpose();
      }
    }
  }
}

// Resampling a synthetic image: the rectified intensity equals the source at the map position.
TEST(Rectify, RectifyImageSamplesTheSource) {
  const auto r = make();
  const CameraModel cam = tir_like_camera();
  cv::Mat img(cam.height, cam.width, CV_32FC1);
  for (int v = 0; v < img.rows; ++v)
    for (int u = 0; u < img.cols; ++u) img.at<float>(v, u) = static_cast<float>(0.5 * u + 0.25 * v);
  const cv::Mat out = r.rectify_image(StereoSide::kRight, img);
  ASSERT_EQ(out.cols, r.rectified_camera().width);
  const cv::Mat& mx = r.map_x(StereoSide::kRight);
  const cv::Mat& my = r.map_y(StereoSide::kRight);
  int checked = 0;
  for (int v = 5; v < out.rows - 5; v += 17)
    for (int u = 5; u < out.cols - 5; u += 13) {
      const float x = mx.at<float>(v, u), y = my.at<float>(v, u);
      if (x < 1 || y < 1 || x > cam.width - 2 || y > cam.height - 2) continue;
      EXPECT_NEAR(out.at<float>(v, u), 0.5 * x + 0.25 * y, 0.02);
      ++checked;
    }
  EXPECT_GT(checked, 100);
  EXPECT_THROW(r.rectify_image(StereoSide::kLeft, img), Error);  // TIR-sized image on the RGB side
}

TEST(Rectify, DegenerateInputsAreErrors) {
  EXPECT_THROW(StereoRectification::compute(rgb_like_camera(), T_b_left(), tir_like_camera(), T_b_left()), Error);
  RectifyOptions o;
  o.region = "sideways";
  EXPECT_THROW(make(o), Error);
}

TEST(Rectify, OptionsLoadThroughTheConfigVisitor) {
  RectifyOptions o;
  config::apply_json(o, config::json{{"focal_policy", "mean"}, {"region", "outer"}}, "test.json");
  EXPECT_EQ(o.focal_policy, "mean");
  EXPECT_EQ(o.region, "outer");
  EXPECT_EQ(config::to_json(o).at("max_size_factor"), 2.0);
  EXPECT_THROW(config::apply_json(o, config::json{{"region", "sideways"}}, "test.json"), Error);
  EXPECT_THROW(config::apply_json(o, config::json{{"focal", -1.0}}, "test.json"), Error);
}

}  // namespace
}  // namespace vti
