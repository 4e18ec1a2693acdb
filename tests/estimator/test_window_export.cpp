// The window's map export: the points its keyframes host leave it as records, with world
// position, host pixel value and the inverse-depth variance of the window's Hessian.
#include <gtest/gtest.h>

#include "core/estimator/window.hpp"
#include "tests/estimator/stage_fixtures.hpp"

namespace vti::estimator {
namespace {

TEST(WindowExport, MarginalisedAndRemainingPointsLeaveAsRecords) {
  EstimatorOptions o;
  o.sensors.cameras = {"cam0"};
  o.window.max_keyframes = 1;
  o.window.max_solver_time_s = 1e6;
  const Rig rig = make_rig(test::test_calibration(), o.sensors, o.intensity);
  SlidingWindow window(rig, o, &Logger::silent());
  window.set_imu_enabled(false);
  const CameraModel K = vti::test::test_camera();
  const vti::test::PlaneScene plane;
  const SE3 T_w_c1(Mat3::Identity(), Vec3(0.3, 0.02, 0.0));
  cv::Mat depth0;
  const cv::Mat img0 = plane.render(K, SE3(), &depth0);
  // The raw colour image the host pixels are sampled from: a code of the pixel position.
  cv::Mat colour(K.height, K.width, CV_8UC3);
  for (int y = 0; y < K.height; ++y)
    for (int x = 0; x < K.width; ++x) colour.at<cv::Vec3b>(y, x) = cv::Vec3b(7, y % 256, x % 256);  // BGR
  auto make_kf = [&](int id, const SE3& T_w_b, const cv::Mat& img) {
    auto kf = std::make_unique<Keyframe>();
    kf->id = id;
    kf->t_ns = id * 100'000'000;
    auto frame = test::frame_at(kf->t_ns, 1, 1, img);
    frame->cams[0].source = colour;
    kf->frame = frame;
    kf->pose = backend::se3_to_block(T_w_b);
    kf->speed_bias.setZero();
    return kf;
  };
  auto kf0 = make_kf(0, SE3(), img0);
  const auto& L0 = kf0->frame->cams[0].pyramid.level(0);
  for (int y = 24; y < K.height - 24; y += 16)
    for (int x = 24; x < K.width - 24; x += 16) {
      MapPoint p;
      p.patch = photometric::make_host_patch(L0, Vec2(x, y), o.photometric.gradient_c);
      p.rho = 1.0 / depth0.at<float>(y, x);
      kf0->points.push_back(std::move(p));
    }
  window.add_keyframe(std::move(kf0));
  window.add_keyframe(make_kf(1, T_w_c1, plane.render(K, T_w_c1)));
  window.optimize();
  size_t live = 0;
  for (const auto& p : window.at(0).points) live += !p.dropped;
  ASSERT_GT(live, 50u);

  window.export_remaining();
  const auto remaining = window.take_exported_points();
  ASSERT_EQ(remaining.size(), live) << "keyframe 1 hosts none";
  EXPECT_TRUE(window.take_exported_points().empty()) << "taken once";
  for (const auto& r : remaining) {
    EXPECT_EQ(r.keyframe, 0);
    EXPECT_EQ(r.camera, 0);
    EXPECT_EQ(r.modality, Modality::kRgb);
    EXPECT_NEAR(plane.n_w.dot(r.p_w), plane.d, 0.05) << "the point lies on the plane";
    const int x = static_cast<int>(std::lround(r.uv_raw.x())), y = static_cast<int>(std::lround(r.uv_raw.y()));
    EXPECT_EQ(r.rgb[0], x % 256);
    EXPECT_EQ(r.rgb[1], y % 256);
    EXPECT_EQ(r.rgb[2], 7);
    EXPECT_GT(r.inv_depth_var, 0);
    EXPECT_TRUE(std::isfinite(r.inv_depth_var));
  }
  EXPECT_EQ(window.size(), 2u) << "exporting the remaining points leaves the window as it was";

  // Marginalising keyframe 0 exports the same points with the Hessian of the same residuals.
  window.marginalize();
  const auto gone = window.take_exported_points();
  ASSERT_EQ(gone.size(), live);
  for (size_t i = 0; i < live; ++i) {
    EXPECT_LT((gone[i].p_w - remaining[i].p_w).norm(), 1e-12);
    EXPECT_NEAR(gone[i].inv_depth_var, remaining[i].inv_depth_var, 1e-9 * remaining[i].inv_depth_var);
  }
}

}  // namespace
}  // namespace vti::estimator
