// The backend's cross-spectral priors: finished RGB-TIR matches become metric inverse-depth
// priors of their keyframe's RGB-hosted points, or are dropped and counted.
#include <cmath>
#include <limits>

#include "core/estimator/backend.hpp"

namespace vti::estimator {

namespace {
/// The keyframe's live RGB point nearest to uv within `radius` pixels, or null.
MapPoint* point_near(Keyframe& kf, const Vec2& uv, double radius) {
  MapPoint* best = nullptr;
  double best_d = radius;
  for (auto& p : kf.points) {
    if (p.dropped || p.cam != 0) continue;
    const double d = (p.patch.uv - uv).norm();
    if (d <= best_d) {
      best_d = d;
      best = &p;
    }
  }
  return best;
}
}  // namespace

void Backend::inject_priors() {
  for (const auto& r : priors_->collect()) inject_prior_result(r);
}

void Backend::inject_prior_result(const matching::MatchOutput& r) {
  std::lock_guard<std::mutex> lk(message_mutex_);
  PriorCounters& n = prior_counters_;
  ++n.results;
  const int count = static_cast<int>(r.priors.size());
  n.priors_received += count;
  Keyframe* kf = window_.find(static_cast<int>(r.keyframe_id));
  if (!kf) {
    ++n.results_late;
    n.dropped_marginalised += count;
    return;
  }
  if (metric_epoch_ == 0 && !ctx_.rig.stereo()) {  // an up-to-scale window: a metric depth means nothing yet
    n.dropped_not_metric += count;
    return;
  }
  const double lag_ms = priors_->since_submit_ms(r.keyframe_id);
  if (ctx_.lat && lag_ms >= 0) ctx_.lat->add("prior_injection_lag", lag_ms);
  const auto& cam = ctx_.rig.cams[0];
  const auto& L0 = kf->frame->cams[0].pyramid.level(0);
  const double border = photometric::kPatternRadius + 3.0;
  std::vector<MapPoint> fresh;
  for (const auto& m : r.priors) {
    Vec2 uv;
    if (!(m.rho_hat > 0) || !cam.undistorter.to_pinhole(m.uv_rgb, &uv) || !L0.inside(uv.x(), uv.y(), border)) {
      ++n.rejected_outside;
      continue;
    }
    const double sigma = std::max(m.sigma_rho, ctx_.o.priors.min_rel_sigma * m.rho_hat);
    // A point already at this pixel has a photometric depth: the prior must agree with it.
    if (MapPoint* p = point_near(*kf, uv, 1.5)) {
      if (std::abs(p->rho - m.rho_hat) > ctx_.o.priors.max_disagreement_sigmas * sigma) {
        ++n.rejected_disagreeing;
        continue;
      }
      p->rho_prior = m.rho_hat;
      p->prior_sigma = sigma;
      p->metric_prior = true;
      ++n.attached;
      continue;
    }
    MapPoint p;
    p.patch = photometric::make_host_patch(L0, uv, ctx_.o.photometric.gradient_c);
    p.cam = 0;
    p.rho = m.rho_hat;
    p.rho_prior = m.rho_hat;
    p.prior_sigma = sigma;
    p.metric_prior = true;
    fresh.push_back(std::move(p));
  }
  // Priors come on top of the keyframe's selected points: they are few and worth the most.
  n.injected += window_.add_points(kf->id, std::move(fresh), std::numeric_limits<int>::max());
}

}  // namespace vti::estimator
