#pragma once
// Consistency checks on the window solution that turn "finishes with garbage" into an honest TF.
// The window fuses vision and IMU; when vision is wrong (thermal fixed-pattern noise, wrong stereo
// depths, a wrong tracking minimum) the solve stays finite but the states become physically
// implausible or contradict the gyro, which is far more precise over one keyframe interval than
// any visual rotation error we accept. The tests, after every window solve:
// - biases: an estimate beyond `max_bias_sigmas` standard deviations of its prior
//   (window.first_state_prior) is not an IMU property but vision error absorbed by the bias;
// - IMU agreement: the newest keyframe interval's rotation disagrees with the bias-corrected
//   gyro by more than `max_imu_rotation_error_deg`, or its position with the preintegrated
//   accelerometer by more than `max_imu_position_error_m` (healthy smoke runs stay under 0.11 deg
//   and 0.03 m);
// - support: fewer than `min_inlier_fraction` of the window's photometric residuals survive the
//   outlier rejection.
// A keyframe failing either of the last two counts once; `max_inconsistent_keyframes` of them among
// the last `recent_keyframes` end the track (one bad keyframe is tolerated, a pattern is not).
#include <deque>
#include <string>

#include "core/backend/state_prior_factor.hpp"
#include "core/estimator/health_options.hpp"
#include "core/estimator/window.hpp"

namespace vti::estimator {

class HealthMonitor {
 public:
  HealthMonitor(const HealthOptions& o, const backend::StatePriorSigmas& prior, bool use_imu)
      : o_(o), prior_(prior), imu_(use_imu) {}
  /// The bias values the prior was centred on (the first keyframe's initial state).
  void set_bias_prior(const Vec3& bg0, const Vec3& ba0) {
    bg0_ = bg0;
    ba0_ = ba0;
  }
  /// Feeds one window solve and the newest keyframe's biases. Returns an empty string while
  /// consistent, else why the estimate is no longer trustworthy.
  std::string update(const WindowSolveStats& st, const Vec3& bg, const Vec3& ba);

 private:
  HealthOptions o_;
  backend::StatePriorSigmas prior_;
  bool imu_;
  Vec3 bg0_ = Vec3::Zero(), ba0_ = Vec3::Zero();
  std::deque<bool> recent_;  ///< per recent keyframe: failed a counted test
};

}  // namespace vti::estimator
