#include <gtest/gtest.h>

#include <fstream>
#include <random>

#include "core/imu/gravity_alignment.hpp"
#include "core/io/asl.hpp"
#include "tests/support/test_support.hpp"

namespace vti::imu {
namespace {

std::vector<ImuSample> static_stream(const Mat3& R_w_b, double accel_std, double gyro_std, const Vec3& bg, int n) {
  std::mt19937 rng(7);
  std::normal_distribution<double> nd(0, 1);
  std::vector<ImuSample> s(n);
  for (int k = 0; k < n; ++k) {
    s[k].t_ns = k * 5'000'000LL;
    s[k].accel = R_w_b.transpose() * Vec3(0, 0, 9.81) + accel_std * Vec3(nd(rng), nd(rng), nd(rng));
    s[k].gyro = bg + gyro_std * Vec3(nd(rng), nd(rng), nd(rng));
  }
  return s;
}

TEST(GravityAlignment, RecoversRollPitchFromStaticAccel) {
  const Mat3 R_w_b = so3::exp(Vec3(0.3, -0.2, 1.1));
  const Vec3 bg(0.002, -0.001, 0.003);
  const auto s = static_stream(R_w_b, 0.02, 0.001, bg, 400);
  const auto g = estimate_gravity_alignment(s, 0, s.back().t_ns);
  ASSERT_TRUE(g.valid);
  EXPECT_TRUE(g.is_static);
  EXPECT_EQ(g.num_samples, 400u);
  // Gravity direction matches; yaw is unobservable, so compare the up vector in the body frame.
  const Vec3 up_true = R_w_b.transpose() * Vec3::UnitZ();
  const Vec3 up_est = g.R_w_b.transpose() * Vec3::UnitZ();
  EXPECT_LT(std::acos(std::min(1.0, up_true.dot(up_est))), 5e-3);
  EXPECT_NEAR(g.accel_norm, 9.81, 0.01);
  EXPECT_LT((g.gyro_mean - bg).norm(), 5e-4);
  EXPECT_GT(g.direction_std_rad, 0.0);
  EXPECT_LT(g.direction_std_rad, 1e-3);
}

TEST(GravityAlignment, FlagsMotionAsNotStatic) {
  const auto s = static_stream(Mat3::Identity(), 1.0, 0.2, Vec3::Zero(), 200);
  const auto g = estimate_gravity_alignment(s, 0, s.back().t_ns);
  EXPECT_TRUE(g.valid);
  EXPECT_FALSE(g.is_static);
  const auto empty = estimate_gravity_alignment(s, -100, -50);
  EXPECT_FALSE(empty.valid);
}

TEST(GravityAlignment, EurocStaticStartMatchesGroundTruthTilt) {
  // V1_01: the platform rests over the image window of the micro dataset.
  VTI_REQUIRE_SHARED_DATA(micro, "euroc/V1_01_micro/mav0");
  VTI_REQUIRE_SHARED_DATA(gt_csv, "euroc/V1_01_gt_kalibr/V1_01_easy.csv");
  const auto imu = io::read_imu_csv(micro + "/imu0/data.csv");
  const auto cams = io::read_camera_csv(micro + "/cam0/data.csv");
  ASSERT_GE(cams.size(), 2u);
  const auto gt = io::read_asl_groundtruth(gt_csv);
  size_t k = 0;
  while (k < gt.size() && gt[k].t_ns < cams.front().t_ns) ++k;
  ASSERT_LT(k, gt.size());
  const Mat3 R_w_b_gt = gt[k].T_w_b.rotation();
  const auto g = estimate_gravity_alignment(imu, cams.front().t_ns, cams.back().t_ns);
  ASSERT_TRUE(g.valid);
  EXPECT_TRUE(g.is_static) << "accel std " << g.accel_std << ", gyro std " << g.gyro_std;
  // Remove the ground-truth accel bias, then compare the up vectors in the body frame.
  const Vec3 up_est = (g.accel_mean - gt[k].accel_bias).normalized();
  const Vec3 up_gt = R_w_b_gt.transpose() * Vec3::UnitZ();
  const double err_deg = std::acos(std::min(1.0, up_est.dot(up_gt))) * 180 / M_PI;
  std::printf("EuRoC V1_01 static start: %zu samples, tilt error %.3f deg, |a| %.4f, accel std %.4f, gyro std %.4f rad/s\n",
              g.num_samples, err_deg, g.accel_norm, g.accel_std, g.gyro_std);
  EXPECT_LT(err_deg, 0.5);
  // The gyro mean over a static window estimates the gyro bias.
  EXPECT_LT((g.gyro_mean - gt[k].gyro_bias).norm(), 5e-3);
}

}  // namespace
}  // namespace vti::imu
