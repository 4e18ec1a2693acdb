// The monocular IMU initialiser recovers scale, gravity, velocities and biases from fixed,
// up-to-scale visual keyframe poses and the IMU between them.
#include <gtest/gtest.h>

#include "core/imu/imu_initializer.hpp"
#include "tests/imu/synthetic_motion.hpp"

namespace vti::imu {
namespace {

using test::SyntheticMotion;

struct Scenario {
  std::vector<VisualKeyframe> kfs;
  std::vector<Preintegration> preint;
  SE3 T_b_c;
  Mat3 R_v_w;
  double scale;
  std::vector<Vec3> v_w;
};

template <class Motion>
Scenario make_scenario(const Motion& m, const Vec3& bg, const Vec3& ba, double gyro_std, double accel_std,
                       int num_kf = 11, double kf_dt = 0.3) {
  Scenario sc;
  sc.T_b_c = SE3(so3::exp(Vec3(-1.5, 0.05, -1.5)), Vec3(0.05, -0.02, 0.01));
  sc.R_v_w = so3::exp(Vec3(0.4, -0.3, 0.9));  // the visual frame is tilted, rotated and shifted
  const Vec3 t_v_w(1.0, -2.0, 0.5);
  sc.scale = 2.7;  // metric = 2.7 * visual
  const auto stream = m.samples(0.0, 0.5 + num_kf * kf_dt + 0.2, 200.0, bg, ba, gyro_std, accel_std);
  ImuNoise noise;
  for (int k = 0; k < num_kf; ++k) {
    const double t = 0.5 + k * kf_dt + 0.0012345;  // off the IMU grid
    const SE3 T_w_c = m.pose(t) * sc.T_b_c;
    VisualKeyframe kf;
    kf.t_ns = static_cast<Timestamp>(std::llround(t * 1e9));
    kf.T_v_c = SE3(Mat3(sc.R_v_w * T_w_c.rotation()), Vec3((sc.R_v_w * T_w_c.translation() + t_v_w) / sc.scale));
    sc.kfs.push_back(kf);
    sc.v_w.push_back(m.velocity(t));
  }
  for (int k = 0; k + 1 < num_kf; ++k)
    sc.preint.push_back(preintegrate(stream, sc.kfs[k].t_ns, sc.kfs[k + 1].t_ns, Vec3::Zero(), Vec3::Zero(), noise));
  return sc;
}

double gravity_angle_error(const ImuInitResult& r, const Scenario& sc) {
  const Vec3 g_true_v = sc.R_v_w * Vec3(0, 0, -9.81);
  return std::acos(std::min(1.0, r.gravity_v.normalized().dot(g_true_v.normalized())));
}

TEST(ImuInitializer, RecoversScaleGravityBiasesNoiseFree) {
  const SyntheticMotion m;
  const Vec3 bg(0.01, -0.02, 0.015), ba(0.08, -0.05, 0.1);
  const Scenario sc = make_scenario(m, bg, ba, 0, 0);
  const ImuInitResult r = initialize_imu(sc.kfs, sc.preint, sc.T_b_c);
  ASSERT_TRUE(r.success) << r.message;
  std::printf("%s\n", r.message.c_str());
  EXPECT_NEAR(r.scale, sc.scale, 1e-3 * sc.scale);
  EXPECT_LT(gravity_angle_error(r, sc), 1e-3);
  EXPECT_LT((r.gyro_bias - bg).norm(), 1e-4);
  EXPECT_LT((r.accel_bias - ba).norm(), 0.01);
  // World velocities equal the truth up to the yaw that gravity cannot fix: compare in the
  // visual frame, where both are defined.
  for (size_t k = 0; k < sc.v_w.size(); ++k) {
    const Vec3 v_v_est = r.R_w_v.transpose() * r.velocities_w[k];
    EXPECT_LT((v_v_est - sc.R_v_w * sc.v_w[k]).norm(), 5e-3) << "keyframe " << k;
  }
  // R_w_v makes gravity point down.
  EXPECT_LT((r.R_w_v * r.gravity_v - Vec3(0, 0, -9.81)).norm(), 1e-6);
}

TEST(ImuInitializer, RecoversScaleWithRealisticNoise) {
  const SyntheticMotion m;
  const Vec3 bg(0.005, 0.01, -0.008), ba(-0.05, 0.06, 0.03);
  ImuNoise n;
  const Scenario sc = make_scenario(m, bg, ba, n.gyro_noise_density * std::sqrt(200.0),
                                    n.accel_noise_density * std::sqrt(200.0));
  const ImuInitResult r = initialize_imu(sc.kfs, sc.preint, sc.T_b_c);
  ASSERT_TRUE(r.success) << r.message;
  std::printf("%s\n", r.message.c_str());
  EXPECT_NEAR(r.scale, sc.scale, 0.02 * sc.scale);
  EXPECT_LT(std::abs(r.scale - sc.scale), 5 * r.scale_std + 1e-9);
  EXPECT_LT(gravity_angle_error(r, sc), 0.01);
  EXPECT_LT((r.gyro_bias - bg).norm(), 2e-3);
}

/// Straight line at constant velocity without rotation: the IMU sees only gravity, so the scale
/// trades off against the velocity and must be reported as unconstrained.
struct ConstantVelocity : SyntheticMotion {
  std::vector<ImuSample> samples(double t0, double t1, double rate, const Vec3& bg, const Vec3& ba, double gs,
                                 double as, unsigned seed = 1) const {
    std::vector<ImuSample> out;
    const int64_t step = static_cast<int64_t>(1e9 / rate);
    for (int64_t k = 0; k * step <= static_cast<int64_t>(t1 * 1e9); ++k) {
      ImuSample s;
      s.t_ns = k * step;
      s.gyro = bg;
      s.accel = Vec3(0, 0, g) + ba;
      out.push_back(s);
    }
    return out;
  }
  SE3 pose(double t) const { return SE3(Mat3::Identity(), Vec3(0.7 * t, 0.2 * t, 0)); }
  Vec3 velocity(double) const { return Vec3(0.7, 0.2, 0); }
};

TEST(ImuInitializer, ReportsFailureWhenScaleIsUnobservable) {
  const ConstantVelocity m;
  const Scenario sc = make_scenario(m, Vec3::Zero(), Vec3::Zero(), 0, 0);
  const ImuInitResult r = initialize_imu(sc.kfs, sc.preint, sc.T_b_c);
  EXPECT_FALSE(r.success) << r.message;
  EXPECT_FALSE(r.message.empty());
}

// Visual poses the IMU cannot explain (here 10 cm of position error per keyframe at metric
// scale, far beyond the preintegration's uncertainty): the solve still yields a scale with a small
// formal sigma, so the consistency of the whole system must reject it.
TEST(ImuInitializer, RejectsVisualPosesTheImuCannotExplain) {
  const SyntheticMotion m;
  Scenario sc = make_scenario(m, Vec3::Zero(), Vec3::Zero(), 0, 0);
  const ImuInitResult clean = initialize_imu(sc.kfs, sc.preint, sc.T_b_c);
  ASSERT_TRUE(clean.success) << clean.message;
  for (size_t k = 0; k < sc.kfs.size(); ++k) {
    const double sgn = (k % 2) ? 1.0 : -1.0;
    sc.kfs[k].T_v_c = SE3(sc.kfs[k].T_v_c.rotation(), sc.kfs[k].T_v_c.translation() + sgn * Vec3(0.1, -0.05, 0.07) / sc.scale);
  }
  const ImuInitResult r = initialize_imu(sc.kfs, sc.preint, sc.T_b_c);
  EXPECT_GT(r.rms_residual, ImuInitializerOptions{}.max_rms_residual);
  EXPECT_FALSE(r.success) << r.message;
  EXPECT_LT(clean.rms_residual, ImuInitializerOptions{}.max_rms_residual);
}

TEST(ImuInitializer, NeedsEnoughKeyframes) {
  const SyntheticMotion m;
  Scenario sc = make_scenario(m, Vec3::Zero(), Vec3::Zero(), 0, 0, 3);
  const ImuInitResult r = initialize_imu(sc.kfs, sc.preint, sc.T_b_c);
  EXPECT_FALSE(r.success);
}

TEST(MetricBodyPose, ScalesTheCameraCentreAndKeepsTheRigRigid) {
  const SE3 T_b_c(so3::exp(Vec3(0.1, -0.2, 0.3)), Vec3(0.1, 0.15, 0.05));
  const SE3 T_v_b(so3::exp(Vec3(0.3, 0.1, -0.4)), Vec3(1.0, -2.0, 0.5));
  const Mat3 R_w_v = so3::exp(Vec3(0.0, 0.2, 0.7));
  const double s = 2.5;
  const SE3 T_w_b = metric_body_pose(T_v_b, T_b_c, R_w_v, s);
  const SE3 T_w_c = T_w_b * T_b_c, T_v_c = T_v_b * T_b_c;
  EXPECT_LT((T_w_c.translation() - s * (R_w_v * T_v_c.translation())).norm(), 1e-12);
  EXPECT_LT((T_w_c.rotation() - R_w_v * T_v_c.rotation()).norm(), 1e-12);
  // Identity similarity: unchanged.
  EXPECT_LT((metric_body_pose(T_v_b, T_b_c, Mat3::Identity(), 1.0).matrix() - T_v_b.matrix()).norm(), 1e-12);
}

}  // namespace
}  // namespace vti::imu
