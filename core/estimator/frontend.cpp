#include "core/estimator/frontend.hpp"

#include <cmath>

#include "core/frontend/keyframe_policy.hpp"
#include "core/imu/interpolation.hpp"

namespace vti::estimator {

namespace {
double angle_deg(const SE3& a, const SE3& b) {
  return so3::angle(a.rotation().transpose() * b.rotation()) * 180.0 / M_PI;
}
}  // namespace

Frontend::Frontend(const StageContext& ctx, EstimatorStatus* status)
    : ctx_(ctx),
      status_(status),
      repeats_(ctx.rig.cams.size(), RepeatDetector(ctx.o.tracking.freeze_threshold)),
      windows_(ctx.rig.cams.size()) {
  if (ctx.rig.traced())
    for (size_t c = 0; c < ctx.rig.cams.size(); ++c)
      if (ctx.rig.cams[c].hosts_points) tracers_.emplace_back(ctx.rig.cams[c], c, ctx.o);
}

PendingFramePtr Frontend::preprocess(const FrameSet& fs) {
  if (first_frame_t_ < 0) first_frame_t_ = fs.t_ns;
  std::optional<ScopedTimer> timer;
  if (ctx_.lat) timer.emplace(*ctx_.lat, "preprocess");
  auto pf = std::make_shared<PreparedFrame>();
  pf->t_ns = fs.t_ns;
  pf->cams.resize(ctx_.rig.cams.size());
  bool frozen_any = false;
  for (size_t c = 0; c < ctx_.rig.cams.size(); ++c) {
    if (c >= fs.images.size() || fs.images[c].empty()) continue;
    const cv::Mat& raw = fs.images[c];
    auto& pc = pf->cams[c];
    if (repeats_[c].repeats(raw)) {
      pc.frozen = true;
      frozen_any = true;
      continue;
    }
    pc.valid = true;
    pc.source = raw;
    if (!windows_[c].set()) windows_[c] = ctx_.rig.cams[c].fixed_window(raw);
    pc.window = windows_[c];
    // Tracking needs the host camera, tracing every hosting camera; a stereo partner's pyramid is
    // for keyframes only (half the work per stereo frame).
    if (c == 0 || (ctx_.rig.traced() && ctx_.rig.cams[c].hosts_points))
      pc.pyramid = ctx_.rig.cams[c].pyramid(raw, pc.window);
    else
      pc.raw = raw;
  }
  if (frozen_any) ++status_->frozen_frames;
  // Cross-spectral: a frame without a live TIR image is tracked and mapped on RGB + IMU alone.
  if (ctx_.rig.cross() && !pf->valid(1)) ++status_->nuc_fallback_frames;
  frozen_run_ = frozen_any ? frozen_run_ + 1 : 0;
  return pf;
}

SeedCounters Frontend::seed_counters() const {
  SeedCounters n;
  for (const auto& tr : tracers_) n += tr.seed_counters();
  return n;
}

void Frontend::mark_lost(Timestamp t, const std::string& why) {
  if (status_->tracking_lost) return;
  status_->tracking_lost = true;
  status_->lost_time_s = ns_to_sec(t - first_frame_t_);
  status_->message = "tracking lost at t=" + format_seconds(t) + ": " + why;
  ctx_.log->warn("{}", status_->message);
}

void Frontend::on_new_reference(const Reference& ref) {
  bool new_epoch = false;
  for (auto& tr : tracers_) new_epoch |= tr.update_hosts(ref);
  if (new_epoch) {
    // Earlier poses live in the visual frame: no constant-velocity guess across the change.
    last_pose_.reset();
    prev_pose_.reset();
  }
  tracked_ref_id_ = ref.kf_id;
  awaiting_reanchor_ = false;
  alpha_ = b_ = 0;
  alpha1_ = b1_ = 0;
  partner_tracked_ = false;
  first_rmse_ = -1;
}

bool Frontend::imu_predict(const Reference& ref, Timestamp t, SE3* T_w_b) const {
  if (t <= ref.t_ns) {
    *T_w_b = ref.T_w_b;
    return true;
  }
  const auto slice = ctx_.imu.slice(ref.t_ns, t);
  if (!imu::covers(slice, ref.t_ns, t)) return false;
  const auto p = imu::preintegrate(slice, ref.t_ns, t, ref.bg, ref.ba, ctx_.rig.noise);
  Vec3 v;
  p.predict(ref.T_w_b, ref.v_w, ref.bg, ref.ba, T_w_b, &v);
  return T_w_b->all_finite();
}

std::vector<SE3> Frontend::hypotheses(const Reference& ref, const SE3* T_pred) const {
  const SE3& T_b_c = ctx_.rig.cams[0].T_b_c;
  const SE3 T_c_b = T_b_c.inverse();
  auto to_rel = [&](const SE3& T_w_b) { return T_c_b * T_w_b.inverse() * ref.T_w_b * T_b_c; };
  std::vector<SE3> hyp;
  if (T_pred) hyp.push_back(to_rel(*T_pred));
  if (last_pose_ && prev_pose_)
    hyp.push_back(to_rel(last_pose_->T_w_b * (prev_pose_->T_w_b.inverse() * last_pose_->T_w_b)));
  if (last_pose_) hyp.push_back(to_rel(last_pose_->T_w_b));
  hyp.push_back(SE3());
  // DSO's small-rotation alternatives around the best motion guess.
  const SE3 base = hyp.front();
  for (int k = 0; k < 26 && static_cast<int>(hyp.size()) < ctx_.o.tracking.max_hypotheses; ++k) {
    const int a = k % 3, sgn = (k / 3) % 2 ? 1 : -1;
    Vec3 w = Vec3::Zero();
    w[a] = sgn * 0.02;
    hyp.push_back(SE3(so3::exp(w), Vec3::Zero()) * base);
  }
  return hyp;
}

frontend::TrackingResult Frontend::align(const PreparedFrame& pf, const Reference& ref, const SE3* T_pred,
                                         int* tried) const {
  std::optional<ScopedTimer> timer;
  if (ctx_.lat) timer.emplace(*ctx_.lat, "frontend_tracking");
  const SE3& T_b_c = ctx_.rig.cams[0].T_b_c;
  const SE3 T_c_b = T_b_c.inverse();
  const std::vector<SE3> hyp = hypotheses(ref, T_pred);
  frontend::CoarseTracker tracker(ctx_.o.tracking.coarse);
  // Cross-spectral: the TIR camera aligned in the same solve while both it and the reference
  // have an image (not during a NUC).
  const bool partner = ref.tracking_partner && pf.valid(1) && pf.cams[1].pyramid.levels() > 0;
  frontend::PartnerStream ps;
  if (partner) ps = {ref.tracking_partner.get(), &pf.cams[1].pyramid, ctx_.rig.T_c1_c0()};
  frontend::TrackingResult best;
  for (size_t i = 0; i < hyp.size() && static_cast<int>(i) < ctx_.o.tracking.max_hypotheses; ++i) {
    const double abort = best.success ? best.coarsest_rmse * 1.5 : -1;
    auto r = partner ? tracker.track(*ref.tracking, pf.cams[0].pyramid, ps, hyp[i], {alpha_, b_, alpha1_, b1_}, abort)
                     : tracker.track(*ref.tracking, pf.cams[0].pyramid, hyp[i], alpha_, b_, abort);
    ++*tried;
    if (r.success && T_pred) {
      const SE3 T = ref.T_w_b * T_b_c * r.T_new_ref.inverse() * T_c_b;
      const double dt_m = (T.translation() - T_pred->translation()).norm();
      if (dt_m > ctx_.o.tracking.max_imu_disagreement_m || angle_deg(*T_pred, T) > ctx_.o.tracking.max_imu_disagreement_deg)
        r.success = false;
    }
    if (r.success && (!best.success || r.rmse < best.rmse)) best = r;
    if (best.success && (last_good_rmse_ < 0 || best.rmse < ctx_.o.tracking.hypothesis_accept_factor * last_good_rmse_))
      break;
  }
  return best;
}

bool Frontend::too_many_failures(Timestamp t, bool failed) {
  // Intermittent failures never reach the coasting limit (each re-anchor resets it), so the
  // share of failed alignments over the recent frames is tested as well. A frame that fails while
  // the re-anchor asked for by an earlier failure is still being built (real time: the window
  // thread is busy) belongs to the same outage, which the coasting limit bounds; counting every
  // such frame would turn one slow re-anchor (after a thermal NUC gap) into intermittent failures.
  if (!(failed && awaiting_reanchor_)) recent_alignments_.push_back({t, failed});
  if (failed) awaiting_reanchor_ = true;
  while (!recent_alignments_.empty() && ns_to_sec(t - recent_alignments_.front().first) > ctx_.o.tracking.failure_window_s)
    recent_alignments_.pop_front();
  int n_failed = 0;
  for (const auto& a : recent_alignments_) n_failed += a.second;
  const bool spans = !recent_alignments_.empty() &&
                     ns_to_sec(t - recent_alignments_.front().first) >= 0.9 * ctx_.o.tracking.failure_window_s;
  if (!spans || n_failed <= ctx_.o.tracking.max_failed_fraction * recent_alignments_.size()) return false;
  mark_lost(t, fmt::format("image alignment failed on {} of the last {} frames ({:.1f} s)", n_failed,
                           recent_alignments_.size(), ctx_.o.tracking.failure_window_s));
  return true;
}

bool Frontend::coast(Timestamp t, bool have_pred, const SE3& T_pred, FrameEstimate* est) {
  if (!have_pred) {
    mark_lost(t, "image alignment failed and there is no IMU prediction");
    return false;
  }
  if (coast_start_t_ < 0) coast_start_t_ = t;
  if (ns_to_sec(t - coast_start_t_) > ctx_.o.tracking.max_coast_s) {
    mark_lost(t, fmt::format("no image alignment for {:.2f} s (IMU coasting limit)", ns_to_sec(t - coast_start_t_)));
    return false;
  }
  est->valid = true;
  est->T_w_b = T_pred;
  ++status_->coasted_frames;
  return true;
}

FrameEstimate Frontend::track(const PendingFramePtr& pf, const Reference& ref, KeyframeSink& backend) {
  const Timestamp t = pf->t_ns;
  FrameEstimate est;
  est.t_ns = t;
  if (ref.kf_id != tracked_ref_id_) on_new_reference(ref);
  SE3 T_pred;
  const bool have_pred = ctx_.o.sensors.use_imu && ref.metric && imu_predict(ref, t, &T_pred);
  // The reference keyframe itself (bootstrap, or a keyframe in blocking mode) is not aligned.
  const bool is_reference = ref.t_ns == t;
  const bool alignable = pf->usable() && !is_reference;
  frontend::TrackingResult best;
  int tried = 0;
  if (alignable) best = align(*pf, ref, have_pred ? &T_pred : nullptr, &tried);
  if (is_reference) {
    est.valid = true;
    est.tracked = true;
    est.T_w_b = ref.T_w_b;
  } else if (best.success) {
    const SE3& T_b_c = ctx_.rig.cams[0].T_b_c;
    const SE3 T_w_b = ref.T_w_b * T_b_c * best.T_new_ref.inverse() * T_b_c.inverse();
    if (T_w_b.all_finite()) {
      est.valid = true;
      est.tracked = true;
      est.T_w_b = T_w_b;
      est.rmse = best.rmse;
      alpha_ = best.alpha;
      b_ = best.b;
      partner_tracked_ = best.streams > 1;
      status_->frames_aligned_with_tir += partner_tracked_;
      if (partner_tracked_) {
        alpha1_ = best.alpha1;
        b1_ = best.b1;
      }
      if (first_rmse_ < 0) first_rmse_ = best.rmse;
      last_good_rmse_ = best.rmse;
      coast_start_t_ = -1;
    }
  }
  if (alignable && too_many_failures(t, !est.valid)) {
    FrameEstimate lost;
    lost.t_ns = t;
    return lost;
  }
  if (!est.valid) {
    if (alignable) ++status_->tracking_failures;
    if (!coast(t, have_pred, T_pred, &est)) return est;
  }
  if (ctx_.mode == Mode::kRealtime && est.tracked && !backend.idle()) ++status_->frames_tracked_while_window_busy;
  if (have_pred && est.tracked && !is_reference)
    ctx_.log->debug("frame t={} rmse {:.2f} inl {:.2f} vs imu: {:.3f} m {:.2f} deg; hypotheses {}, reference {:.2f} s old",
                format_seconds(t), best.rmse, best.inlier_fraction, (est.T_w_b.translation() - T_pred.translation()).norm(),
                angle_deg(T_pred, est.T_w_b), tried, ns_to_sec(t - ref.t_ns));
  else if (!is_reference)
    ctx_.log->debug("frame t={} not tracked (usable={})", format_seconds(t), pf->usable());
  if (!tracers_.empty() && est.tracked && !is_reference) {
    std::optional<ScopedTimer> timer;
    if (ctx_.lat) timer.emplace(*ctx_.lat, "immature_tracing");
    // The host camera's absolute affine from the tracked relative one (as for a new keyframe);
    // the TIR camera's likewise when it was aligned, else the reference keyframe's.
    Affines ab = ref.affine;
    ab[0] = {ref.affine[0][0] + alpha_, b_ + std::exp(alpha_) * ref.affine[0][1]};
    if (partner_tracked_) ab[1] = {ref.affine[1][0] + alpha1_, b1_ + std::exp(alpha1_) * ref.affine[1][1]};
    for (auto& tr : tracers_) tr.trace(*pf, est.T_w_b, ab[tr.camera_index()]);
  }
  maybe_submit_keyframe(pf, ref, best, have_pred, backend, &est);
  if (est.valid) {
    prev_pose_ = last_pose_;
    last_pose_ = StampedPose{t, est.T_w_b};
  }
  return est;
}

void Frontend::maybe_submit_keyframe(const PendingFramePtr& pf, const Reference& ref,
                                     const frontend::TrackingResult& best, bool have_pred, KeyframeSink& backend,
                                     FrameEstimate* est) {
  const Timestamp t = pf->t_ns;
  const bool pending = backend.last_submit_t() > ref.t_ns;  // submitted but not yet the reference
  const bool stereo_ok = !ctx_.rig.stereo() || pf->stereo_usable();
  if (!backend.idle() || pending || !stereo_ok || !pf->usable() || ref.t_ns == t) return;
  const auto& K = ctx_.rig.cams[0].K;
  // Tracking failed but the pair is fine: re-anchor with fresh stereo depth at the IMU pose.
  const bool reanchor = !est->tracked && have_pred;
  const bool due = est->tracked && frontend::needs_keyframe(best, K.width, K.height, first_rmse_, ns_to_sec(t - ref.t_ns),
                                                            ctx_.o.keyframes);
  if (!reanchor && !due) return;
  KeyframeJob job;
  job.frame = pf;
  job.T_w_b = est->T_w_b;
  job.alpha = est->tracked ? alpha_ : 0;
  job.b = est->tracked ? b_ : 0;
  job.partner_tracked = est->tracked && partner_tracked_;
  job.alpha1 = job.partner_tracked ? alpha1_ : 0;
  job.b1 = job.partner_tracked ? b1_ : 0;
  job.ref_kf_id = ref.kf_id;
  job.epoch = ref.epoch;
  for (auto& tr : tracers_) {
    auto act = tr.collect_activated();
    job.activated.insert(job.activated.end(), std::make_move_iterator(act.begin()), std::make_move_iterator(act.end()));
  }
  backend.submit(std::move(job));
  est->keyframe = true;
}

}  // namespace vti::estimator
