#include "core/estimator/estimator.hpp"

#include "core/common/parallel.hpp"
#include "core/common/thread_priority.hpp"

#include <algorithm>
#include <cmath>
#include <opencv2/core.hpp>

#include "core/frontend/epipolar_search.hpp"
#include "core/frontend/keyframe_policy.hpp"
#include "core/imu/gravity_alignment.hpp"
#include "core/imu/imu_initializer.hpp"
#include "core/imu/interpolation.hpp"
#include "core/photometric/affine.hpp"
#include "core/photometric/intensity.hpp"
#include "core/photometric/pixel_selector.hpp"

namespace vti::estimator {

using init::InitState;

namespace {
bool finite(const SE3& T) { return T.translation().allFinite() && T.so3().coeffs().allFinite(); }
double sec(Timestamp dt) { return ns_to_sec(dt); }
}  // namespace

namespace {
// Blocking mode promises bit-identical output: no wall-clock limit may cut a solve short.
EstimatorOptions effective_options(EstimatorOptions o, Mode mode) {
  if (mode == Mode::kBlocking) o.window.max_solver_time_s = 1e6;
  return o;
}
}  // namespace

Estimator::Estimator(const Calibration& calib, const EstimatorOptions& options, Mode mode, Logger* log,
                     LatencyRegistry* latency)
    : o_(effective_options(options, mode)),
      mode_(mode),
      log_(log ? log : &Logger::silent()),
      lat_(latency),
      init_(log_),
      health_(o_.health, o_.window.first_state_prior, o_.sensors.use_imu) {
  rig_ = make_rig(calib, o_.sensors, o_.preintegration.noise_scale);
  window_ = std::make_unique<SlidingWindow>(rig_, o_, log_);
  // Mono: visual-only until the IMU initialisation gives scale and gravity.
  if (!rig_.stereo()) window_->set_imu_enabled(false);
  last_raw_.resize(rig_.cams.size());
  if (mode_ == Mode::kRealtime) backend_ = std::thread([this] { backend_loop(); });
}

Estimator::~Estimator() {
  {
    std::lock_guard<std::mutex> lk(queue_mutex_);
    stop_ = true;
  }
  queue_cv_.notify_all();
  if (backend_.joinable()) backend_.join();
}

void Estimator::add_imu(const ImuSample& s) {
  std::lock_guard<std::mutex> lk(imu_mutex_);
  if (!imu_.empty() && s.t_ns <= imu_.back().t_ns) return;  // duplicates/out of order: ignore
  imu_.push_back(s);
}

std::vector<ImuSample> Estimator::imu_copy(Timestamp t0, Timestamp t1) const {
  std::lock_guard<std::mutex> lk(imu_mutex_);
  auto lo = std::lower_bound(imu_.begin(), imu_.end(), t0, [](const ImuSample& s, Timestamp t) { return s.t_ns < t; });
  auto hi = std::upper_bound(imu_.begin(), imu_.end(), t1, [](Timestamp t, const ImuSample& s) { return t < s.t_ns; });
  if (lo != imu_.begin()) --lo;  // one neighbour each side, for interpolation at t0 and t1
  if (hi != imu_.end()) ++hi;
  return std::vector<ImuSample>(lo, hi);
}

PendingFramePtr Estimator::preprocess(const FrameSet& fs) {
  auto pf = std::make_shared<PreparedFrame>();
  pf->t_ns = fs.t_ns;
  pf->cams.resize(rig_.cams.size());
  bool frozen_any = false;
  for (size_t c = 0; c < rig_.cams.size(); ++c) {
    if (c >= fs.images.size() || fs.images[c].empty()) continue;
    const cv::Mat& raw = fs.images[c];
    auto& pc = pf->cams[c];
    // A thermal camera repeats its last frame during a NUC, and a stuck driver repeats any
    // camera's: an (almost) identical raw image is not a new measurement and must not pull the
    // pose towards "no motion".
    if (!last_raw_[c].empty() && last_raw_[c].size() == raw.size() && last_raw_[c].type() == raw.type()) {
      cv::Mat d;
      cv::absdiff(raw, last_raw_[c], d);
      const cv::Scalar m = cv::mean(d);
      double mean = 0;
      for (int k = 0; k < raw.channels(); ++k) mean += m[k];
      if (mean / raw.channels() <= o_.tracking.freeze_threshold) {
        pc.frozen = true;
        frozen_any = true;
        continue;
      }
    }
    last_raw_[c] = raw;
    pc.valid = true;
    // Tracking needs camera 0 only; the others are for keyframes (half the work per stereo frame).
    if (c == 0)
      pc.pyramid = build_pyramid(c, raw);
    else
      pc.raw = raw;
  }
  if (frozen_any) ++status_.frozen_frames;
  frozen_run_ = frozen_any ? frozen_run_ + 1 : 0;
  return pf;
}

photometric::ImagePyramid Estimator::build_pyramid(size_t c, const cv::Mat& raw) const {
  const auto& cam = rig_.cams[c];
  const cv::Mat intensity = photometric::to_intensity(raw, cam.modality, cam.bit_depth, o_.intensity);
  return photometric::ImagePyramid::build(cam.undistorter.apply(intensity));
}

void Estimator::build_pending_pyramids(PreparedFrame& frame) const {
  // The tracking thread may still read camera 0 of this frame: only the other cameras change here.
  for (size_t c = 1; c < frame.cams.size(); ++c) {
    auto& pc = frame.cams[c];
    if (!pc.pyramid_pending()) continue;
    pc.pyramid = build_pyramid(c, pc.raw);
    pc.raw.release();
  }
}

std::shared_ptr<const Estimator::Reference> Estimator::reference() const {
  std::lock_guard<std::mutex> lk(ref_mutex_);
  return ref_;
}

bool Estimator::imu_predict(const Reference& ref, Timestamp t, SE3* T_w_b) const {
  if (t <= ref.t_ns) {
    *T_w_b = ref.T_w_b;
    return true;
  }
  const auto slice = imu_copy(ref.t_ns, t);
  if (!imu::covers(slice, ref.t_ns, t)) return false;
  const auto p = imu::preintegrate(slice, ref.t_ns, t, ref.bg, ref.ba, rig_.noise);
  Vec3 v;
  p.predict(ref.T_w_b, ref.v_w, ref.bg, ref.ba, T_w_b, &v);
  return finite(*T_w_b);
}

void Estimator::mark_lost(Timestamp t, const std::string& why) {
  if (status_.tracking_lost) return;
  status_.tracking_lost = true;
  status_.lost_time_s = sec(t - first_frame_t_);
  status_.message = "tracking lost at t=" + format_seconds(t) + ": " + why;
  log_->warn("{}", status_.message);
}

void Estimator::submit(KeyframeJob job) {
  last_kf_submit_t_ = job.frame->t_ns;
  ++status_.keyframes;
  if (mode_ == Mode::kBlocking) {
    process_job(job);
    return;
  }
  {
    std::lock_guard<std::mutex> lk(queue_mutex_);
    queue_.push_back(std::move(job));
  }
  queue_cv_.notify_one();
}

void Estimator::backend_loop() {
  // The solver's worker threads start from this one and inherit its priority.
  if (o_.window.backend_idle_policy && !set_this_thread_idle_policy())
    log_->warn("window thread: SCHED_IDLE refused; using nice {}", o_.window.backend_nice);
  if (o_.window.backend_nice > 0) set_this_thread_nice(o_.window.backend_nice);
  for (;;) {
    KeyframeJob job;
    {
      std::unique_lock<std::mutex> lk(queue_mutex_);
      queue_cv_.wait(lk, [&] { return stop_ || !queue_.empty(); });
      if (queue_.empty()) return;  // stop requested and nothing left
      job = std::move(queue_.front());
      queue_.pop_front();
      busy_ = true;
    }
    try {
      process_job(job);
    } catch (const std::exception& e) {
      // The frontend sees the flag and reports TF; a thread must not take the process down.
      log_->error("window thread: {}", e.what());
      corrupt_ = true;
    }
    {
      std::lock_guard<std::mutex> lk(queue_mutex_);
      busy_ = false;
    }
    idle_cv_.notify_all();
  }
}

void Estimator::process_job(const KeyframeJob& job) {
  if (job.frame->cams.size() > 1) {
    std::optional<ScopedTimer> timer;
    if (lat_) timer.emplace(*lat_, "keyframe_preprocess");
    build_pending_pyramids(*job.frame);
  }
  std::optional<ScopedTimer> timer;
  if (lat_) timer.emplace(*lat_, "window_optimisation");
  std::optional<ScopedThreadCpuTimer> cpu_timer;
  if (lat_) cpu_timer.emplace(*lat_, "window_optimisation_cpu");
  const auto& cam0 = rig_.cams[0];
  auto kf = std::make_unique<Keyframe>();
  kf->id = next_kf_id_;
  kf->t_ns = job.frame->t_ns;
  kf->frame = job.frame;
  SE3 T_w_b_job = job.T_w_b;
  std::vector<std::pair<int, MapPoint>> activated = job.activated;
  if (job.epoch < metric_epoch_) {
    // Real time: a job made before the IMU initialisation, in the visual frame.
    T_w_b_job = imu::metric_body_pose(T_w_b_job, cam0.T_b_c, metric_R_w_v_, metric_scale_);
    for (auto& a : activated) a.second.rho /= metric_scale_;
  }
  kf->pose = backend::se3_to_block(T_w_b_job);
  kf->speed_bias.setZero();
  kf->speed_bias.head<3>() = job.v_w;
  kf->speed_bias.segment<3>(3) = job.bg;
  if (!window_->empty()) {
    const Keyframe& prev = window_->newest();
    kf->speed_bias = prev.speed_bias;
    if (o_.sensors.use_imu) {
      const auto slice = imu_copy(prev.t_ns, kf->t_ns);
      if (imu::covers(slice, prev.t_ns, kf->t_ns)) {
        kf->preint = std::make_shared<imu::Preintegration>(
            imu::preintegrate(slice, prev.t_ns, kf->t_ns, prev.gyro_bias(), prev.accel_bias(), rig_.noise));
        SE3 T_pred;
        Vec3 v_pred;
        kf->preint->predict(prev.T_w_b(), prev.velocity(), prev.gyro_bias(), prev.accel_bias(), &T_pred, &v_pred);
        if (v_pred.allFinite()) kf->speed_bias.head<3>() = v_pred;
      }
    }
    // Absolute affine from the tracked relative one: a_t = a_h + alpha, b_t = b + e^alpha b_h.
    const Keyframe* ref = &prev;
    for (size_t i = 0; i < window_->size(); ++i)
      if (window_->at(i).id == job.ref_kf_id) ref = &window_->at(i);
    kf->affine[0] = {ref->affine[0][0] + job.alpha, job.b + std::exp(job.alpha) * ref->affine[0][1]};
    kf->affine[1] = {kf->affine[0][0] + ref->affine[1][0] - ref->affine[0][0],
                     kf->affine[0][1] + ref->affine[1][1] - ref->affine[0][1]};
  }
  // New points: DSO pixel selection on camera 0, depth from the static stereo pair.
  std::optional<ScopedTimer> points_timer;
  if (lat_) points_timer.emplace(*lat_, "window_new_points");
  const auto& L0 = job.frame->cams[0].pyramid.level(0);
  const auto selected = photometric::select_pixels(job.frame->cams[0].pyramid, o_.selector, 8);
  std::vector<MapPoint> pts;
  if (job.has_points) pts = job.points;
  std::shared_ptr<std::vector<frontend::ImmaturePoint>> new_immature;
  if (!rig_.stereo()) new_immature = std::make_shared<std::vector<frontend::ImmaturePoint>>(mono_new_immature(*job.frame));
  if (rig_.stereo() && job.frame->stereo_usable()) {
    const auto& L1 = job.frame->cams[1].pyramid.level(0);
    const auto aff = photometric::relative_affine(kf->affine[0].data(), kf->affine[1].data());
    const SE3 T_c1_c0 = rig_.T_c1_c0();
    // Only max_points_per_keyframe points are kept, so search the candidates in strided passes
    // (each pass spread over the whole image) and stop once enough depths are found, instead
    // of searching every candidate and discarding most of them.
    const size_t cap = static_cast<size_t>(o_.window.max_points_per_keyframe);
    const size_t stride = std::max<size_t>(1, selected.size() / std::max<size_t>(1, cap));
    // Each pass's candidates are searched in solver_threads contiguous parts, concatenated in
    // order: the same points as one thread would find.
    const int parts = o_.window.solver_threads;
    for (size_t pass = 0; pass < stride && pts.size() < cap; ++pass) {
      std::vector<size_t> idx;
      for (size_t i = pass; i < selected.size(); i += stride) idx.push_back(i);
      std::vector<std::vector<MapPoint>> found_part(parts);
      run_parts(parts, [&](int k) {
        const auto [b, e] = part_range(idx.size(), parts, k);
        for (size_t j = b; j < e; ++j) {
          const auto& s = selected[idx[j]];
          MapPoint p;
          p.patch = photometric::make_host_patch(L0, Vec2(s.x, s.y), o_.photometric.gradient_c);
          const auto r = frontend::epipolar_search(p.patch, cam0.K, rig_.cams[1].K, L1, T_c1_c0, o_.stereo.min_rho,
                                                   o_.stereo.max_rho, aff.a, aff.b, o_.stereo);
          if (!r.ok) continue;
          p.rho = r.rho;
          p.from_stereo = true;
          found_part[k].push_back(std::move(p));
        }
      });
      std::vector<MapPoint> found;
      for (auto& fp : found_part)
        for (auto& p : fp) found.push_back(std::move(p));
      const size_t room = cap - pts.size();
      if (found.size() <= room) {
        for (auto& p : found) pts.push_back(std::move(p));
      } else {
        const double step = static_cast<double>(found.size()) / room;  // evenly over this pass
        for (size_t k = 0; k < room; ++k) pts.push_back(std::move(found[static_cast<size_t>(k * step)]));
      }
    }
  }
  if (job.bootstrap && static_cast<int>(pts.size()) < o_.init.min_stereo_points) {
    log_->info("bootstrap at t={}: only {} stereo points of {} candidates", format_seconds(kf->t_ns), pts.size(),
               selected.size());
    bootstrap_result_ = -1;
    return;
  }
  points_timer.reset();
  ++next_kf_id_;
  if (window_->empty()) health_.set_bias_prior(kf->gyro_bias(), kf->accel_bias());
  kf->points = std::move(pts);
  size_t npts = kf->points.size();
  window_->add_keyframe(std::move(kf));
  if (!activated.empty()) {
    // Traced immature points join their hosts (grouped per host, in order).
    std::vector<int> ids;
    for (const auto& a : activated)
      if (std::find(ids.begin(), ids.end(), a.first) == ids.end()) ids.push_back(a.first);
    for (int id : ids) {
      std::vector<MapPoint> mine;
      for (auto& a : activated)
        if (a.first == id) mine.push_back(std::move(a.second));
      npts += window_->add_points(id, std::move(mine), o_.window.max_points_per_keyframe);
    }
  }
  std::optional<ScopedTimer> solve_timer;
  if (lat_) solve_timer.emplace(*lat_, "window_solve");
  auto st = window_->optimize();
  if (!rig_.stereo() && o_.sensors.use_imu && metric_epoch_ == 0) {
    mono_try_imu_init();
    if (metric_epoch_ > 0) st = window_->optimize();  // the first visual-inertial solve
  }
  solve_timer.reset();
  for (size_t i = 0; i < window_->size(); ++i)
    if (!finite(window_->at(i).T_w_b()) || !window_->at(i).speed_bias.allFinite()) corrupt_ = true;
  log_->debug(
      "kf {} t={} new_pts={} window={} residuals={} iters={} cost {:.1f}->{:.1f} outliers={} inliers={}/{} rms={:.2f} "
      "imu: rot {:.3f} deg pos {:.3f} m chi2 {:.1f} |bg| {:.4f} |ba| {:.3f}",
      window_->newest().id, format_seconds(window_->newest().t_ns), npts, window_->size(), st.residual_blocks,
      st.iterations, st.initial_cost, st.final_cost, st.outliers_removed, st.inlier_residuals, st.photometric_residuals,
      st.inlier_rms, st.imu_rotation_error_deg, st.imu_position_error_m, st.imu_chi2,
      window_->newest().gyro_bias().norm(), window_->newest().accel_bias().norm());
  if (o_.sensors.use_imu) {
    // Every IMU factor of the window at the solution: where vision and the IMU disagree.
    std::string line;
    for (size_t i = 1; i < window_->size(); ++i) {
      const Keyframe& a = window_->at(i - 1);
      const Keyframe& b = window_->at(i);
      if (!b.preint) continue;
      const backend::ImuFactor f(b.preint);
      const double* params[4] = {a.pose.data(), a.speed_bias.data(), b.pose.data(), b.speed_bias.data()};
      const backend::ImuFactorError e = f.error(params);
      line += fmt::format(" [{}-{}: rot {:.3f} deg pos {:.3f} m chi2 {:.0f}]", a.id, b.id, e.rotation_deg, e.position_m,
                          e.chi2);
    }
    log_->debug("window imu factors:{}", line);
  }
  {
    const std::string why = health_.update(st, window_->newest().gyro_bias(), window_->newest().accel_bias());
    if (!why.empty()) {
      std::lock_guard<std::mutex> lk(health_mutex_);
      if (inconsistent_.empty()) inconsistent_ = why;
    }
  }
  std::optional<ScopedTimer> marg_timer;
  if (lat_) marg_timer.emplace(*lat_, "window_marginalisation");
  auto gone = window_->marginalize();
  marg_timer.reset();
  marginalised_.insert(marginalised_.end(), gone.begin(), gone.end());
  publish_reference(new_immature);
  if (job.bootstrap) bootstrap_result_ = 1;
}

void Estimator::publish_reference(std::shared_ptr<std::vector<frontend::ImmaturePoint>> new_immature) {
  const auto& cam0 = rig_.cams[0];
  auto ref = std::make_shared<Reference>();
  const Keyframe& nw = window_->newest();
  ref->kf_id = nw.id;
  ref->t_ns = nw.t_ns;
  ref->T_w_b = nw.T_w_b();
  ref->v_w = nw.velocity();
  ref->bg = nw.gyro_bias();
  ref->ba = nw.accel_bias();
  ref->affine0 = nw.affine[0];
  ref->frame = nw.frame;
  ref->metric = rig_.stereo() || metric_epoch_ > 0;
  ref->epoch = metric_epoch_;
  ref->epoch_scale = metric_scale_;
  ref->new_immature = new_immature;
  for (size_t i = 0; i < window_->size(); ++i)
    ref->hosts.push_back({window_->at(i).id, window_->at(i).T_w_b(), window_->at(i).affine[0]});
  ref->tracking = std::make_shared<frontend::TrackingReference>(
      nw.frame->cams[0].pyramid, cam0.K, window_->depth_points_in_newest(o_.tracking.reference_max_points),
      o_.tracking.coarse.max_levels);
  {
    std::lock_guard<std::mutex> lk(ref_mutex_);
    ref_ = ref;
  }
}

FrameEstimate Estimator::add_frame(const FrameSet& fs) {
  const Timestamp t = fs.t_ns;
  FrameEstimate est;
  est.t_ns = t;
  ++status_.frames;
  if (first_frame_t_ < 0) first_frame_t_ = t;
  PendingFramePtr pf;
  {
    std::optional<ScopedTimer> timer;
    if (lat_) timer.emplace(*lat_, "preprocess");
    pf = preprocess(fs);
  }
  if (status_.tracking_lost || init_.state() == InitState::kFailed) return est;
  if (corrupt_) {
    mark_lost(t, "the window solve produced a non-finite state");
    return est;
  }
  if (frozen_run_ > o_.tracking.max_frozen_frames) {
    mark_lost(t, fmt::format("a camera repeated the same image in {} consecutive frames (stuck stream)", frozen_run_));
    return est;
  }
  {
    std::lock_guard<std::mutex> lk(health_mutex_);
    if (!inconsistent_.empty()) {
      mark_lost(t, inconsistent_);
      return est;
    }
  }

  auto ref = reference();
  // ---- Initialisation ------------------------------------------------------------------
  if (!ref) {
    if (bootstrap_pending_) {
      if (bootstrap_result_ == -1) {
        bootstrap_pending_ = false;
        bootstrap_result_ = 0;
        init_.transition(InitState::kWaitingForImu, t, "too few stereo matches; retrying");
      } else {
        return est;  // real-time: the backend is still building the first keyframe
      }
    }
    if (sec(t - first_frame_t_) > o_.init.max_wait_s) {
      init_.transition(InitState::kFailed, t, "not initialised within init.max_wait_s");
      status_.init_failed = true;
      status_.message = fmt::format("initialisation failed: no usable start within {} s", o_.init.max_wait_s);
      if (!rig_.stereo())
        status_.message += " (visual bootstrap: " + (bootstrap_note_.empty() ? std::string("never started") : bootstrap_note_) + ")";
      return est;
    }
    if (!rig_.stereo()) {
      if (!o_.sensors.use_imu) {
        // Without an IMU a monocular map has no metric scale to report.
        init_.transition(InitState::kFailed, t, "monocular without IMU is not supported");
        status_.init_failed = true;
        status_.message = "monocular configuration without IMU: no metric scale (not supported)";
        return est;
      }
      // Two-view bootstrap; once it has submitted its keyframes, wait for the window.
      if (init_.state() != InitState::kImuInitialisation) mono_bootstrap(pf, t);
      return est;
    }
    if (!pf->stereo_usable()) return est;
    SE3 T_w_b0;
    Vec3 bg0 = Vec3::Zero();
    std::string why = "no IMU: identity start";
    if (o_.sensors.use_imu) {
      const Timestamp t0 = t - static_cast<Timestamp>(o_.init.gravity_window_s * 1e9);
      const auto slice = imu_copy(t0, t);
      const auto g = imu::estimate_gravity_alignment(slice, t0, t, o_.init.gravity);
      if (!g.valid) return est;
      T_w_b0 = SE3(g.R_w_b, Vec3::Zero());
      if (g.is_static) bg0 = g.gyro_mean;
      why = fmt::format("gravity from {} accel samples (static={}, direction std {:.2f} deg)", g.num_samples,
                        g.is_static, g.direction_std_rad * 180.0 / M_PI);
    }
    init_.transition(InitState::kStereoBootstrap, t, why);
    KeyframeJob job;
    job.frame = pf;
    job.T_w_b = T_w_b0;
    job.bootstrap = true;
    job.bg = bg0;
    bootstrap_pending_ = true;
    bootstrap_result_ = 0;
    submit(std::move(job));
    if (mode_ == Mode::kBlocking) {
      if (bootstrap_result_ != 1) {
        bootstrap_pending_ = false;
        bootstrap_result_ = 0;
        init_.transition(InitState::kWaitingForImu, t, "too few stereo matches; retrying");
        --status_.keyframes;
        return est;
      }
      ref = reference();
    } else {
      return est;
    }
  }
  if (init_.state() == InitState::kStereoBootstrap) {
    bootstrap_pending_ = false;
    init_.transition(InitState::kVisualInertialRefinement, t,
                     fmt::format("first keyframe with metric stereo depth ({} points)", ref->tracking->num_points()));
  }
  if (rig_.stereo() && init_.state() == InitState::kVisualInertialRefinement &&
      ref->kf_id + 1 >= o_.init.refinement_keyframes)
    init_.transition(InitState::kRunning, t, fmt::format("{} keyframes of visual-inertial refinement", ref->kf_id + 1));
  if (!rig_.stereo()) {
    if (ref->epoch > 0 && init_.state() == InitState::kImuInitialisation) {
      std::string msg;
      {
        std::lock_guard<std::mutex> lk(imu_init_mutex_);
        msg = imu_init_message_;
      }
      init_.transition(InitState::kVisualInertialRefinement, t, "IMU initialised: " + msg);
      init_kf_id_ = ref->kf_id;
    }
    if (init_.state() == InitState::kVisualInertialRefinement && ref->kf_id - init_kf_id_ >= o_.init.refinement_keyframes)
      init_.transition(InitState::kRunning, t, fmt::format("{} keyframes of visual-inertial refinement", ref->kf_id - init_kf_id_));
    if (!init_.initialised() && sec(t - first_frame_t_) > o_.init.max_wait_s) {
      std::string msg;
      {
        std::lock_guard<std::mutex> lk(imu_init_mutex_);
        msg = imu_init_message_.empty() ? "no attempt (too few keyframes)" : imu_init_message_;
      }
      init_.transition(InitState::kFailed, t, "IMU initialisation did not succeed within init.max_wait_s");
      status_.init_failed = true;
      status_.message = fmt::format("initialisation failed: the IMU initialisation did not succeed within {} s (last: {})",
                                    o_.init.max_wait_s, msg);
      return est;
    }
  }

  // ---- Tracking --------------------------------------------------------------------------
  if (ref->kf_id != tracked_ref_id_) {
    if (!rig_.stereo()) mono_update_hosts(*ref);
    tracked_ref_id_ = ref->kf_id;
    awaiting_reanchor_ = false;
    alpha_ = b_ = 0;
    first_rmse_ = -1;
  }
  const SE3& T_b_c = rig_.cams[0].T_b_c;
  const SE3 T_c_b = T_b_c.inverse();
  SE3 T_pred;
  const bool have_pred = o_.sensors.use_imu && ref->metric && imu_predict(*ref, t, &T_pred);
  auto to_rel = [&](const SE3& T_w_b) { return T_c_b * T_w_b.inverse() * ref->T_w_b * T_b_c; };
  frontend::TrackingResult best;
  int hypotheses_tried = 0;
  if (pf->usable() && ref->t_ns != t) {
    std::optional<ScopedTimer> timer;
    if (lat_) timer.emplace(*lat_, "frontend_tracking");
    std::vector<SE3> hyp;
    if (have_pred) hyp.push_back(to_rel(T_pred));
    if (last_pose_ && prev_pose_) hyp.push_back(to_rel(last_pose_->T_w_b * (prev_pose_->T_w_b.inverse() * last_pose_->T_w_b)));
    if (last_pose_) hyp.push_back(to_rel(last_pose_->T_w_b));
    hyp.push_back(SE3());
    // DSO's small-rotation alternatives around the best motion guess.
    const SE3 base = hyp.front();
    for (int k = 0; k < 26 && static_cast<int>(hyp.size()) < o_.tracking.max_hypotheses; ++k) {
      const int a = k % 3, sgn = (k / 3) % 2 ? 1 : -1;
      Vec3 w = Vec3::Zero();
      w[a] = sgn * 0.02;
      hyp.push_back(SE3(so3::exp(w), Vec3::Zero()) * base);
    }
    frontend::CoarseTracker tracker(o_.tracking.coarse);
    for (size_t i = 0; i < hyp.size() && static_cast<int>(i) < o_.tracking.max_hypotheses; ++i) {
      const double abort = best.success ? best.coarsest_rmse * 1.5 : -1;
      auto r = tracker.track(*ref->tracking, pf->cams[0].pyramid, hyp[i], alpha_, b_, abort);
      ++hypotheses_tried;
      if (r.success && have_pred) {
        const SE3 T = ref->T_w_b * T_b_c * r.T_new_ref.inverse() * T_c_b;
        const double dt_m = (T.translation() - T_pred.translation()).norm();
        const double dr = so3::angle(T_pred.rotation().transpose() * T.rotation()) * 180.0 / M_PI;
        if (dt_m > o_.tracking.max_imu_disagreement_m || dr > o_.tracking.max_imu_disagreement_deg) r.success = false;
      }
      if (r.success && (!best.success || r.rmse < best.rmse)) best = r;
      if (best.success && (last_good_rmse_ < 0 || best.rmse < o_.tracking.hypothesis_accept_factor * last_good_rmse_))
        break;
    }
  }
  if (ref->t_ns == t) {
    // This frame is the reference keyframe itself (bootstrap or a blocking-mode keyframe).
    est.valid = true;
    est.tracked = true;
    est.T_w_b = ref->T_w_b;
  } else if (best.success) {
    const SE3 T_w_b = ref->T_w_b * T_b_c * best.T_new_ref.inverse() * T_c_b;
    if (finite(T_w_b)) {
      est.valid = true;
      est.tracked = true;
      est.T_w_b = T_w_b;
      est.rmse = best.rmse;
      alpha_ = best.alpha;
      b_ = best.b;
      if (first_rmse_ < 0) first_rmse_ = best.rmse;
      last_good_rmse_ = best.rmse;
      coast_start_t_ = -1;
    }
  }
  if (pf->usable() && ref->t_ns != t) {
    // Intermittent failures never reach the coasting limit (each re-anchor resets it), so the
    // share of failed alignments over the recent frames is tested as well.
    // A frame that fails while the re-anchor asked for by an earlier failure is still being built
    // (real-time mode: the window thread is busy) belongs to the same outage, which the IMU
    // coasting limit bounds; counting every such frame would turn one slow re-anchor (after a
    // thermal NUC gap) into "intermittent failures".
    const bool failed_now = !est.valid;
    if (!(failed_now && awaiting_reanchor_)) recent_alignments_.push_back({t, failed_now});
    if (failed_now) awaiting_reanchor_ = true;
    while (!recent_alignments_.empty() && sec(t - recent_alignments_.front().first) > o_.tracking.failure_window_s)
      recent_alignments_.pop_front();
    int failed = 0;
    for (const auto& a : recent_alignments_) failed += a.second;
    const bool spans = !recent_alignments_.empty() &&
                       sec(t - recent_alignments_.front().first) >= 0.9 * o_.tracking.failure_window_s;
    if (spans && failed > o_.tracking.max_failed_fraction * recent_alignments_.size()) {
      mark_lost(t, fmt::format("image alignment failed on {} of the last {} frames ({:.1f} s)", failed,
                               recent_alignments_.size(), o_.tracking.failure_window_s));
      FrameEstimate lost;
      lost.t_ns = t;
      return lost;
    }
  }
  if (!est.valid) {
    if (pf->usable() && ref->t_ns != t) ++status_.tracking_failures;
    if (!have_pred) {
      mark_lost(t, "image alignment failed and there is no IMU prediction");
      return est;
    } else {
      if (coast_start_t_ < 0) coast_start_t_ = t;
      if (sec(t - coast_start_t_) > o_.tracking.max_coast_s) {
        mark_lost(t, fmt::format("no image alignment for {:.2f} s (IMU coasting limit)", sec(t - coast_start_t_)));
        return est;
      }
      est.valid = true;
      est.T_w_b = T_pred;
      ++status_.coasted_frames;
    }
  }
  if (mode_ == Mode::kRealtime && est.tracked) {
    std::lock_guard<std::mutex> lk(queue_mutex_);
    if (busy_ || !queue_.empty()) ++status_.frames_tracked_while_window_busy;
  }
  if (have_pred && est.tracked && ref->t_ns != t)
    log_->debug("frame t={} rmse {:.2f} inl {:.2f} vs imu: {:.3f} m {:.2f} deg; hypotheses {}, reference {:.2f} s old",
                format_seconds(t), best.rmse, best.inlier_fraction, (est.T_w_b.translation() - T_pred.translation()).norm(),
                so3::angle(T_pred.rotation().transpose() * est.T_w_b.rotation()) * 180.0 / M_PI, hypotheses_tried,
                sec(t - ref->t_ns));
  else if (ref->t_ns != t)
    log_->debug("frame t={} not tracked (usable={})", format_seconds(t), pf->usable());
  if (!rig_.stereo() && est.tracked && ref->t_ns != t) {
    std::optional<ScopedTimer> timer;
    if (lat_) timer.emplace(*lat_, "immature_tracing");
    mono_trace(*ref, *pf, est.T_w_b, alpha_, b_);
  }
  // ---- Keyframes -------------------------------------------------------------------------
  bool backend_free = true;
  if (mode_ == Mode::kRealtime) {
    std::lock_guard<std::mutex> lk(queue_mutex_);
    backend_free = queue_.empty() && !busy_;
  }
  const bool pending = last_kf_submit_t_ > ref->t_ns;  // submitted but not yet the reference
  const bool stereo_ok = !rig_.stereo() || pf->stereo_usable();
  if (backend_free && !pending && stereo_ok && pf->usable() && ref->t_ns != t) {
    const auto& K = rig_.cams[0].K;
    const double dt = sec(t - ref->t_ns);
    // Tracking failed but the pair is fine: re-anchor with fresh stereo depth at the IMU pose.
    const bool reanchor = !est.tracked && have_pred;
    if (reanchor || (est.tracked && frontend::needs_keyframe(best, K.width, K.height, first_rmse_, dt, o_.keyframes))) {
      KeyframeJob job;
      job.frame = pf;
      job.T_w_b = est.T_w_b;
      job.alpha = est.tracked ? alpha_ : 0;
      job.b = est.tracked ? b_ : 0;
      job.ref_kf_id = ref->kf_id;
      job.epoch = ref->epoch;
      if (!rig_.stereo()) job.activated = mono_collect_activated();
      submit(std::move(job));
      est.keyframe = true;
    }
  }
  if (est.valid) {
    prev_pose_ = last_pose_;
    last_pose_ = StampedPose{t, est.T_w_b};
  }
  // Mono: poses before the IMU initialisation are up to scale and not output.
  if (!init_.initialised()) est.valid = false;
  return est;
}

std::vector<StampedPose> Estimator::finish() {
  if (mode_ == Mode::kRealtime) {
    std::unique_lock<std::mutex> lk(queue_mutex_);
    idle_cv_.wait(lk, [&] { return queue_.empty() && !busy_; });
  }
  // Mono never initialised: its keyframes are up to scale, not metric.
  if (!rig_.stereo() && metric_epoch_ == 0) return {};
  std::vector<StampedPose> all = marginalised_;
  const auto rest = window_->poses();
  all.insert(all.end(), rest.begin(), rest.end());
  std::sort(all.begin(), all.end(), [](const StampedPose& a, const StampedPose& b) { return a.t_ns < b.t_ns; });
  return all;
}

EstimatorStatus Estimator::status() const {
  EstimatorStatus s = status_;
  s.initialised = init_.initialised();
  if (init_.initialised_at() >= 0) s.init_time_s = sec(init_.initialised_at() - first_frame_t_);
  if (!s.initialised) s.init_failed = true;
  if (!s.initialised && s.message.empty()) {
    std::string last;
    {
      std::lock_guard<std::mutex> lk(imu_init_mutex_);
      last = imu_init_message_;
    }
    s.message = fmt::format("not initialised by the end of the input (state {}{})", init::to_string(init_.state()),
                            last.empty() ? "" : "; last IMU initialisation attempt: " + last);
  }
  return s;
}

}  // namespace vti::estimator
