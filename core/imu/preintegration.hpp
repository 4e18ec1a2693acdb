#pragma once
// On-manifold IMU preintegration (Forster et al., "On-Manifold Preintegration for Real-Time
// Visual-Inertial Odometry", 2015/2017), with the bias Jacobians, the 9x9 covariance and
// first-order bias correction.
//
// Conventions:
// - body = IMU frame; measurements are w_RS_S (rad/s) and a_RS_S (specific force, m/s^2);
//   true = measured - bias - noise.
// - Between keyframes i and j the preintegrated quantities are
//     dR = R_i^T R_j,  dv = R_i^T (v_j - v_i - g dt),  dp = R_i^T (p_j - p_i - v_i dt - 1/2 g dt^2)
//   with g = (0, 0, -|g|) in the world.
// - Error state ordered [dphi, dv, dp] (rotation error on the right: dR_true = dR Exp(dphi)),
//   the same order as the ImuFactor residual.
// - Bias Jacobians (right convention): dR(bg + e) ~= dR(bg) Exp(J_R_bg e),
//   dv(bg + e_g, ba + e_a) ~= dv + J_v_bg e_g + J_v_ba e_a, likewise dp.
//
// Integration scheme: samples are points in time; between consecutive samples k, k+1 the gyro is
// the mean of both (midpoint) and the acceleration is the trapezoid of the two rotated samples.
// This is second-order accurate (VINS-Mono's midpoint rule), so noise-free synthetic motion is
// reproduced to ~1e-6 over seconds at 200 Hz. The Jacobians and covariance are the exact
// linearisation of this same discrete scheme, so they agree with numeric re-integration.
#include <memory>
#include <vector>

#include "core/common/time.hpp"
#include "core/geometry/calibration.hpp"
#include "core/geometry/lie.hpp"
#include "core/io/types.hpp"

namespace vti::imu {

using Mat9 = Eigen::Matrix<double, 9, 9>;
using Vec9 = Eigen::Matrix<double, 9, 1>;

/// Continuous-time noise model in Kalibr units.
struct ImuNoise {
  double gyro_noise_density = 1.6968e-4;   ///< sigma_g, rad/s/sqrt(Hz)
  double accel_noise_density = 2.0e-3;     ///< sigma_a, m/s^2/sqrt(Hz)
  double gyro_random_walk = 1.9393e-5;     ///< sigma_bg, rad/s^2/sqrt(Hz)
  double accel_random_walk = 3.0e-3;       ///< sigma_ba, m/s^3/sqrt(Hz)
  double gravity_magnitude = 9.81;         ///< |g| in m/s^2

  static ImuNoise from_calibration(const ImuCalibration& c);
  Vec3 gravity_w() const { return Vec3(0, 0, -gravity_magnitude); }
};

/// When the current bias estimate has drifted this far from the linearisation bias, first-order
/// correction is no longer trusted and the measurements are re-integrated.
struct PreintegrationOptions {
  double repropagate_gyro_bias = 0.01;   ///< rad/s
  double repropagate_accel_bias = 0.2;   ///< m/s^2
  /// Noise scale on top of the calibration, as estimators commonly inflate Kalibr values.
  double noise_scale = 1.0;

  template <class V>
  void visit(V& v) {
    v.field("repropagate_gyro_bias", repropagate_gyro_bias,
            "re-integrate when |b_g - b_g_lin| exceeds this [rad/s]", 0.0, 10.0);
    v.field("repropagate_accel_bias", repropagate_accel_bias,
            "re-integrate when |b_a - b_a_lin| exceeds this [m/s^2]", 0.0, 100.0);
    v.field("noise_scale", noise_scale, "multiplier on the Kalibr noise densities", 0.01, 100.0);
  }
};

class Preintegration {
 public:
  /// Starts an empty integration at time t0 with the linearisation biases.
  Preintegration(Timestamp t0, const Vec3& bg_lin, const Vec3& ba_lin, const ImuNoise& noise);

  /// Appends a sample. The first sample must be at t0 (see preintegrate()); each next sample
  /// integrates the interval from the previous one. Samples must have increasing stamps.
  void add(const ImuSample& s);

  /// Re-integrates every stored sample about new linearisation biases.
  void repropagate(const Vec3& bg_lin, const Vec3& ba_lin);
  /// True when (bg, ba) is too far from the linearisation point for first-order correction.
  bool needs_repropagation(const Vec3& bg, const Vec3& ba, const PreintegrationOptions& opt) const;

  Timestamp t_start() const { return t0_; }
  Timestamp t_end() const { return t_last_; }
  double dt() const { return dt_; }
  size_t num_samples() const { return samples_.size(); }
  const std::vector<ImuSample>& samples() const { return samples_; }

  const Mat3& dR() const { return dR_; }
  const Vec3& dv() const { return dv_; }
  const Vec3& dp() const { return dp_; }
  const Mat3& J_R_bg() const { return J_R_bg_; }
  const Mat3& J_v_bg() const { return J_v_bg_; }
  const Mat3& J_v_ba() const { return J_v_ba_; }
  const Mat3& J_p_bg() const { return J_p_bg_; }
  const Mat3& J_p_ba() const { return J_p_ba_; }
  /// Covariance of [dphi, dv, dp] from the white measurement noise (not the bias random walk),
  /// times the inflation factor.
  Mat9 covariance() const { return cov_scale_ * cov_; }
  /// Scales the covariance by f (kept through repropagation): an interval whose IMU factor must
  /// count for less than its white noise says, such as a long gap without images.
  void inflate_covariance(double f) { cov_scale_ *= f; }
  double covariance_scale() const { return cov_scale_; }
  const Vec3& bg_lin() const { return bg_lin_; }
  const Vec3& ba_lin() const { return ba_lin_; }
  const ImuNoise& noise() const { return noise_; }

  /// First-order bias-corrected quantities for biases (bg, ba).
  Mat3 corrected_dR(const Vec3& bg) const;
  Vec3 corrected_dv(const Vec3& bg, const Vec3& ba) const;
  Vec3 corrected_dp(const Vec3& bg, const Vec3& ba) const;

  /// Predicts state j from state i with biases (bg, ba) (first-order corrected).
  void predict(const SE3& T_w_bi, const Vec3& v_wi, const Vec3& bg, const Vec3& ba, SE3* T_w_bj,
               Vec3* v_wj) const;

 private:
  void reset();
  void integrate_step(const ImuSample& s0, const ImuSample& s1);

  Timestamp t0_;
  Timestamp t_last_;
  Vec3 bg_lin_, ba_lin_;
  ImuNoise noise_;
  std::vector<ImuSample> samples_;

  double dt_ = 0;
  Mat3 dR_;
  Vec3 dv_, dp_;
  Mat3 J_R_bg_, J_v_bg_, J_v_ba_, J_p_bg_, J_p_ba_;
  Mat9 cov_;
  double cov_scale_ = 1.0;
};

/// Preintegrates [t0, t1] from a time-ordered sample stream. Samples at t0 and t1 are linearly
/// interpolated from their neighbours when no sample falls exactly there, so the interval starts
/// and ends exactly at the image stamps. Throws vti::Error if the stream does not cover [t0, t1].
Preintegration preintegrate(const std::vector<ImuSample>& stream, Timestamp t0, Timestamp t1,
                            const Vec3& bg_lin, const Vec3& ba_lin, const ImuNoise& noise);

}  // namespace vti::imu
