#pragma once
// Gravity direction from the accelerometer during a static start: a resting IMU measures the
// specific force -g expressed in the body frame, i.e. a vector pointing "up".
#include <vector>

#include "core/common/time.hpp"
#include "core/geometry/lie.hpp"
#include "core/io/types.hpp"

namespace vti::imu {

struct GravityAlignmentOptions {
  /// Static when the spread of accel and gyro about their means stays under these. The gyro
  /// mean itself is not tested: it is the (unknown, up to ~0.1 rad/s) gyro bias.
  /// Loose enough for motor vibration on a resting platform: EuRoC V1_01's MAV at rest with its
  /// rotors running shows 0.74 m/s^2 and 0.05 rad/s; walking or driving exceeds both.
  double max_accel_std = 1.0;    ///< m/s^2, std of the accel samples about their mean
  double max_gyro_std = 0.1;     ///< rad/s, std of the gyro samples about their mean
  template <class V>
  void visit(V& v) {
    v.field("max_accel_std", max_accel_std, "static test: std of accel about its mean [m/s^2]", 0.0, 100.0);
    v.field("max_gyro_std", max_gyro_std, "static test: std of gyro about its mean [rad/s]", 0.0, 100.0);
  }
};

struct GravityAlignment {
  Mat3 R_w_b = Mat3::Identity();  ///< rotation with R_w_b * accel_mean parallel to +z; yaw = 0
  Vec3 accel_mean = Vec3::Zero();
  Vec3 gyro_mean = Vec3::Zero();  ///< a gyro bias estimate when static
  double accel_norm = 0;          ///< |accel_mean|, ~ |g| when static
  double accel_std = 0;           ///< std of the accel samples about the mean [m/s^2] (norm of per-axis std)
  double gyro_norm_mean = 0;      ///< mean |w|
  double gyro_std = 0;            ///< std of the gyro samples about the mean (norm of per-axis std)
  /// Angle std [rad] of the gravity direction: accel_std / (|a| sqrt(N)). Smaller is better.
  double direction_std_rad = 0;
  size_t num_samples = 0;
  bool is_static = false;         ///< passes GravityAlignmentOptions
  bool valid = false;             ///< enough samples and a non-degenerate mean
};

/// Uses the samples with t0 <= t <= t1.
GravityAlignment estimate_gravity_alignment(const std::vector<ImuSample>& stream, Timestamp t0, Timestamp t1,
                                            const GravityAlignmentOptions& opt = {});

/// The rotation with the smallest angle that maps body vector `up_b` onto world +z (yaw left at 0
/// in the sense of a minimal rotation).
Mat3 rotation_aligning_to_z(const Vec3& up_b);

}  // namespace vti::imu
