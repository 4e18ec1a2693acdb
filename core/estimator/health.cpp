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
    if (st.imu_rotation_error_deg > o_.max_imu_rotation_error_deg) {
      if (++rotation_strikes_ >= o_.max_inconsistent_keyframes)
        return fmt::format("vision and gyro rotation disagree by {:.2f} deg over a keyframe interval ({} in a row)",
                           st.imu_rotation_error_deg, rotation_strikes_);
    } else {
      rotation_strikes_ = 0;
    }
  }
  if (st.photometric_residuals > 0) {
    const double f = static_cast<double>(st.inlier_residuals) / st.photometric_residuals;
    if (f < o_.min_inlier_fraction) {
      if (++support_strikes_ >= o_.max_inconsistent_keyframes)
        return fmt::format("only {:.0f}% of the window's photometric residuals are inliers ({} keyframes in a row)",
                           100.0 * f, support_strikes_);
    } else {
      support_strikes_ = 0;
    }
  }
  return {};
}

}  // namespace vti::estimator
