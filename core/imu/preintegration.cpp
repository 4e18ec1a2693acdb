#include "core/imu/preintegration.hpp"

#include <cmath>

#include "core/common/error.hpp"
#include "core/imu/interpolation.hpp"

namespace vti::imu {

ImuNoise ImuNoise::from_calibration(const ImuCalibration& c) {
  ImuNoise n;
  n.gyro_noise_density = c.gyro_noise_density;
  n.accel_noise_density = c.accel_noise_density;
  n.gyro_random_walk = c.gyro_random_walk;
  n.accel_random_walk = c.accel_random_walk;
  n.gravity_magnitude = c.gravity_magnitude;
  return n;
}

Preintegration::Preintegration(Timestamp t0, const Vec3& bg_lin, const Vec3& ba_lin, const ImuNoise& noise)
    : t0_(t0), t_last_(t0), bg_lin_(bg_lin), ba_lin_(ba_lin), noise_(noise) {
  reset();
}

void Preintegration::reset() {
  t_last_ = t0_;
  dt_ = 0;
  dR_.setIdentity();
  dv_.setZero();
  dp_.setZero();
  J_R_bg_.setZero();
  J_v_bg_.setZero();
  J_v_ba_.setZero();
  J_p_bg_.setZero();
  J_p_ba_.setZero();
  cov_.setZero();
}

void Preintegration::add(const ImuSample& s) {
  if (samples_.empty()) {
    require(s.t_ns == t0_, "first IMU sample of a preintegration must be at its start time " + std::to_string(t0_) +
                               " ns (got " + std::to_string(s.t_ns) + ")", {"", 0, "imu.t_ns"});
    samples_.push_back(s);
    return;
  }
  require(s.t_ns > samples_.back().t_ns, "IMU samples must have strictly increasing stamps (got " +
                                             std::to_string(s.t_ns) + " after " +
                                             std::to_string(samples_.back().t_ns) + ")", {"", 0, "imu.t_ns"});
  require(s.gyro.allFinite() && s.accel.allFinite(), "non-finite IMU sample at " + std::to_string(s.t_ns) + " ns",
          {"", 0, "imu"});
  integrate_step(samples_.back(), s);
  samples_.push_back(s);
}

void Preintegration::repropagate(const Vec3& bg_lin, const Vec3& ba_lin) {
  bg_lin_ = bg_lin;
  ba_lin_ = ba_lin;
  reset();
  for (size_t k = 1; k < samples_.size(); ++k) integrate_step(samples_[k - 1], samples_[k]);
}

bool Preintegration::needs_repropagation(const Vec3& bg, const Vec3& ba, const PreintegrationOptions& opt) const {
  return (bg - bg_lin_).norm() > opt.repropagate_gyro_bias || (ba - ba_lin_).norm() > opt.repropagate_accel_bias;
}

void Preintegration::integrate_step(const ImuSample& s0, const ImuSample& s1) {
  const double dt = ns_to_sec(s1.t_ns - s0.t_ns);
  const Vec3 w = 0.5 * (s0.gyro + s1.gyro) - bg_lin_;
  const Vec3 a0 = s0.accel - ba_lin_;
  const Vec3 a1 = s1.accel - ba_lin_;

  const Mat3 R0 = dR_;
  const Vec3 theta = w * dt;
  const Mat3 dRk = so3::exp(theta);
  const Mat3 R1 = R0 * dRk;
  const Mat3 Jr = so3::right_jacobian(theta);
  const Vec3 a_mid = 0.5 * (R0 * a0 + R1 * a1);  // trapezoid of the rotated specific force

  // Linearisation of this step in the error state [phi, v, p] (right rotation error):
  //   phi1 = dRk^T phi0 - Jr dt dbg,   a_mid moves with phi0 (via R0, R1) and phi1.
  const Mat3 Ha0 = hat(a0), Ha1 = hat(a1);
  const Mat3 da_dphi0 = -0.5 * (R0 * Ha0 + R1 * Ha1 * dRk.transpose());
  const Mat3 da_dphi1_only = -0.5 * R1 * Ha1;  // through phi1 alone
  const Mat3 R01 = 0.5 * (R0 + R1);

  Mat9 A = Mat9::Identity();
  A.block<3, 3>(0, 0) = dRk.transpose();
  A.block<3, 3>(3, 0) = da_dphi0 * dt;
  A.block<3, 3>(6, 0) = 0.5 * da_dphi0 * dt * dt;
  A.block<3, 3>(6, 3) = Mat3::Identity() * dt;

  Eigen::Matrix<double, 9, 3> Bg, Ba;
  Bg.block<3, 3>(0, 0) = Jr * dt;
  Bg.block<3, 3>(3, 0) = da_dphi1_only * Jr * dt * dt;
  Bg.block<3, 3>(6, 0) = 0.5 * da_dphi1_only * Jr * dt * dt * dt;
  Ba.block<3, 3>(0, 0).setZero();
  Ba.block<3, 3>(3, 0) = R01 * dt;
  Ba.block<3, 3>(6, 0) = 0.5 * R01 * dt * dt;

  // Discrete noise from continuous densities: Var = sigma^2 / dt (Forster eq. 48, Kalibr units).
  const double s = noise_.gyro_noise_density;
  const double sa = noise_.accel_noise_density;
  const double var_g = s * s / dt, var_a = sa * sa / dt;
  cov_ = A * cov_ * A.transpose() + var_g * Bg * Bg.transpose() + var_a * Ba * Ba.transpose();
  cov_ = 0.5 * (cov_ + cov_.transpose());

  // Bias Jacobians, propagated with the same linearisation (p before v: p uses the old v terms).
  const Mat3 J_R_bg1 = dRk.transpose() * J_R_bg_ - Jr * dt;
  const Mat3 da_dbg = -0.5 * (R0 * Ha0 * J_R_bg_ + R1 * Ha1 * J_R_bg1);
  const Mat3 da_dba = -R01;
  J_p_bg_ += J_v_bg_ * dt + 0.5 * da_dbg * dt * dt;
  J_p_ba_ += J_v_ba_ * dt + 0.5 * da_dba * dt * dt;
  J_v_bg_ += da_dbg * dt;
  J_v_ba_ += da_dba * dt;
  J_R_bg_ = J_R_bg1;

  // The nominal state.
  dp_ += dv_ * dt + 0.5 * a_mid * dt * dt;
  dv_ += a_mid * dt;
  // Re-orthonormalise through the quaternion: thousands of products drift otherwise.
  dR_ = Quat(R1).normalized().toRotationMatrix();
  dt_ = ns_to_sec(s1.t_ns - t0_);  // from integer stamps: no accumulated round-off
  t_last_ = s1.t_ns;
}

Mat3 Preintegration::corrected_dR(const Vec3& bg) const { return dR_ * so3::exp(J_R_bg_ * (bg - bg_lin_)); }

Vec3 Preintegration::corrected_dv(const Vec3& bg, const Vec3& ba) const {
  return dv_ + J_v_bg_ * (bg - bg_lin_) + J_v_ba_ * (ba - ba_lin_);
}

Vec3 Preintegration::corrected_dp(const Vec3& bg, const Vec3& ba) const {
  return dp_ + J_p_bg_ * (bg - bg_lin_) + J_p_ba_ * (ba - ba_lin_);
}

void Preintegration::predict(const SE3& T_w_bi, const Vec3& v_wi, const Vec3& bg, const Vec3& ba, SE3* T_w_bj,
                             Vec3* v_wj) const {
  const Mat3 Ri = T_w_bi.rotation();
  const Vec3 g = noise_.gravity_w();
  const Vec3 p_j = T_w_bi.translation() + v_wi * dt_ + 0.5 * g * dt_ * dt_ + Ri * corrected_dp(bg, ba);
  if (v_wj) *v_wj = v_wi + g * dt_ + Ri * corrected_dv(bg, ba);
  if (T_w_bj) *T_w_bj = SE3(Mat3(Ri * corrected_dR(bg)), p_j);
}

Preintegration preintegrate(const std::vector<ImuSample>& stream, Timestamp t0, Timestamp t1, const Vec3& bg_lin,
                            const Vec3& ba_lin, const ImuNoise& noise) {
  Preintegration p(t0, bg_lin, ba_lin, noise);
  for (const auto& s : samples_between(stream, t0, t1)) p.add(s);
  return p;
}

}  // namespace vti::imu
