#include "core/estimator/immature_tracer.hpp"

#include <algorithm>
#include <cmath>

#include "core/photometric/affine.hpp"

namespace vti::estimator {

bool ImmatureTracer::update_hosts(const Reference& ref) {
  bool new_epoch = false;
  if (ref.epoch != epoch_) {
    // The window moved into the metric world: rho_metric = rho_visual / s.
    for (auto& h : hosts_)
      for (auto& p : h.points) {
        p.rho_min /= ref.epoch_scale;
        p.rho_max /= ref.epoch_scale;
      }
    epoch_ = ref.epoch;
    new_epoch = true;
  }
  std::vector<Host> kept;
  for (auto& h : hosts_)
    for (const auto& s : ref.hosts)
      if (s.kf_id == h.kf_id) {
        h.T_w_b = s.T_w_b;
        h.affine0 = s.affine0;
        kept.push_back(std::move(h));
        break;
      }
  hosts_ = std::move(kept);
  const bool known =
      std::any_of(hosts_.begin(), hosts_.end(), [&](const Host& h) { return h.kf_id == ref.kf_id; });
  if (ref.new_immature && !known) {
    Host h;
    h.kf_id = ref.kf_id;
    h.T_w_b = ref.T_w_b;
    h.affine0 = ref.affine0;
    h.frame = ref.frame;
    h.points = *ref.new_immature;
    hosts_.push_back(std::move(h));
  }
  return new_epoch;
}

void ImmatureTracer::trace(const Reference& ref, const PreparedFrame& frame, const SE3& T_w_b, double alpha,
                           double b) {
  const SE3 T_c_w = cam_.T_b_c.inverse() * T_w_b.inverse();
  // Absolute affine of this frame from the tracked relative one (as for a new keyframe).
  const std::array<double, 2> ab_t{ref.affine0[0] + alpha, b + std::exp(alpha) * ref.affine0[1]};
  const auto& L = frame.cams[0].pyramid.level(0);
  for (auto& h : hosts_) {
    const SE3 T_t_h = T_c_w * h.T_w_b * cam_.T_b_c;
    const auto aff = photometric::relative_affine(h.affine0.data(), ab_t.data());
    for (auto& p : h.points)
      if (!p.dropped)
        frontend::trace_immature_point(&p, cam_.K, cam_.K, L, T_t_h, aff.a, aff.b, o_.stereo, o_.tracking.immature);
  }
}

std::vector<std::pair<int, MapPoint>> ImmatureTracer::collect_activated() {
  std::vector<std::pair<int, MapPoint>> out;
  for (auto& h : hosts_) {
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

}  // namespace vti::estimator
