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
        h.affine = s.affine[c_];
        kept.push_back(std::move(h));
        break;
      }
  hosts_ = std::move(kept);
  const bool known =
      std::any_of(hosts_.begin(), hosts_.end(), [&](const Host& h) { return h.kf_id == ref.kf_id; });
  const auto* mine = c_ < ref.new_immature.size() ? ref.new_immature[c_].get() : nullptr;
  if (mine && !known) {
    Host h;
    h.kf_id = ref.kf_id;
    h.T_w_b = ref.T_w_b;
    h.affine = ref.affine[c_];
    h.frame = ref.frame;
    h.points = *mine;
    hosts_.push_back(std::move(h));
  }
  if (c_ == 0) apply_seeds(ref.seeds);
  return new_epoch;
}

const std::vector<frontend::ImmaturePoint>* ImmatureTracer::points_of(int kf_id) const {
  for (const auto& h : hosts_)
    if (h.kf_id == kf_id) return &h.points;
  return nullptr;
}

void ImmatureTracer::apply_seeds(const std::vector<DepthSeed>& seeds, double radius_px) {
  for (const auto& s : seeds) {
    auto h = std::find_if(hosts_.begin(), hosts_.end(), [&](const Host& x) { return x.kf_id == s.kf_id; });
    if (h == hosts_.end() || !h->frame || !h->frame->valid(c_)) {
      ++seed_counters_.host_gone;
      continue;
    }
    frontend::ImmaturePoint* best = nullptr;
    double best_d = radius_px;
    for (auto& p : h->points) {
      const double d = (p.patch.uv - s.uv).norm();
      if (!p.dropped && d <= best_d) best_d = d, best = &p;
    }
    if (!best) {
      h->points.push_back(frontend::make_immature_point(h->frame->cams[c_].pyramid.level(0), s.uv,
                                                        o_.photometric.gradient_c, s.rho_min, s.rho_max));
      ++seed_counters_.created;
      continue;
    }
    const double lo = std::max(best->rho_min, s.rho_min), hi = std::min(best->rho_max, s.rho_max);
    if (!(hi > lo)) {
      ++seed_counters_.disagreeing;
      continue;
    }
    best->rho_min = lo;
    best->rho_max = hi;
    ++seed_counters_.narrowed;
  }
}

void ImmatureTracer::trace(const PreparedFrame& frame, const SE3& T_w_b, const std::array<double, 2>& ab_t) {
  if (!frame.valid(c_) || hosts_.empty()) return;
  const SE3 T_c_w = cam_.T_b_c.inverse() * T_w_b.inverse();
  const auto& L = frame.cams[c_].pyramid.level(0);
  for (auto& h : hosts_) {
    const SE3 T_t_h = T_c_w * h.T_w_b * cam_.T_b_c;
    const auto aff = photometric::relative_affine(h.affine.data(), ab_t.data());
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
        m.cam = static_cast<int>(c_);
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
