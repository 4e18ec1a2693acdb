#pragma once
// IMU initialisation for the monocular case (DM-VIO-like; linear steps as in VINS-Mono and
// ORB-SLAM3's inertial-only optimisation): the visual keyframe poses are fixed and known only up to
// scale; solve the metric scale, the gravity direction, the keyframe velocities and the gyro and
// accel biases from the preintegrated IMU between consecutive keyframes.
//
// Steps:
// 1. Gyro bias from the relative rotations (Gauss-Newton on r = Log(dR(bg)^T R_bi^T R_bj)).
// 2. Re-integrate with that bias, then one linear least-squares system in
//    x = [v_0 .. v_{n-1} (body frames), g_v (3, in the visual frame), s]
//    from the velocity and position constraints.
// 3. Refinement: gravity on the sphere of radius |g| (2-DoF tangent update), accel bias added, and
//    the scale, velocities re-solved (Gauss-Newton, a few iterations).
// 4. Success when the scale is positive and its standard deviation (from the normal equations,
//    whitened with the preintegration covariance) relative to the scale is small.
// The result gives R_w_v, the rotation that takes the visual frame to a gravity-aligned world.
#include <vector>

#include "core/geometry/lie.hpp"
#include "core/imu/preintegration.hpp"

namespace vti::imu {

struct ImuInitializerOptions {
  int gyro_bias_iterations = 5;
  int refine_iterations = 4;
  /// Success needs sigma_scale / scale under this (DM-VIO uses an absolute threshold on its
  /// log-scale variance; a relative one is scale-invariant for the visual map).
  double max_relative_scale_std = 0.05;
  double max_gyro_bias = 0.2;     ///< rad/s, larger estimates are rejected as implausible
  double max_accel_bias = 1.0;    ///< m/s^2
  int min_keyframes = 5;
  /// Success also needs the whitened RMS of the final system below this: visual poses that the
  /// preintegrated IMU cannot explain give a scale that looks certain but is not. (Quick DAY-OUT
  /// mono initialises at 6.5; a smoke-profile 320x256 start gave 54 with a 0.35 m/s^2 accel
  /// bias, true 0.06, and 8% ATE.)
  double max_rms_residual = 20.0;
  /// Prior (std) pulling the accel bias to zero in the refinement; the bias is weakly observable:
  /// with little rotation its horizontal part trades against the gravity tilt. 0.1 m/s^2 is the
  /// window's own bias prior (first_state_prior.accel_bias); 0.5 let quick DAY-OUT mono absorb
  /// 0.65 m/s^2 (true 0.06) into the bias, which the health check then declared TF.
  double accel_bias_prior_std = 0.1;
  template <class V>
  void visit(V& v) {
    v.field("gyro_bias_iterations", gyro_bias_iterations, "Gauss-Newton iterations for the gyro bias", 1, 50);
    v.field("refine_iterations", refine_iterations, "gravity/scale/accel-bias refinement iterations", 0, 50);
    v.field("max_relative_scale_std", max_relative_scale_std, "success: sigma_s / s below this", 0.0, 1.0);
    v.field("max_gyro_bias", max_gyro_bias, "reject gyro bias estimates above this [rad/s]", 0.0, 10.0);
    v.field("max_accel_bias", max_accel_bias, "reject accel bias estimates above this [m/s^2]", 0.0, 100.0);
    v.field("min_keyframes", min_keyframes, "keyframes needed before trying", 3, 1000);
    v.field("max_rms_residual", max_rms_residual, "success: whitened RMS of the final system below this", 0.0, 1e9);
    v.field("accel_bias_prior_std", accel_bias_prior_std, "prior std on the accel bias [m/s^2]", 1e-6, 100.0);
  }
};

/// One visual keyframe: its camera pose in the visual frame, up to scale.
struct VisualKeyframe {
  Timestamp t_ns = 0;
  SE3 T_v_c;  ///< camera in the (arbitrary, unscaled) visual frame
};

struct ImuInitResult {
  bool success = false;
  std::string message;      ///< why it failed, or a summary
  double scale = 0;         ///< metric = scale * visual
  double scale_std = 0;     ///< 1-sigma of the scale
  Mat3 R_w_v = Mat3::Identity();  ///< visual frame -> gravity-aligned world (z up); yaw of v kept
  Vec3 gravity_v = Vec3::Zero();  ///< gravity in the visual frame (|g|)
  Vec3 gyro_bias = Vec3::Zero();
  Vec3 accel_bias = Vec3::Zero();
  std::vector<Vec3> velocities_w;  ///< body velocity per keyframe in the world frame (metric)
  std::vector<SE3> T_w_b;          ///< metric body poses per keyframe in the world frame
  double rms_residual = 0;         ///< whitened RMS of the final linear system
};

/// A body pose of the up-to-scale visual frame in the metric, gravity-aligned world of `r`-like
/// results (R_w_v, scale): the camera's centre scales, its orientation rotates, the rig stays rigid.
SE3 metric_body_pose(const SE3& T_v_b, const SE3& T_b_c, const Mat3& R_w_v, double scale);

/// `keyframes` in time order; `preint[k]` integrates keyframe k to k+1 (size n-1), with any
/// linearisation bias (they are re-integrated internally with the estimated biases).
ImuInitResult initialize_imu(const std::vector<VisualKeyframe>& keyframes, const std::vector<Preintegration>& preint,
                             const SE3& T_b_c, const ImuInitializerOptions& opt = {});

/// Step 1 alone: the gyro bias that best explains the relative body rotations R_bi^T R_bj.
Vec3 estimate_gyro_bias(const std::vector<Mat3>& R_v_b, const std::vector<Preintegration>& preint, int iterations);

}  // namespace vti::imu
