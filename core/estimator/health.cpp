#include "core/estimator/health.hpp"

#include <fmt/format.h>

namespace vti::estimator {

std::string HealthMonitor::update(const WindowSolveStats& st, const Vec3& bg, const Vec3& ba) {
  if (!o_.enabled) return {};
  if (imu_) {
    const double sg = (bg - bg0_).norm() / prior_.gyro_bias, sa = (ba - ba0_).norm() / prior_.accel_bias;
    if (sg > o_.max_bias_sigmas)
      return fmt::format("gyro bias estimate |{:.4f}| rad/s is {:.1f} prior sigmas off (vision contradicts the gyro)",
                         (bg - bg0_).norm(), sg);
    if (sa > o_.max_bias_sigmas)
      return fmt::format(
          "accel bias estimate |{:.3f}| m/s^2 is {:.1f} prior sigmas off (vision contradicts the accelerometer)",
          (ba - ba0_).norm(), sa);
  }
  std::string why;
  if (imu_ && st.imu_rotation_error_deg > o_.max_imu_rotation_error_deg)
    why = fmt::format("vision and gyro rotation disagree by {:.2f} deg over a keyframe interval", st.imu_rotation_error_deg);
  else if (imu_ && st.imu_position_error_m > o_.max_imu_position_error_m)
    why = fmt::format("vision and IMU position disagree by {:.3f} m over a keyframe interval", st.imu_position_error_m);
  else if (st.photometric_residuals > 0 &&
           st.inlier_residuals < o_.min_inlier_fraction * st.photometric_residuals)
    why = fmt::format("only {:.0f}% of the window's photometric residuals are inliers",
                      100.0 * st.inlier_residuals / st.photometric_residuals);
  recent_.push_back(!why.empty());
  while (static_cast<int>(recent_.size()) > o_.recent_keyframes) recent_.pop_front();
  int failed = 0;
  for (bool b : recent_) failed += b;
  if (failed >= o_.max_inconsistent_keyframes)
    return fmt::format("{} ({} of the last {} keyframes inconsistent)", why.empty() ? "window inconsistent" : why,
                       failed, recent_.size());
  return {};
}

}  // namespace vti::estimator
