#pragma once
// Settings of the window consistency checks (health.hpp explains each test).
namespace vti::estimator {

struct HealthOptions {
  bool enabled = true;
  double max_bias_sigmas = 5.0;             ///< bias estimate vs its prior, in prior sigmas
  double max_imu_rotation_error_deg = 0.5;  ///< vision vs gyro rotation over one keyframe interval
  double max_imu_position_error_m = 0.1;    ///< vision vs preintegrated position over one interval
  double min_inlier_fraction = 0.5;         ///< of the window's photometric residuals
  int max_inconsistent_keyframes = 2;       ///< failing keyframes among the last `recent_keyframes` before TF
  int recent_keyframes = 7;                 ///< keyframes over which failures are counted
  double max_imu_gap_s = 0.1;               ///< longest IMU outage between two frames before TF
  template <class V>
  void visit(V& v) {
    v.field("enabled", enabled, "declare TF when the window solution is inconsistent");
    v.field("max_bias_sigmas", max_bias_sigmas, "TF when a bias estimate leaves its prior by this many sigmas", 0.5, 1e6);
    v.field("max_imu_rotation_error_deg", max_imu_rotation_error_deg,
            "vision vs gyro rotation disagreement over one keyframe interval [deg]", 0.001, 180.0);
    v.field("max_imu_position_error_m", max_imu_position_error_m,
            "vision vs preintegrated IMU position disagreement over one keyframe interval [m]", 0.0001, 1000.0);
    v.field("min_inlier_fraction", min_inlier_fraction, "share of photometric residuals kept by the outlier test",
            0.0, 1.0);
    v.field("max_inconsistent_keyframes", max_inconsistent_keyframes,
            "inconsistent keyframes (IMU disagreement, lost support) among the recent ones before TF", 1, 1000);
    v.field("recent_keyframes", recent_keyframes, "how many recent keyframes the failures are counted over", 1, 1000);
    v.field("max_imu_gap_s", max_imu_gap_s,
            "TF when the IMU stream has no sample for this long between two frames: no inertial constraint "
            "spans such a hole [s]",
            0.001, 1e6);
  }
};

}  // namespace vti::estimator
