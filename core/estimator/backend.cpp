#include "core/estimator/backend.hpp"

#include <algorithm>
#include <cmath>
#include <optional>

#include "core/common/thread_priority.hpp"
#include "core/imu/imu_initializer.hpp"
#include "core/imu/interpolation.hpp"

namespace vti::estimator {

Backend::Backend(const StageContext& ctx)
    : ctx_(ctx),
      window_(ctx.rig, ctx.o, ctx.log),
      health_(ctx.o.health, ctx.o.window.first_state_prior, ctx.o.sensors.use_imu) {
  // Mono: visual-only until the IMU initialisation (or the priors) give scale and gravity.
  metric_ = ctx_.rig.stereo();
  if (!metric_) window_.set_imu_enabled(false);
  if (ctx_.rig.cross() && ctx_.o.priors.enabled && ctx_.pair_geometry)
    priors_ = std::make_unique<PriorService>(ctx_.rig, ctx_.o.priors, ctx_.pair_geometry, ctx_.mode, ctx_.lat);
  if (ctx_.mode == Mode::kRealtime) thread_ = std::thread([this] { loop(); });
}

Backend::~Backend() {
  queue_.close();
  if (thread_.joinable()) thread_.join();
  if (priors_) priors_->shutdown();
}

void Backend::submit(KeyframeJob job) {
  last_submit_t_ = job.frame->t_ns;
  ++pending_;
  if (ctx_.mode == Mode::kBlocking) {
    // Also when process() throws: finish() waits for pending_ == 0 and would never return.
    struct Done {
      std::atomic<int>& n;
      ~Done() { --n; }
    } done{pending_};
    process(job);
    return;
  }
  queue_.push(std::move(job));
}

void Backend::loop() {
  // The solver's worker threads start from this one and inherit its priority.
  if (ctx_.o.window.backend_idle_policy && !set_this_thread_idle_policy())
    ctx_.log->warn("window thread: SCHED_IDLE refused; using nice {}", ctx_.o.window.backend_nice);
  if (ctx_.o.window.backend_nice > 0) set_this_thread_nice(ctx_.o.window.backend_nice);
  while (auto job = queue_.pop()) {
    try {
      process(*job);
    } catch (const std::exception& e) {
      // The frontend sees the flag and reports TF; a thread must not take the process down.
      ctx_.log->error("window thread: {}", e.what());
      corrupt_ = true;
    }
    {
      std::lock_guard<std::mutex> lk(idle_mutex_);
      --pending_;
    }
    idle_cv_.notify_all();
  }
}

void Backend::wait_idle() {
  std::unique_lock<std::mutex> lk(idle_mutex_);
  idle_cv_.wait(lk, [&] { return pending_ == 0; });
}

ReferencePtr Backend::reference() const {
  std::lock_guard<std::mutex> lk(ref_mutex_);
  return ref_;
}

std::string Backend::imu_init_message() const {
  std::lock_guard<std::mutex> lk(message_mutex_);
  return imu_init_message_;
}

std::string Backend::inconsistency() const {
  std::lock_guard<std::mutex> lk(message_mutex_);
  return inconsistent_;
}

PriorCounters Backend::prior_counters() const {
  std::lock_guard<std::mutex> lk(message_mutex_);
  PriorCounters c = prior_counters_;
  if (priors_) c.queue_dropped = priors_->queue_dropped();
  return c;
}

std::vector<StampedPose> Backend::keyframe_poses() const {
  std::vector<StampedPose> all = marginalised_;
  const auto rest = window_.poses();
  all.insert(all.end(), rest.begin(), rest.end());
  std::sort(all.begin(), all.end(), [](const StampedPose& a, const StampedPose& b) { return a.t_ns < b.t_ns; });
  return all;
}

void Backend::build_pending_pyramids(const KeyframeJob& job) const {
  if (job.frame->cams.size() < 2) return;
  std::optional<ScopedTimer> timer;
  if (ctx_.lat) timer.emplace(*ctx_.lat, "keyframe_preprocess");
  // The tracking thread may still read camera 0 of this frame: only the other cameras change.
  for (size_t c = 1; c < job.frame->cams.size(); ++c) {
    auto& pc = job.frame->cams[c];
    if (!pc.pyramid_pending()) continue;
    // A camera that neither hosts points nor is a stereo target needs no pyramid (the
    // cross-spectral TIR camera with its residuals off: only the matcher reads it).
    if (ctx_.rig.cams[c].hosts_points || ctx_.rig.cams[c].role == CameraRole::kStereoPartner)
      pc.pyramid = ctx_.rig.cams[c].pyramid(pc.raw, pc.window);
    pc.raw.release();
  }
}

Backend::NewPoints Backend::depth_points(const KeyframeJob& job, Keyframe* kf) {
  NewPoints np;
  if (job.has_points) np.points = job.points;
  if (ctx_.rig.stereo() && job.frame->stereo_usable()) {
    auto found = stereo_points(*job.frame, *kf, &np.candidates);
    for (auto& p : found) np.points.push_back(std::move(p));
  }
  if (job.bootstrap && ctx_.rig.cross() && priors_) {
    np.points = prior_start_points(*job.frame, kf->id);
    np.candidates = np.points.size();
  }
  return np;
}

void Backend::add_traced_points(const KeyframeJob& job, Keyframe* kf, NewPoints* np) {
  const size_t ncam = ctx_.rig.cams.size();
  std::vector<std::vector<frontend::ImmaturePoint>> immature(ncam);
  // Traced rigs: every hosting camera's new immature points. A cross-modal camera's only once the
  // window is metric: its metric lever arm does not fit an up-to-scale trajectory.
  if (ctx_.rig.traced())
    for (size_t c = 0; c < ncam; ++c)
      if (ctx_.rig.cams[c].hosts_points && job.frame->valid(c) && (c == 0 || metric_))
        immature[c] = new_immature_points(*job.frame, c);
  weight_new_points(kf, &np->points, &immature);
  np->immature.resize(ncam);
  if (ctx_.rig.traced())
    for (size_t c = 0; c < ncam; ++c)
      if (ctx_.rig.cams[c].hosts_points)
        np->immature[c] = std::make_shared<const std::vector<frontend::ImmaturePoint>>(std::move(immature[c]));
}

bool Backend::accept_bootstrap(const Keyframe& kf, const NewPoints& np) {
  const int min_points = ctx_.rig.cross() ? ctx_.o.init.min_prior_points : ctx_.o.init.min_stereo_points;
  if (static_cast<int>(np.points.size()) < min_points) {
    ctx_.log->info("bootstrap at t={}: only {} {} points of {} candidates", format_seconds(kf.t_ns), np.points.size(),
                   ctx_.rig.cross() ? "prior" : "stereo", np.candidates);
    bootstrap_result_ = BootstrapResult::kRejected;
    return false;
  }
  if (!metric_) {  // the metric start from priors: visual-inertial at once
    metric_ = true;
    window_.set_imu_enabled(true);
    std::lock_guard<std::mutex> lk(message_mutex_);
    prior_counters_.start_priors = static_cast<int>(np.points.size());
  }
  return true;
}

void Backend::solve_and_check(size_t new_points) {
  std::optional<ScopedTimer> solve_timer;
  if (ctx_.lat) solve_timer.emplace(*ctx_.lat, "window_solve");
  auto st = window_.optimize();
  if (!metric_ && ctx_.o.sensors.use_imu) {
    try_imu_init();
    if (metric_) st = window_.optimize();  // the first visual-inertial solve
  }
  solve_timer.reset();
  if (priors_) {
    const int removed = window_.check_metric_priors(ctx_.o.priors.max_disagreement_sigmas);
    std::lock_guard<std::mutex> lk(message_mutex_);
    prior_counters_.rejected_after_solve += removed;
  }
  for (size_t i = 0; i < window_.size(); ++i)
    if (!window_.at(i).T_w_b().all_finite() || !window_.at(i).speed_bias.allFinite()) corrupt_ = true;
  log_solve(st, new_points);
  const std::string why = health_.update(st, window_.newest().gyro_bias(), window_.newest().accel_bias());
  if (!why.empty()) {
    std::lock_guard<std::mutex> lk(message_mutex_);
    if (inconsistent_.empty()) inconsistent_ = why;
  }
}

void Backend::process(const KeyframeJob& job) {
  build_pending_pyramids(job);
  std::optional<ScopedTimer> timer;
  if (ctx_.lat) timer.emplace(*ctx_.lat, "window_optimisation");
  std::optional<ScopedThreadCpuTimer> cpu_timer;
  if (ctx_.lat) cpu_timer.emplace(*ctx_.lat, "window_optimisation_cpu");
  std::unique_ptr<Keyframe> kf = make_keyframe(job);
  std::vector<std::pair<int, MapPoint>> activated = job.activated;
  if (job.epoch < metric_epoch_)  // real time: a job made before the IMU initialisation
    for (auto& a : activated) a.second.rho /= metric_scale_;
  // A rejected start (tried every 0.2 s by the cross-spectral probes) stops before the traced
  // points and SRW maps, which only a keyframe in the window needs.
  std::optional<ScopedTimer> points_timer;
  if (ctx_.lat) points_timer.emplace(*ctx_.lat, "window_new_points");
  NewPoints np = depth_points(job, kf.get());
  if (job.bootstrap && !accept_bootstrap(*kf, np)) return;
  add_traced_points(job, kf.get(), &np);
  points_timer.reset();
  ++next_kf_id_;
  if (window_.empty()) health_.set_bias_prior(kf->gyro_bias(), kf->accel_bias());
  kf->points = std::move(np.points);
  size_t npts = kf->points.size();
  const int kf_id = kf->id;
  if (!metric_ && ctx_.o.init.mono_imu_span_s > 0) init_chain_.push_back({kf->t_ns, kf->preint});
  window_.add_keyframe(std::move(kf));
  npts += add_activated(std::move(activated));
  // Blocking mode: what was matched at the previous keyframes joins before this one is sent.
  if (priors_) {
    inject_priors();
    std::lock_guard<std::mutex> lk(message_mutex_);
    if (priors_->submit(kf_id, *window_.newest().frame)) ++prior_counters_.pairs_submitted;
    else ++prior_counters_.pairs_skipped;
  }
  solve_and_check(npts);
  std::optional<ScopedTimer> marg_timer;
  if (ctx_.lat) marg_timer.emplace(*ctx_.lat, "window_marginalisation");
  auto gone = window_.marginalize();
  out_of_order_ = window_.kept_for_priors();
  marg_timer.reset();
  marginalised_.insert(marginalised_.end(), gone.begin(), gone.end());
  collect_exported_points();
  publish(std::move(np.immature));
  if (job.bootstrap) bootstrap_result_ = BootstrapResult::kAccepted;
}

std::unique_ptr<Keyframe> Backend::make_keyframe(const KeyframeJob& job) const {
  auto kf = std::make_unique<Keyframe>();
  kf->id = next_kf_id_;
  kf->t_ns = job.frame->t_ns;
  kf->frame = job.frame;
  SE3 T_w_b = job.T_w_b;
  if (job.epoch < metric_epoch_)  // real time: a job made before the IMU initialisation
    T_w_b = imu::metric_body_pose(T_w_b, ctx_.rig.cams[0].T_b_c, metric_R_w_v_, metric_scale_);
  kf->pose = backend::se3_to_block(T_w_b);
  kf->speed_bias.setZero();
  kf->speed_bias.head<3>() = job.v_w;
  kf->speed_bias.segment<3>(3) = job.bg;
  if (window_.empty()) return kf;
  const Keyframe& prev = window_.newest();
  kf->speed_bias = prev.speed_bias;
  if (ctx_.o.sensors.use_imu) {
    const auto slice = ctx_.imu.slice(prev.t_ns, kf->t_ns);
    if (imu::covers(slice, prev.t_ns, kf->t_ns)) {
      kf->preint = std::make_shared<imu::Preintegration>(
          imu::preintegrate(slice, prev.t_ns, kf->t_ns, prev.gyro_bias(), prev.accel_bias(), ctx_.rig.noise));
      if (ns_to_sec(kf->t_ns - prev.t_ns) > ctx_.o.window.imu_gap_s) {
        kf->preint->inflate_covariance(ctx_.o.window.imu_gap_inflation);
        ctx_.log->info("keyframe at t={}: {:.2f} s since the previous one (a gap without images): IMU factor "
                       "covariance x{}", format_seconds(kf->t_ns), ns_to_sec(kf->t_ns - prev.t_ns),
                       ctx_.o.window.imu_gap_inflation);
      }
      SE3 T_pred;
      Vec3 v_pred;
      kf->preint->predict(prev.T_w_b(), prev.velocity(), prev.gyro_bias(), prev.accel_bias(), &T_pred, &v_pred);
      if (v_pred.allFinite()) kf->speed_bias.head<3>() = v_pred;
    }
  }
  // Absolute affine from the tracked relative one: a_t = a_h + alpha, b_t = b + e^alpha b_h.
  const Keyframe* ref = &prev;
  for (size_t i = 0; i < window_.size(); ++i)
    if (window_.at(i).id == job.ref_kf_id) ref = &window_.at(i);
  kf->affine[0] = {ref->affine[0][0] + job.alpha, job.b + std::exp(job.alpha) * ref->affine[0][1]};
  if (ctx_.rig.cross())  // the TIR camera's tracked affine, or, untracked, the reference's
    kf->affine[1] = job.partner_tracked ? std::array<double, 2>{ref->affine[1][0] + job.alpha1,
                                                                job.b1 + std::exp(job.alpha1) * ref->affine[1][1]}
                                        : ref->affine[1];
  else
    kf->affine[1] = {kf->affine[0][0] + ref->affine[1][0] - ref->affine[0][0],
                     kf->affine[0][1] + ref->affine[1][1] - ref->affine[0][1]};
  return kf;
}

size_t Backend::add_activated(std::vector<std::pair<int, MapPoint>> activated) {
  size_t added = 0;
  std::vector<int> ids;
  for (const auto& a : activated)
    if (std::find(ids.begin(), ids.end(), a.first) == ids.end()) ids.push_back(a.first);
  for (int id : ids) {
    std::vector<MapPoint> mine;
    for (auto& a : activated)
      if (a.first == id) mine.push_back(std::move(a.second));
    // The window's point budget is per keyframe: cameras that host points share it, so that two
    // photometric streams cost the window what one does. Before the window is metric only camera
    // 0 hosts (add_traced_points), and it keeps the whole budget.
    const int hosts = metric_ ? ctx_.rig.hosting_cameras() : 1;
    added += window_.add_points(id, std::move(mine), ctx_.o.window.max_points_per_keyframe / hosts);
  }
  return added;
}

void Backend::log_solve(const WindowSolveStats& st, size_t new_points) const {
  if (ctx_.rig.cross())
    ctx_.log->debug("kf {} residuals per camera: {} {}; prior points {}", window_.newest().id, st.camera_residuals[0],
                    st.camera_residuals[1], window_.prior_landmarks());
  ctx_.log->debug(
      "kf {} t={} new_pts={} window={} residuals={} iters={} cost {:.1f}->{:.1f} outliers={} inliers={}/{} rms={:.2f} "
      "imu: rot {:.3f} deg pos {:.3f} m chi2 {:.1f} |bg| {:.4f} |ba| {:.3f}",
      window_.newest().id, format_seconds(window_.newest().t_ns), new_points, window_.size(), st.residual_blocks,
      st.iterations, st.initial_cost, st.final_cost, st.outliers_removed, st.inlier_residuals, st.photometric_residuals,
      st.inlier_rms, st.imu_rotation_error_deg, st.imu_position_error_m, st.imu_chi2,
      window_.newest().gyro_bias().norm(), window_.newest().accel_bias().norm());
  if (!ctx_.o.sensors.use_imu) return;
  // Every IMU factor of the window at the solution: where vision and the IMU disagree.
  std::string line;
  for (size_t i = 1; i < window_.size(); ++i) {
    const Keyframe& a = window_.at(i - 1);
    const Keyframe& b = window_.at(i);
    if (!b.preint) continue;
    const backend::ImuFactor f(b.preint);
    const double* params[4] = {a.pose.data(), a.speed_bias.data(), b.pose.data(), b.speed_bias.data()};
    const backend::ImuFactorError e = f.error(params);
    line += fmt::format(" [{}-{}: rot {:.3f} deg pos {:.3f} m chi2 {:.0f}]", a.id, b.id, e.rotation_deg, e.position_m,
                        e.chi2);
  }
  ctx_.log->debug("window imu factors:{}", line);
}

void Backend::publish(std::vector<std::shared_ptr<const std::vector<frontend::ImmaturePoint>>> new_immature) {
  const auto& cam0 = ctx_.rig.cams[0];
  auto ref = std::make_shared<Reference>();
  const Keyframe& nw = window_.newest();
  ref->kf_id = nw.id;
  ref->t_ns = nw.t_ns;
  ref->T_w_b = nw.T_w_b();
  ref->v_w = nw.velocity();
  ref->bg = nw.gyro_bias();
  ref->ba = nw.accel_bias();
  ref->affine = nw.affine;
  ref->frame = nw.frame;
  ref->metric = metric_;
  ref->epoch = metric_epoch_;
  ref->epoch_scale = metric_scale_;
  ref->new_immature = std::move(new_immature);
  ref->seeds = std::move(pending_seeds_);
  pending_seeds_.clear();
  for (size_t i = 0; i < window_.size(); ++i)
    ref->hosts.push_back({window_.at(i).id, window_.at(i).T_w_b(), window_.at(i).affine});
  ref->tracking = std::make_shared<frontend::TrackingReference>(
      nw.frame->cams[0].pyramid, cam0.K, window_.depth_points_in_newest(ctx_.o.tracking.reference_max_points),
      ctx_.o.tracking.coarse.max_levels);
  // Cross-spectral: the TIR camera's points join the alignment once it hosts enough of them.
  if (ctx_.rig.cross() && ctx_.rig.cams[1].hosts_points && nw.frame->valid(1)) {
    auto pts = window_.depth_points_in_newest(ctx_.o.tracking.reference_max_points, 1);
    if (static_cast<int>(pts.size()) >= ctx_.o.tracking.min_partner_points)
      ref->tracking_partner = std::make_shared<frontend::TrackingReference>(
          nw.frame->cams[1].pyramid, ctx_.rig.cams[1].K, pts, ctx_.o.tracking.coarse.max_levels);
  }
  std::lock_guard<std::mutex> lk(ref_mutex_);
  ref_ = ref;
}

}  // namespace vti::estimator
