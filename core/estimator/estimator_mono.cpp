// The Estimator's monocular path: two-view visual bootstrap, immature-point tracing and
// activation, and the IMU initialisation that makes the up-to-scale window metric.
#include <algorithm>
#include <cmath>

#include "core/estimator/estimator.hpp"
#include "core/imu/gravity_alignment.hpp"
#include "core/imu/imu_initializer.hpp"
#include "core/imu/interpolation.hpp"
#include "core/photometric/affine.hpp"
#include "core/photometric/pixel_selector.hpp"

namespace vti::estimator {

using init::InitState;

namespace {
double sec(Timestamp dt) { return ns_to_sec(dt); }
double percentile(std::vector<double> v, double q) {
  const size_t k = std::min(v.size() - 1, static_cast<size_t>(q * v.size()));
  std::nth_element(v.begin(), v.begin() + static_cast<long>(k), v.end());
  return v[k];
}
}  // namespace

void Estimator::mono_bootstrap(const PendingFramePtr& pf, Timestamp t) {
  if (!pf->usable()) return;
  const auto& cam = rig_.cams[0];
  const auto& bo = o_.init.visual_bootstrap;
  if (!vbs_) vbs_ = std::make_unique<init::VisualBootstrap>(cam.K, bo);
  if (!vbs_->started() || sec(t - vbs_->start_t()) > bo.max_duration_s) {
    const Timestamp t0 = t - static_cast<Timestamp>(o_.init.gravity_window_s * 1e9);
    const auto slice = imu_copy(t0, t);
    const auto g = imu::estimate_gravity_alignment(slice, t0, t, o_.init.gravity);
    if (!g.valid) {
      bootstrap_note_ = "no gravity estimate from the accelerometer";
      return;
    }
    if (vbs_->started()) log_->info("visual bootstrap: no two-view pose within {:.1f} s, restarting", bo.max_duration_s);
    vbs_->start(pf->cams[0].pyramid.image(0), t);
    if (!vbs_->started()) {
      bootstrap_note_ = fmt::format("too few corners in the first frame (need {})", bo.min_tracked);
      return;
    }
    vbs_first_ = pf;
    vbs_T_w_b0_ = SE3(g.R_w_b, Vec3::Zero());
    vbs_bg_ = g.is_static ? g.gyro_mean : Vec3::Zero();
    init_.transition(InitState::kVisualBootstrap, t,
                     fmt::format("first frame of the two-view bootstrap (gravity from {} samples, static={})",
                                 g.num_samples, g.is_static));
    return;
  }
  // The gyro gives the rotation between the two views (camera 0 frames).
  const Timestamp t0 = vbs_->start_t();
  const auto slice = imu_copy(t0, t);
  if (!imu::covers(slice, t0, t)) return;
  const auto pre = imu::preintegrate(slice, t0, t, vbs_bg_, Vec3::Zero(), rig_.noise);
  const Mat3 R_b_c = cam.T_b_c.rotation();
  const Mat3 R_1_0 = R_b_c.transpose() * pre.dR().transpose() * R_b_c;
  const auto r = vbs_->add_frame(pf->cams[0].pyramid.image(0), R_1_0);
  if (r.state == init::VisualBootstrap::State::kIdle) {
    bootstrap_note_ = r.message;
    log_->info("visual bootstrap at t={}: {}; restarting", format_seconds(t), r.message);
    return;
  }
  if (r.state != init::VisualBootstrap::State::kReady || r.rho.size() < 10) {
    bootstrap_note_ = r.message.empty() ? fmt::format("parallax {:.1f} px of {:.1f} needed", r.parallax_px,
                                                                  cam.K.fx * std::tan(bo.min_parallax_deg * M_PI / 180.0))
                                        : r.message;
    return;
  }
  // Depth of the first frame's selected pixels: the epipolar search along the lines of the
  // two-view pose, over the inverse-depth range the corners span.
  const double lo = 0.5 * percentile(r.rho, 0.05), hi = 2.0 * percentile(r.rho, 0.95);
  const auto& L0 = vbs_first_->cams[0].pyramid.level(0);
  const auto& L1 = pf->cams[0].pyramid.level(0);
  const auto selected = photometric::select_pixels(vbs_first_->cams[0].pyramid, o_.selector, 8);
  const size_t cap = static_cast<size_t>(o_.window.max_points_per_keyframe);
  const size_t stride = std::max<size_t>(1, selected.size() / (3 * cap));
  std::vector<MapPoint> found;
  for (size_t i = 0; i < selected.size(); i += stride) {
    MapPoint p;
    p.patch = photometric::make_host_patch(L0, Vec2(selected[i].x, selected[i].y), o_.photometric.gradient_c);
    const auto s = frontend::epipolar_search(p.patch, cam.K, cam.K, L1, r.T_1_0, lo, hi, 1.0, 0.0, o_.stereo);
    if (!s.ok) continue;
    p.rho = s.rho;
    found.push_back(std::move(p));
  }
  if (static_cast<int>(found.size()) < o_.init.mono_min_points) {
    bootstrap_note_ = fmt::format("only {} pixels traced from the two views (need {})", found.size(), o_.init.mono_min_points);
    log_->info("visual bootstrap at t={}: {}, but only {} of {} pixels traced; restarting", format_seconds(t), r.message,
               found.size(), selected.size() / stride);
    vbs_->stop();
    return;
  }
  std::vector<MapPoint> pts;
  const double step = std::max(1.0, static_cast<double>(found.size()) / cap);
  for (double k = 0; static_cast<size_t>(k) < found.size() && pts.size() < cap; k += step)
    pts.push_back(std::move(found[static_cast<size_t>(k)]));
  // Up to scale: give the map the median inverse depth mono_initial_rho, and hold it there softly.
  std::vector<double> rhos;
  for (const auto& p : pts) rhos.push_back(p.rho);
  const double k = o_.init.mono_initial_rho / percentile(rhos, 0.5);
  for (auto& p : pts) {
    p.rho *= k;
    p.rho_prior = p.rho;
    p.prior_sigma = o_.init.mono_depth_prior_rel * p.rho;
  }
  const SE3 T_1_0(r.T_1_0.rotation(), r.T_1_0.translation() / k);
  const size_t npts = pts.size();
  KeyframeJob j0;
  j0.frame = vbs_first_;
  j0.T_w_b = vbs_T_w_b0_;
  j0.bg = vbs_bg_;
  j0.has_points = true;
  j0.points = std::move(pts);
  KeyframeJob j1;
  j1.frame = pf;
  j1.T_w_b = vbs_T_w_b0_ * cam.T_b_c * T_1_0.inverse() * cam.T_b_c.inverse();
  j1.bg = vbs_bg_;
  init_.transition(InitState::kImuInitialisation, t,
                   fmt::format("two-view bootstrap over {:.2f} s: {}; {} points traced", sec(t - t0), r.message, npts));
  vbs_.reset();
  submit(std::move(j0));
  submit(std::move(j1));
}

std::vector<frontend::ImmaturePoint> Estimator::mono_new_immature(const PreparedFrame& frame) const {
  std::vector<frontend::ImmaturePoint> out;
  const auto selected = photometric::select_pixels(frame.cams[0].pyramid, o_.selector, 8);
  const size_t cap = static_cast<size_t>(o_.tracking.max_immature_per_keyframe);
  if (cap == 0 || selected.empty()) return out;
  const double step = std::max(1.0, static_cast<double>(selected.size()) / cap);
  const auto& L0 = frame.cams[0].pyramid.level(0);
  for (double k = 0; static_cast<size_t>(k) < selected.size() && out.size() < cap; k += step) {
    const auto& s = selected[static_cast<size_t>(k)];
    out.push_back(frontend::make_immature_point(L0, Vec2(s.x, s.y), o_.photometric.gradient_c, o_.stereo.min_rho,
                                                o_.stereo.max_rho));
  }
  return out;
}

void Estimator::mono_update_hosts(const Reference& ref) {
  if (ref.epoch != immature_epoch_) {
    // The window moved into the metric world: rho_metric = rho_visual / s.
    for (auto& h : immature_)
      for (auto& p : h.points) {
        p.rho_min /= ref.epoch_scale;
        p.rho_max /= ref.epoch_scale;
      }
    immature_epoch_ = ref.epoch;
    last_pose_.reset();
    prev_pose_.reset();
  }
  std::vector<ImmatureHost> kept;
  for (auto& h : immature_)
    for (const auto& s : ref.hosts)
      if (s.kf_id == h.kf_id) {
        h.T_w_b = s.T_w_b;
        h.affine0 = s.affine0;
        kept.push_back(std::move(h));
        break;
      }
  immature_ = std::move(kept);
  const bool known = std::any_of(immature_.begin(), immature_.end(), [&](const ImmatureHost& h) { return h.kf_id == ref.kf_id; });
  if (ref.new_immature && !known) {
    ImmatureHost h;
    h.kf_id = ref.kf_id;
    h.T_w_b = ref.T_w_b;
    h.affine0 = ref.affine0;
    h.frame = ref.frame;
    h.points = *ref.new_immature;
    immature_.push_back(std::move(h));
  }
}

void Estimator::mono_trace(const Reference& ref, const PreparedFrame& pf, const SE3& T_w_b, double alpha, double b) {
  const auto& cam = rig_.cams[0];
  const SE3 T_c_w = cam.T_b_c.inverse() * T_w_b.inverse();
  // Absolute affine of this frame from the tracked relative one (as for a new keyframe).
  const std::array<double, 2> ab_t{ref.affine0[0] + alpha, b + std::exp(alpha) * ref.affine0[1]};
  const auto& L = pf.cams[0].pyramid.level(0);
  for (auto& h : immature_) {
    const SE3 T_t_h = T_c_w * h.T_w_b * cam.T_b_c;
    const auto aff = photometric::relative_affine(h.affine0.data(), ab_t.data());
    for (auto& p : h.points)
      if (!p.dropped)
        frontend::trace_immature_point(&p, cam.K, cam.K, L, T_t_h, aff.a, aff.b, o_.stereo, o_.tracking.immature);
  }
}

std::vector<std::pair<int, MapPoint>> Estimator::mono_collect_activated() {
  std::vector<std::pair<int, MapPoint>> out;
  for (auto& h : immature_) {
    std::vector<frontend::ImmaturePoint> keep;
    for (auto& p : h.points) {
      if (p.dropped) continue;
      if (frontend::ready_to_activate(p, o_.tracking.immature)) {
        MapPoint m;
        m.patch = p.patch;
        m.rho = p.rho();
        out.push_back({h.kf_id, std::move(m)});
      } else {
        keep.push_back(p);
      }
    }
    h.points = std::move(keep);
  }
  return out;
}

void Estimator::mono_try_imu_init() {
  if (static_cast<int>(window_->size()) < o_.init.mono_imu.min_keyframes) return;
  const SE3& T_b_c = rig_.cams[0].T_b_c;
  std::vector<imu::VisualKeyframe> vk;
  std::vector<imu::Preintegration> pre;
  for (size_t i = 0; i < window_->size(); ++i) {
    const Keyframe& kf = window_->at(i);
    vk.push_back({kf.t_ns, kf.T_w_b() * T_b_c});
    if (i == 0) continue;
    if (!kf.preint) return;
    pre.push_back(*kf.preint);
  }
  const auto r = imu::initialize_imu(vk, pre, T_b_c, o_.init.mono_imu);
  ++imu_init_attempts_;
  {
    std::lock_guard<std::mutex> lk(imu_init_mutex_);
    imu_init_message_ = r.message;
  }
  if (!r.success) {
    log_->info("IMU initialisation attempt {} over {} keyframes ({:.2f} s): {}", imu_init_attempts_, vk.size(),
               sec(vk.back().t_ns - vk.front().t_ns), r.message);
    return;
  }
  // Keyframes marginalised in the visual phase: the same similarity (camera centres scale).
  for (auto& sp : marginalised_) sp.T_w_b = imu::metric_body_pose(sp.T_w_b, T_b_c, r.R_w_v, r.scale);
  window_->apply_metric(r);
  health_.set_bias_prior(r.gyro_bias, r.accel_bias);
  metric_scale_ = r.scale;
  metric_R_w_v_ = r.R_w_v;
  metric_epoch_ = 1;
  log_->info("IMU initialised after {} attempts over {} keyframes ({:.2f} s): {}", imu_init_attempts_, vk.size(),
             sec(vk.back().t_ns - vk.front().t_ns), r.message);
}

}  // namespace vti::estimator
