#include "core/estimator/estimator.hpp"

#include <utility>

namespace vti::estimator {

namespace {
// Blocking mode promises bit-identical output: no wall-clock limit may cut a solve short.
EstimatorOptions effective_options(EstimatorOptions o, Mode mode) {
  if (mode == Mode::kBlocking) o.window.max_solver_time_s = 1e6;
  return o;
}

// Cross-spectral with priors: the host RGB camera and its TIR partner, rectified for the matcher.
std::shared_ptr<const matching::PairGeometry> pair_geometry(const Calibration& calib, const Rig& rig,
                                                            const PriorOptions& o) {
  if (!rig.cross() || !o.enabled) return nullptr;
  matching::MatchingOptions m = o.matching;
  m.tir_camera = rig.cams[1].label;  // the rig's own pair, whatever priors.matching names
  return std::make_shared<const matching::PairGeometry>(matching::make_pair_geometry(calib, m, rig.cams[0].label));
}
}  // namespace

Estimator::Estimator(const Calibration& calib, const EstimatorOptions& options, Mode mode, Logger* log,
                     LatencyRegistry* latency)
    : o_(effective_options(options, mode)),
      mode_(mode),
      log_(log ? log : &Logger::silent()),
      rig_(make_rig(calib, o_.sensors, o_.intensity, o_.preintegration.noise_scale, o_.cross.tir_residuals)),
      ctx_{rig_, o_, mode_, imu_, log_, latency, pair_geometry(calib, rig_, o_.priors)},
      init_(ctx_, &status_),
      frontend_(ctx_, &status_),
      backend_(std::make_unique<Backend>(ctx_)) {}

Estimator::~Estimator() { backend_.reset(); }

bool Estimator::check_health(Timestamp t) {
  if (backend_->corrupt()) {
    frontend_.mark_lost(t, "the window solve produced a non-finite state");
    return true;
  }
  if (frontend_.frozen_run() > o_.tracking.max_frozen_frames) {
    frontend_.mark_lost(t, fmt::format("a camera repeated the same image in {} consecutive frames (stuck stream)",
                                       frontend_.frozen_run()));
    return true;
  }
  const std::string why = backend_->inconsistency();
  if (!why.empty()) {
    frontend_.mark_lost(t, why);
    return true;
  }
  return false;
}

bool Estimator::check_imu_gap(Timestamp t) {
  const Timestamp t_prev = std::exchange(last_frame_t_, t);
  if (!o_.sensors.use_imu || t_prev < 0) return false;
  const double gap_s = ns_to_sec(imu_.longest_gap(t_prev, t));
  if (gap_s <= o_.health.max_imu_gap_s) return false;
  // The data's fault, not a defect: no preintegration spans the hole, so the track ends honestly.
  frontend_.mark_lost(t, fmt::format("the IMU stream has no sample for {:.3f} s (health.max_imu_gap_s {})", gap_s,
                                     o_.health.max_imu_gap_s));
  return true;
}

FrameEstimate Estimator::add_frame(const FrameSet& fs) {
  FrameEstimate est;
  est.t_ns = fs.t_ns;
  ++status_.frames;
  const PendingFramePtr pf = frontend_.preprocess(fs);
  if (check_imu_gap(fs.t_ns)) return est;
  if (status_.tracking_lost || init_.failed() || check_health(fs.t_ns)) return est;
  const ReferencePtr ref = init_.step(pf, frontend_.first_frame_t(), *backend_);
  if (!ref) return est;
  est = frontend_.track(pf, *ref, *backend_);
  // Mono: poses before the IMU initialisation are up to scale and not output.
  if (!init_.initialised()) est.valid = false;
  return est;
}

std::vector<StampedPose> Estimator::finish() {
  backend_->wait_idle();
  // Mono never initialised: its keyframes are up to scale, not metric.
  if (!backend_->metric()) return {};
  return backend_->keyframe_poses();
}

EstimatorStatus Estimator::status() const {
  EstimatorStatus s = status_;
  s.keyframes = backend_->keyframes();
  s.priors = backend_->prior_counters();
  s.priors.seeds += frontend_.seed_counters();  // the tracers' share of the seeds' fates
  s.marginalised_out_of_order = backend_->marginalised_out_of_order();
  s.initialised = init_.initialised();
  const Timestamp t_init = init_.machine().initialised_at();
  if (t_init >= 0) s.init_time_s = ns_to_sec(t_init - frontend_.first_frame_t());
  if (!s.initialised) {
    s.init_failed = true;
    if (s.message.empty()) s.message = init_.unfinished_reason(*backend_);
  }
  return s;
}

}  // namespace vti::estimator
