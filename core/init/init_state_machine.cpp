#include "core/init/init_state_machine.hpp"

#include "core/common/error.hpp"

namespace vti::init {

const char* to_string(InitState s) {
  switch (s) {
    case InitState::kWaitingForImu: return "waiting_for_imu";
    case InitState::kStereoBootstrap: return "stereo_bootstrap";
    case InitState::kPriorBootstrap: return "prior_bootstrap";
    case InitState::kVisualBootstrap: return "visual_bootstrap";
    case InitState::kImuInitialisation: return "imu_initialisation";
    case InitState::kVisualInertialRefinement: return "visual_inertial_refinement";
    case InitState::kRunning: return "running";
    case InitState::kFailed: return "failed";
  }
  return "?";
}

bool InitStateMachine::allowed(InitState from, InitState to) {
  using S = InitState;
  if (to == S::kFailed) return from != S::kFailed;
  switch (from) {
    case S::kWaitingForImu:
      return to == S::kStereoBootstrap || to == S::kPriorBootstrap || to == S::kVisualBootstrap;
    case S::kStereoBootstrap:
    case S::kPriorBootstrap: return to == S::kVisualInertialRefinement || to == S::kWaitingForImu;
    case S::kVisualBootstrap:
      return to == S::kImuInitialisation || to == S::kWaitingForImu || to == S::kPriorBootstrap;
    case S::kImuInitialisation:
      return to == S::kVisualInertialRefinement || to == S::kVisualBootstrap;
    case S::kVisualInertialRefinement: return to == S::kRunning;
    case S::kRunning: return false;
    case S::kFailed: return false;
  }
  return false;
}

void InitStateMachine::transition(InitState to, Timestamp t_ns, const std::string& reason) {
  if (to == state_) return;
  require(allowed(state_, to), std::string("illegal init transition ") + to_string(state_) + " -> " + to_string(to));
  history_.push_back({t_ns, state_, to, reason});
  if (log_) log_->info("init: {} -> {} at t={} ({})", to_string(state_), to_string(to), format_seconds(t_ns), reason);
  state_ = to;
  if (initialised() && initialised_at_ < 0) initialised_at_ = t_ns;
}

}  // namespace vti::init
