// The backend's new points (static stereo depth, mono immature points) and the monocular IMU
// initialisation that makes the up-to-scale window metric.
#include <algorithm>
#include <cmath>

#include "core/common/parallel.hpp"
#include "core/estimator/backend.hpp"
#include "core/frontend/epipolar_search.hpp"
#include "core/imu/imu_initializer.hpp"
#include "core/photometric/affine.hpp"
#include "core/photometric/pixel_selector.hpp"

namespace vti::estimator {

std::vector<MapPoint> Backend::stereo_points(const PreparedFrame& frame, const Keyframe& kf, size_t* candidates) const {
  const auto& cam0 = ctx_.rig.cams[0];
  const auto& L0 = frame.cams[0].pyramid.level(0);
  const auto& L1 = frame.cams[1].pyramid.level(0);
  const auto selected = photometric::select_pixels(frame.cams[0].pyramid, ctx_.o.selector, 8);
  *candidates = selected.size();
  const auto aff = photometric::relative_affine(kf.affine[0].data(), kf.affine[1].data());
  const SE3 T_c1_c0 = ctx_.rig.T_c1_c0();
  // Only max_points_per_keyframe points are kept, so search the candidates in strided passes
  // (each pass spread over the whole image) and stop once enough depths are found, instead
  // of searching every candidate and discarding most of them.
  const size_t cap = static_cast<size_t>(ctx_.o.window.max_points_per_keyframe);
  const size_t stride = std::max<size_t>(1, selected.size() / std::max<size_t>(1, cap));
  // Each pass's candidates are searched in solver_threads contiguous parts, concatenated in
  // order: the same points as one thread would find.
  const int parts = ctx_.o.window.solver_threads;
  std::vector<MapPoint> pts;
  for (size_t pass = 0; pass < stride && pts.size() < cap; ++pass) {
    std::vector<size_t> idx;
    for (size_t i = pass; i < selected.size(); i += stride) idx.push_back(i);
    std::vector<std::vector<MapPoint>> found_part(parts);
    run_parts(parts, [&](int k) {
      const auto [b, e] = part_range(idx.size(), parts, k);
      for (size_t j = b; j < e; ++j) {
        const auto& s = selected[idx[j]];
        MapPoint p;
        p.patch = photometric::make_host_patch(L0, Vec2(s.x, s.y), ctx_.o.photometric.gradient_c);
        const auto r = frontend::epipolar_search(p.patch, cam0.K, ctx_.rig.cams[1].K, L1, T_c1_c0, ctx_.o.stereo.min_rho,
                                                 ctx_.o.stereo.max_rho, aff.a, aff.b, ctx_.o.stereo);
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
  return pts;
}

std::vector<frontend::ImmaturePoint> Backend::new_immature_points(const PreparedFrame& frame, size_t c) const {
  std::vector<frontend::ImmaturePoint> out;
  const auto selected = photometric::select_pixels(frame.cams[c].pyramid, ctx_.o.selector, 8);
  const size_t cap = static_cast<size_t>(ctx_.o.tracking.max_immature_per_keyframe);
  if (cap == 0 || selected.empty()) return out;
  const double step = std::max(1.0, static_cast<double>(selected.size()) / cap);
  const auto& L0 = frame.cams[c].pyramid.level(0);
  for (double k = 0; static_cast<size_t>(k) < selected.size() && out.size() < cap; k += step) {
    const auto& s = selected[static_cast<size_t>(k)];
    out.push_back(frontend::make_immature_point(L0, Vec2(s.x, s.y), ctx_.o.photometric.gradient_c, ctx_.o.stereo.min_rho,
                                                ctx_.o.stereo.max_rho));
  }
  return out;
}

void Backend::weight_new_points(Keyframe* kf, std::vector<MapPoint>* pts,
                                std::vector<std::vector<frontend::ImmaturePoint>>* immature) const {
  if (!ctx_.o.srw.enabled) return;
  const double max_w = ctx_.o.srw.max_point_weight;
  for (size_t c = 0; c < ctx_.rig.cams.size(); ++c) {
    if (!ctx_.rig.cams[c].hosts_points || !kf->frame->valid(c)) continue;
    PatchWeighting& w = kf->weighting[c];
    w = make_patch_weighting(ctx_.rig.cams[c], kf->frame->cams[c].source, ctx_.o.srw);
    std::vector<const photometric::HostPatch*> patches;
    for (const auto& p : *pts)
      if (static_cast<size_t>(p.cam) == c) patches.push_back(&p.patch);
    for (const auto& p : (*immature)[c]) patches.push_back(&p.patch);
    w.normalise(patches);
    for (auto& p : *pts)
      if (static_cast<size_t>(p.cam) == c) w.apply(&p.patch, max_w);
    // Immature points keep unweighted patches (their trace energies are gated in grey levels);
    // the window weights them when they join (SlidingWindow::add_points).
  }
}

bool Backend::imu_init_inputs(std::vector<imu::VisualKeyframe>* vk, std::vector<imu::Preintegration>* pre) const {
  const SE3& T_b_c = ctx_.rig.cams[0].T_b_c;
  const size_t min_kf = static_cast<size_t>(ctx_.o.init.mono_imu.min_keyframes);
  if (window_.size() < min_kf) return false;
  if (init_chain_.empty()) {  // the window alone
    for (size_t i = 0; i < window_.size(); ++i) {
      const Keyframe& kf = window_.at(i);
      vk->push_back({kf.t_ns, kf.T_w_b() * T_b_c});
      if (i == 0) continue;
      if (!kf.preint) return false;
      pre->push_back(*kf.preint);
    }
    return true;
  }
  const auto span = static_cast<Timestamp>(std::llround(ctx_.o.init.mono_imu_span_s * kNsPerSec));
  return init_chain_inputs(init_chain_, keyframe_poses(), T_b_c, span, min_kf, vk, pre);
}

void Backend::try_imu_init() {
  const SE3& T_b_c = ctx_.rig.cams[0].T_b_c;
  std::vector<imu::VisualKeyframe> vk;
  std::vector<imu::Preintegration> pre;
  if (!imu_init_inputs(&vk, &pre)) return;
  auto r = imu::initialize_imu(vk, pre, T_b_c, ctx_.o.init.mono_imu);
  ++imu_init_attempts_;
  {
    std::lock_guard<std::mutex> lk(message_mutex_);
    imu_init_message_ = r.message;
  }
  const double span_s = ns_to_sec(vk.back().t_ns - vk.front().t_ns);
  if (!r.success) {
    ctx_.log->info("IMU initialisation attempt {} over {} keyframes ({:.2f} s): {}", imu_init_attempts_, vk.size(), span_s,
               r.message);
    return;
  }
  // The window takes its own keyframes' states; the chain's marginalised ones are past.
  std::vector<Timestamp> chain_t, window_t;
  for (const auto& k : vk) chain_t.push_back(k.t_ns);
  for (size_t i = 0; i < window_.size(); ++i) window_t.push_back(window_.at(i).t_ns);
  if (!keep_window_states(chain_t, window_t, &r)) {
    ctx_.log->info("IMU initialisation attempt {}: the window's keyframes are not all in the chain", imu_init_attempts_);
    return;
  }
  // Keyframes marginalised in the visual phase: the same similarity (camera centres scale).
  for (auto& sp : marginalised_) sp.T_w_b = imu::metric_body_pose(sp.T_w_b, T_b_c, r.R_w_v, r.scale);
  window_.apply_metric(r);
  health_.set_bias_prior(r.gyro_bias, r.accel_bias);
  metric_scale_ = r.scale;
  metric_R_w_v_ = r.R_w_v;
  metric_epoch_ = 1;
  metric_ = true;
  init_chain_.clear();
  ctx_.log->info("IMU initialised after {} attempts over {} keyframes ({:.2f} s): {}", imu_init_attempts_, vk.size(), span_s,
             r.message);
}

}  // namespace vti::estimator
