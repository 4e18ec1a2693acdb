// The Initializer's monocular start: a two-view visual bootstrap whose rotation comes from the
// gyro, then the first keyframe's depths traced along the two views' epipolar lines, held at an
// arbitrary scale by soft priors until the backend's IMU initialisation makes the map metric.
#include <algorithm>
#include <cmath>

#include "core/estimator/initializer.hpp"
#include "core/frontend/epipolar_search.hpp"
#include "core/imu/gravity_alignment.hpp"
#include "core/imu/interpolation.hpp"
#include "core/photometric/pixel_selector.hpp"

namespace vti::estimator {

using init::InitState;

namespace {
double percentile(std::vector<double> v, double q) {
  const size_t k = std::min(v.size() - 1, static_cast<size_t>(q * v.size()));
  std::nth_element(v.begin(), v.begin() + static_cast<long>(k), v.end());
  return v[k];
}

/// The first view's selected pixels with a depth from the epipolar search over [lo, hi].
std::vector<MapPoint> trace_first_view(const PreparedFrame& first, const PreparedFrame& second, const CameraModel& K,
                                       const SE3& T_1_0, double lo, double hi, const EstimatorOptions& o,
                                       size_t* searched) {
  const auto& L0 = first.cams[0].pyramid.level(0);
  const auto& L1 = second.cams[0].pyramid.level(0);
  const auto selected = photometric::select_pixels(first.cams[0].pyramid, o.selector, 8);
  const size_t cap = static_cast<size_t>(o.window.max_points_per_keyframe);
  const size_t stride = std::max<size_t>(1, selected.size() / (3 * cap));
  *searched = selected.size() / stride;
  std::vector<MapPoint> found;
  for (size_t i = 0; i < selected.size(); i += stride) {
    MapPoint p;
    p.patch = photometric::make_host_patch(L0, Vec2(selected[i].x, selected[i].y), o.photometric.gradient_c);
    const auto s = frontend::epipolar_search(p.patch, K, K, L1, T_1_0, lo, hi, 1.0, 0.0, o.stereo);
    if (!s.ok) continue;
    p.rho = s.rho;
    found.push_back(std::move(p));
  }
  return found;
}
}  // namespace

void Initializer::mono_bootstrap(const PendingFramePtr& pf, Timestamp t, KeyframeSink& backend) {
  if (!pf->usable()) return;
  const auto& cam = ctx_.rig.cams[0];
  const auto& bo = ctx_.o.init.visual_bootstrap;
  if (!vbs_) vbs_ = std::make_unique<init::VisualBootstrap>(cam.K, bo);
  if (!vbs_->started() || ns_to_sec(t - vbs_->start_t()) > bo.max_duration_s) {
    const auto g = gravity_before(t);
    if (!g.valid) {
      bootstrap_note_ = "no gravity estimate from the accelerometer";
      return;
    }
    if (vbs_->started()) ctx_.log->info("visual bootstrap: no two-view pose within {:.1f} s, restarting", bo.max_duration_s);
    vbs_->start(pf->cams[0].pyramid.image(0), t);
    if (!vbs_->started()) {
      bootstrap_note_ = fmt::format("too few corners in the first frame (need {})", bo.min_tracked);
      return;
    }
    vbs_first_ = pf;
    vbs_T_w_b0_ = SE3(g.R_w_b, Vec3::Zero());
    vbs_bg_ = g.is_static ? g.gyro_mean : Vec3::Zero();
    machine_.transition(InitState::kVisualBootstrap, t,
                        fmt::format("first frame of the two-view bootstrap (gravity from {} samples, static={})",
                                    g.num_samples, g.is_static));
    return;
  }
  // The gyro gives the rotation between the two views (camera 0 frames).
  const Timestamp t0 = vbs_->start_t();
  const auto slice = ctx_.imu.slice(t0, t);
  if (!imu::covers(slice, t0, t)) return;
  const auto pre = imu::preintegrate(slice, t0, t, vbs_bg_, Vec3::Zero(), ctx_.rig.noise);
  const Mat3 R_b_c = cam.T_b_c.rotation();
  const Mat3 R_1_0 = R_b_c.transpose() * pre.dR().transpose() * R_b_c;
  const auto r = vbs_->add_frame(pf->cams[0].pyramid.image(0), R_1_0);
  if (r.state == init::VisualBootstrap::State::kIdle) {
    bootstrap_note_ = r.message;
    ctx_.log->info("visual bootstrap at t={}: {}; restarting", format_seconds(t), r.message);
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
  size_t searched = 0;
  std::vector<MapPoint> found = trace_first_view(*vbs_first_, *pf, cam.K, r.T_1_0, lo, hi, ctx_.o, &searched);
  if (static_cast<int>(found.size()) < ctx_.o.init.mono_min_points) {
    bootstrap_note_ = fmt::format("only {} pixels traced from the two views (need {})", found.size(), ctx_.o.init.mono_min_points);
    ctx_.log->info("visual bootstrap at t={}: {}, but only {} of {} pixels traced; restarting", format_seconds(t), r.message,
               found.size(), searched);
    vbs_->stop();
    return;
  }
  // A prior probe is with the backend (real time): its verdict first, or two first keyframes.
  if (probe_pending_) return;
  const size_t cap = static_cast<size_t>(ctx_.o.window.max_points_per_keyframe);
  std::vector<MapPoint> pts;
  const double step = std::max(1.0, static_cast<double>(found.size()) / cap);
  for (double k = 0; static_cast<size_t>(k) < found.size() && pts.size() < cap; k += step)
    pts.push_back(std::move(found[static_cast<size_t>(k)]));
  // Up to scale: give the map the median inverse depth mono_initial_rho, and hold it there softly.
  std::vector<double> rhos;
  for (const auto& p : pts) rhos.push_back(p.rho);
  const double k = ctx_.o.init.mono_initial_rho / percentile(rhos, 0.5);
  for (auto& p : pts) {
    p.rho *= k;
    p.rho_prior = p.rho;
    p.prior_sigma = ctx_.o.init.mono_depth_prior_rel * p.rho;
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
  status_->start = StartKind::kMonocular;
  machine_.transition(InitState::kImuInitialisation, t,
                      fmt::format("two-view bootstrap over {:.2f} s: {}; {} points traced", ns_to_sec(t - t0), r.message, npts));
  vbs_.reset();
  backend.submit(std::move(j0));
  backend.submit(std::move(j1));
}

}  // namespace vti::estimator
