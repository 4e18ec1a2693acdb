// The window consistency checks: each test fires on the inconsistency it names, only after the
// configured number of consecutive keyframes where that applies, and stays quiet on a healthy
// solve.
#include <gtest/gtest.h>

#include "core/estimator/health.hpp"

namespace vti::estimator {
namespace {

WindowSolveStats healthy() {
  WindowSolveStats st;
  st.photometric_residuals = 1000;
  st.inlier_residuals = 980;
  st.imu_rotation_error_deg = 0.02;
  return st;
}

TEST(HealthMonitor, HealthySolveIsQuiet) {
  HealthMonitor m(HealthOptions{}, backend::StatePriorSigmas{}, true);
  m.set_bias_prior(Vec3(0.002, 0, 0), Vec3::Zero());
  for (int i = 0; i < 50; ++i) EXPECT_EQ(m.update(healthy(), Vec3(0.003, 0, 0), Vec3(0.05, -0.02, 0.03)), "");
}

TEST(HealthMonitor, ImplausibleAccelBiasIsReportedAtOnce) {
  HealthOptions o;
  backend::StatePriorSigmas prior;  // accel_bias sigma 0.1 m/s^2
  HealthMonitor m(o, prior, true);
  EXPECT_EQ(m.update(healthy(), Vec3::Zero(), Vec3(0.3, 0, 0.3)), "");  // 4.2 sigma
  const std::string why = m.update(healthy(), Vec3::Zero(), Vec3(0.4, 0, 0.4));  // 5.7 sigma
  EXPECT_NE(why.find("accel bias"), std::string::npos) << why;
}

TEST(HealthMonitor, GyroBiasIsMeasuredFromItsPrior) {
  HealthMonitor m(HealthOptions{}, backend::StatePriorSigmas{}, true);
  m.set_bias_prior(Vec3(0.1, 0, 0), Vec3::Zero());  // a large but known turn-on bias
  EXPECT_EQ(m.update(healthy(), Vec3(0.11, 0, 0), Vec3::Zero()), "");
  EXPECT_NE(m.update(healthy(), Vec3(0.1, 0.06, 0), Vec3::Zero()).find("gyro bias"), std::string::npos);
}

TEST(HealthMonitor, RotationDisagreementNeedsTwoRecentKeyframes) {
  HealthOptions o;
  o.max_inconsistent_keyframes = 2;
  o.recent_keyframes = 7;
  HealthMonitor m(o, backend::StatePriorSigmas{}, true);
  auto bad = healthy();
  bad.imu_rotation_error_deg = 2.0;
  EXPECT_EQ(m.update(bad, Vec3::Zero(), Vec3::Zero()), "");  // one bad keyframe is tolerated
  for (int i = 0; i < 7; ++i) EXPECT_EQ(m.update(healthy(), Vec3::Zero(), Vec3::Zero()), "");
  EXPECT_EQ(m.update(bad, Vec3::Zero(), Vec3::Zero()), "");  // the first one is out of the recent set
  EXPECT_EQ(m.update(healthy(), Vec3::Zero(), Vec3::Zero()), "");
  EXPECT_NE(m.update(bad, Vec3::Zero(), Vec3::Zero()).find("gyro rotation disagree"), std::string::npos);
}

TEST(HealthMonitor, PositionDisagreementCounts) {
  HealthMonitor m(HealthOptions{}, backend::StatePriorSigmas{}, true);
  auto bad = healthy();
  bad.imu_position_error_m = 0.2;
  EXPECT_EQ(m.update(bad, Vec3::Zero(), Vec3::Zero()), "");
  EXPECT_NE(m.update(bad, Vec3::Zero(), Vec3::Zero()).find("position disagree"), std::string::npos);
}

TEST(HealthMonitor, LostPhotometricSupport) {
  HealthMonitor m(HealthOptions{}, backend::StatePriorSigmas{}, false);  // vision-only: no IMU tests
  auto bad = healthy();
  bad.inlier_residuals = 300;
  bad.imu_rotation_error_deg = 90;  // ignored without an IMU
  EXPECT_EQ(m.update(bad, Vec3::Constant(9), Vec3::Constant(9)), "");
  EXPECT_NE(m.update(bad, Vec3::Zero(), Vec3::Zero()).find("inliers"), std::string::npos);
}

TEST(HealthMonitor, DisabledNeverFires) {
  HealthOptions o;
  o.enabled = false;
  HealthMonitor m(o, backend::StatePriorSigmas{}, true);
  auto bad = healthy();
  bad.inlier_residuals = 0;
  bad.imu_rotation_error_deg = 90;
  for (int i = 0; i < 5; ++i) EXPECT_EQ(m.update(bad, Vec3::Constant(9), Vec3::Constant(9)), "");
}

}  // namespace
}  // namespace vti::estimator
