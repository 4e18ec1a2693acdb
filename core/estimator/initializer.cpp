#include "core/estimator/initializer.hpp"

#include "core/imu/gravity_alignment.hpp"
#include "core/imu/preintegration.hpp"

namespace vti::estimator {

using init::InitState;

Initializer::Initializer(const StageContext& ctx, EstimatorStatus* status)
    : ctx_(ctx), status_(status), machine_(ctx.log) {}

void Initializer::fail(Timestamp t, const std::string& reason, const std::string& message) {
  machine_.transition(InitState::kFailed, t, reason);
  status_->init_failed = true;
  status_->message = message;
}

ReferencePtr Initializer::step(const PendingFramePtr& pf, Timestamp first_frame_t, KeyframeSink& backend) {
  const Timestamp t = pf->t_ns;
  ReferencePtr ref = backend.reference();
  if (!ref) {
    note_static_window(t);
    ref = start(pf, t, first_frame_t, backend);
  }
  if (!ref || !follow_reference(*ref, t, first_frame_t, backend)) return nullptr;
  return ref;
}

ReferencePtr Initializer::start(const PendingFramePtr& pf, Timestamp t, Timestamp first_frame_t,
                                KeyframeSink& backend) {
  if (probe_pending_) {
    if (ReferencePtr ref = check_prior_probe(t, backend)) return ref;
  }
  if (bootstrap_pending_) {
    if (backend.bootstrap_result() != BootstrapResult::kRejected) return nullptr;  // real time: still building
    retry_metric_start(t, backend);
  }
  if (ns_to_sec(t - first_frame_t) > ctx_.o.init.max_wait_s) {
    std::string message = fmt::format("initialisation failed: no usable start within {} s", ctx_.o.init.max_wait_s);
    if (!ctx_.rig.stereo())
      message += " (visual bootstrap: " + (bootstrap_note_.empty() ? std::string("never started") : bootstrap_note_) + ")";
    fail(t, "not initialised within init.max_wait_s", message);
    return nullptr;
  }
  if (ctx_.rig.stereo()) return stereo_start(pf, t, backend);
  // Cross-spectral: probe for a metric start from the priors while the monocular path runs.
  if (ctx_.rig.cross() && ctx_.o.priors.enabled && ctx_.o.sensors.use_imu)
    if (ReferencePtr ref = prior_probe(pf, t, backend)) return ref;
  if (!ctx_.o.sensors.use_imu) {
    // Without an IMU a monocular map has no metric scale to report.
    fail(t, "monocular without IMU is not supported",
         "monocular configuration without IMU: no metric scale (not supported)");
    return nullptr;
  }
  // Two-view bootstrap; once it has submitted its keyframes, wait for the window.
  if (machine_.state() != InitState::kImuInitialisation) mono_bootstrap(pf, t, backend);
  return nullptr;
}

void Initializer::retry_metric_start(Timestamp t, KeyframeSink& backend) {
  bootstrap_pending_ = false;
  status_->start = StartKind::kNone;
  backend.clear_bootstrap_result();
  machine_.transition(InitState::kWaitingForImu, t, "too few stereo matches; retrying");
}

imu::GravityAlignment Initializer::gravity_before(Timestamp t, bool* full) const {
  const Timestamp t0 = t - static_cast<Timestamp>(ctx_.o.init.gravity_window_s * 1e9);
  const auto slice = ctx_.imu.slice(t0, t);
  if (full) *full = !slice.empty() && slice.front().t_ns <= t0;
  return imu::estimate_gravity_alignment(slice, t0, t, ctx_.o.init.gravity);
}

bool Initializer::gravity_start(Timestamp t, StartState* s) const {
  *s = StartState{};
  s->why = "no IMU: identity start";
  if (!ctx_.o.sensors.use_imu) return true;
  const auto g = gravity_before(t);
  if (!g.valid) return false;
  if (!g.is_static && carried_start(t, s)) return true;
  s->T_w_b = SE3(g.R_w_b, Vec3::Zero());
  if (g.is_static) s->bg = g.gyro_mean;
  s->why = fmt::format("gravity from {} accel samples (static={}, direction std {:.2f} deg)", g.num_samples, g.is_static,
                       g.direction_std_rad * 180.0 / M_PI);
  return true;
}

void Initializer::note_static_window(Timestamp t) {
  if (!ctx_.o.sensors.use_imu || !(ctx_.o.init.static_attitude_carry_s > 0)) return;
  bool full = false;
  const auto g = gravity_before(t, &full);
  const bool still = full && g.valid && g.is_static;
  // The first full window of a rest: the static test is loose (a resting platform vibrates), so
  // the windows that follow may already hold the gentle start of the motion.
  if (still && !in_rest_) static_anchor_ = {t, g.R_w_b, g.gyro_mean, g.accel_mean};
  in_rest_ = still;
}

bool Initializer::carried_start(Timestamp t, StartState* s) const {
  const StaticAnchor& a = static_anchor_;
  if (a.t_ns < 0 || t <= a.t_ns || ns_to_sec(t - a.t_ns) > ctx_.o.init.static_attitude_carry_s) return false;
  if (ctx_.imu.longest_gap(a.t_ns, t) > static_cast<Timestamp>(ctx_.o.health.max_imu_gap_s * 1e9)) return false;
  const auto pre = imu::preintegrate(ctx_.imu.slice(a.t_ns, t), a.t_ns, t, a.bg, Vec3::Zero(), ctx_.rig.noise);
  s->T_w_b = SE3(a.R_w_b * pre.dR(), Vec3::Zero());
  // At rest the accelerometer read gravity plus its bias; taking that reading as gravity cancels
  // the bias for as long as the attitude stays near the anchor's.
  const Vec3 g_w = -(a.R_w_b * a.accel_mean);
  s->v_w = a.R_w_b * pre.dv() + g_w * pre.dt();
  s->bg = a.bg;
  s->why = fmt::format("attitude, velocity and gyro bias carried {:.2f} s by the IMU from rest at t={} (|v| {:.2f} m/s)",
                       ns_to_sec(t - a.t_ns), format_seconds(a.t_ns), s->v_w.norm());
  return true;
}

void Initializer::submit_first_keyframe(const PendingFramePtr& pf, const StartState& s, KeyframeSink& backend) {
  KeyframeJob job;
  job.frame = pf;
  job.T_w_b = s.T_w_b;
  job.v_w = s.v_w;
  job.bootstrap = true;
  job.bg = s.bg;
  backend.clear_bootstrap_result();
  backend.submit(std::move(job));
}

ReferencePtr Initializer::stereo_start(const PendingFramePtr& pf, Timestamp t, KeyframeSink& backend) {
  if (!pf->stereo_usable()) return nullptr;
  StartState s;
  if (!gravity_start(t, &s)) return nullptr;
  machine_.transition(InitState::kStereoBootstrap, t, s.why);
  status_->start = StartKind::kStereo;
  bootstrap_pending_ = true;
  submit_first_keyframe(pf, s, backend);
  if (ctx_.mode != Mode::kBlocking) return nullptr;  // real time: the window thread builds it
  if (backend.bootstrap_result() != BootstrapResult::kAccepted) {
    retry_metric_start(t, backend);
    return nullptr;
  }
  return backend.reference();
}

bool Initializer::follow_reference(const Reference& ref, Timestamp t, Timestamp first_frame_t,
                                   const KeyframeSink& backend) {
  if (machine_.state() == InitState::kStereoBootstrap || machine_.state() == InitState::kPriorBootstrap) {
    bootstrap_pending_ = false;
    machine_.transition(InitState::kVisualInertialRefinement, t,
                        fmt::format("first keyframe with metric {} depth ({} points)",
                                    machine_.state() == InitState::kStereoBootstrap ? "stereo" : "prior",
                                    ref.tracking->num_points()));
  }
  const int refinement = ctx_.o.init.refinement_keyframes;
  if (status_->start == StartKind::kStereo || status_->start == StartKind::kPriors) {
    if (machine_.state() == InitState::kVisualInertialRefinement && ref.kf_id + 1 >= refinement)
      machine_.transition(InitState::kRunning, t, fmt::format("{} keyframes of visual-inertial refinement", ref.kf_id + 1));
    return true;
  }
  if (ref.epoch > 0 && machine_.state() == InitState::kImuInitialisation) {
    machine_.transition(InitState::kVisualInertialRefinement, t, "IMU initialised: " + backend.imu_init_message());
    init_kf_id_ = ref.kf_id;
  }
  if (machine_.state() == InitState::kVisualInertialRefinement && ref.kf_id - init_kf_id_ >= refinement)
    machine_.transition(InitState::kRunning, t,
                        fmt::format("{} keyframes of visual-inertial refinement", ref.kf_id - init_kf_id_));
  if (!machine_.initialised() && ns_to_sec(t - first_frame_t) > ctx_.o.init.max_wait_s) {
    std::string last = backend.imu_init_message();
    if (last.empty()) last = "no attempt (too few keyframes)";
    fail(t, "IMU initialisation did not succeed within init.max_wait_s",
         fmt::format("initialisation failed: the IMU initialisation did not succeed within {} s (last: {})",
                     ctx_.o.init.max_wait_s, last));
    return false;
  }
  return true;
}

std::string Initializer::unfinished_reason(const KeyframeSink& backend) const {
  if (machine_.initialised()) return {};
  const std::string last = backend.imu_init_message();
  return fmt::format("not initialised by the end of the input (state {}{})", init::to_string(machine_.state()),
                     last.empty() ? "" : "; last IMU initialisation attempt: " + last);
}

}  // namespace vti::estimator
