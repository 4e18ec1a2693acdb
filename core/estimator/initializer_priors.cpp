// The Initializer's cross-spectral probes: a frame pair whose RGB-TIR matches give enough metric
// priors becomes the first keyframe at once, as a stereo pair would, instead of waiting for the
// monocular path's IMU initialisation.
#include "core/estimator/initializer.hpp"

namespace vti::estimator {

using init::InitState;

ReferencePtr Initializer::prior_probe(const PendingFramePtr& pf, Timestamp t, KeyframeSink& backend) {
  const InitState s = machine_.state();
  if (s != InitState::kWaitingForImu && s != InitState::kVisualBootstrap) return nullptr;
  if (probe_pending_ || !pf->stereo_usable()) return nullptr;
  if (last_probe_t_ >= 0 && ns_to_sec(t - last_probe_t_) < ctx_.o.init.prior_probe_interval_s) return nullptr;
  StartState start;
  if (!gravity_start(t, &start)) return nullptr;
  last_probe_t_ = t;
  probe_note_ = start.why;
  probe_pending_ = true;
  submit_first_keyframe(pf, start, backend);
  return check_prior_probe(t, backend);
}

ReferencePtr Initializer::check_prior_probe(Timestamp t, KeyframeSink& backend) {
  const BootstrapResult r = backend.bootstrap_result();
  if (r == BootstrapResult::kNone) return nullptr;  // real time: the backend is still matching
  probe_pending_ = false;
  backend.clear_bootstrap_result();
  if (r != BootstrapResult::kAccepted) return nullptr;
  vbs_.reset();  // the monocular path is abandoned
  machine_.transition(InitState::kPriorBootstrap, t, probe_note_);
  status_->start = StartKind::kPriors;
  return backend.reference();
}

}  // namespace vti::estimator
