#pragma once
// Initialisation as an explicit state machine. Every transition is logged with its time and
// reason, and kept in a history that the run's status and log report.
//
// Stereo:  kWaitingForImu -> kStereoBootstrap (gravity from the accelerometer, first keyframe's
//          metric depth from the stereo pair) -> kVisualInertialRefinement (the window refines
//          velocity, biases and gravity through the IMU factors) -> kRunning.
// Cross-spectral: the mono path, or, when a frame pair gives enough RGB-TIR priors before the
//          mono path's IMU initialisation starts, kWaitingForImu | kVisualBootstrap ->
//          kPriorBootstrap (gravity from the accelerometer, the first keyframe's metric depth from
//          the priors) -> kVisualInertialRefinement -> kRunning.
// Mono:    kWaitingForImu -> kVisualBootstrap (up-to-scale visual map from traced points) ->
//          kImuInitialisation (scale, gravity, velocities, biases from imu::initialize_imu) ->
//          kVisualInertialRefinement -> kRunning.
// Any state can go to kFailed (never initialised: the run is IF).
#include <string>
#include <vector>

#include "core/common/log.hpp"
#include "core/common/time.hpp"

namespace vti::init {

enum class InitState {
  kWaitingForImu,
  kStereoBootstrap,
  kPriorBootstrap,
  kVisualBootstrap,
  kImuInitialisation,
  kVisualInertialRefinement,
  kRunning,
  kFailed,
};

const char* to_string(InitState s);

struct InitTransition {
  Timestamp t_ns = 0;
  InitState from = InitState::kWaitingForImu, to = InitState::kWaitingForImu;
  std::string reason;
};

class InitStateMachine {
 public:
  explicit InitStateMachine(Logger* log = nullptr) : log_(log) {}
  InitState state() const { return state_; }
  /// Moves to `to`; illegal transitions throw vti::Error (a logic bug, not bad input).
  void transition(InitState to, Timestamp t_ns, const std::string& reason);
  /// True once the estimator produces metric, gravity-aligned poses.
  bool initialised() const {
    return state_ == InitState::kVisualInertialRefinement || state_ == InitState::kRunning;
  }
  /// Stamp of the first transition into an initialised state, or -1.
  Timestamp initialised_at() const { return initialised_at_; }
  const std::vector<InitTransition>& history() const { return history_; }
  /// Whether the machine allows from -> to.
  static bool allowed(InitState from, InitState to);

 private:
  Logger* log_;
  InitState state_ = InitState::kWaitingForImu;
  Timestamp initialised_at_ = -1;
  std::vector<InitTransition> history_;
};

}  // namespace vti::init
