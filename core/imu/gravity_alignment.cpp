#include "core/imu/gravity_alignment.hpp"

#include <cmath>

namespace vti::imu {

Mat3 rotation_aligning_to_z(const Vec3& up_b) {
  return Quat::FromTwoVectors(up_b.normalized(), Vec3::UnitZ()).toRotationMatrix();
}

GravityAlignment estimate_gravity_alignment(const std::vector<ImuSample>& stream, Timestamp t0, Timestamp t1,
                                            const GravityAlignmentOptions& opt) {
  GravityAlignment out;
  Vec3 sum_a = Vec3::Zero(), sum_w = Vec3::Zero();
  double sum_wn = 0;
  size_t n = 0;
  for (const auto& s : stream) {
    if (s.t_ns < t0 || s.t_ns > t1) continue;
    sum_a += s.accel;
    sum_w += s.gyro;
    sum_wn += s.gyro.norm();
    ++n;
  }
  out.num_samples = n;
  if (n < 2) return out;
  out.accel_mean = sum_a / double(n);
  out.gyro_mean = sum_w / double(n);
  out.gyro_norm_mean = sum_wn / double(n);
  Vec3 var = Vec3::Zero(), var_w = Vec3::Zero();
  for (const auto& s : stream) {
    if (s.t_ns < t0 || s.t_ns > t1) continue;
    var += (s.accel - out.accel_mean).cwiseAbs2();
    var_w += (s.gyro - out.gyro_mean).cwiseAbs2();
  }
  var /= double(n - 1);
  var_w /= double(n - 1);
  out.accel_std = std::sqrt(var.sum());
  out.gyro_std = std::sqrt(var_w.sum());
  out.accel_norm = out.accel_mean.norm();
  if (out.accel_norm < 1e-6) return out;
  // Only the component across the mean direction tilts it; approximate it by the full spread.
  out.direction_std_rad = out.accel_std / (out.accel_norm * std::sqrt(double(n)));
  out.R_w_b = rotation_aligning_to_z(out.accel_mean);
  out.valid = true;
  out.is_static = out.accel_std <= opt.max_accel_std && out.gyro_std <= opt.max_gyro_std;
  return out;
}

}  // namespace vti::imu
