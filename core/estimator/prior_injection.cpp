#include "core/estimator/prior_injection.hpp"

#include <cmath>
#include <limits>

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

/// The match's host pixel on the undistorted level 0, when it has a depth and the pattern fits.
bool usable_pixel(const CameraStream& host, const photometric::GradientImage& L0, const matching::MatchPoint& m,
                  Vec2* uv) {
  const double border = photometric::kPatternRadius + 3.0;
  return m.rho_hat > 0 && host.undistorter.to_pinhole(m.uv_rgb, uv) && L0.inside(uv->x(), uv->y(), border);
}

/// The match's inverse-depth sigma, floored relative to its depth (the calibration's own error).
double match_sigma(const matching::MatchPoint& m, const EstimatorOptions& o) {
  return std::max(m.sigma_rho, o.priors.min_rel_sigma * m.rho_hat);
}
}  // namespace

bool prior_point(const CameraStream& host, const photometric::GradientImage& L0, const matching::MatchPoint& m,
                 const EstimatorOptions& o, MapPoint* p, PriorCounters* n) {
  Vec2 uv;
  if (!usable_pixel(host, L0, m, &uv)) {
    ++n->rejected_outside;
    return false;
  }
  p->patch = photometric::make_host_patch(L0, uv, o.photometric.gradient_c);
  p->cam = 0;
  p->rho = m.rho_hat;
  p->rho_prior = m.rho_hat;
  p->prior_sigma = match_sigma(m, o);
  p->metric_prior = true;
  return true;
}

void place_priors(SlidingWindow& window, const CameraStream& host, const matching::MatchOutput& r, bool metric,
                  const EstimatorOptions& o, PriorCounters* n) {
  ++n->results;
  const int count = static_cast<int>(r.priors.size());
  n->priors_received += count;
  Keyframe* kf = window.find(static_cast<int>(r.keyframe_id));
  if (!kf) {
    ++n->results_late;
    n->dropped_marginalised += count;
    return;
  }
  if (!metric) {  // an up-to-scale window: a metric depth means nothing yet
    n->dropped_not_metric += count;
    return;
  }
  const auto& L0 = kf->frame->cams[0].pyramid.level(0);
  std::vector<MapPoint> fresh;
  for (const auto& m : r.priors) {
    MapPoint p;
    if (!prior_point(host, L0, m, o, &p, n)) continue;
    // A point already at this pixel has a photometric depth: the prior must agree with it.
    if (MapPoint* q = point_near(*kf, p.patch.uv, 1.5)) {
      if (std::abs(q->rho - p.rho_prior) > o.priors.max_disagreement_sigmas * p.prior_sigma) {
        ++n->rejected_disagreeing;
        continue;
      }
      q->rho_prior = p.rho_prior;
      q->prior_sigma = p.prior_sigma;
      q->metric_prior = true;
      ++n->attached;
      continue;
    }
    fresh.push_back(std::move(p));
  }
  // Priors come on top of the keyframe's selected points: they are few and worth the most.
  n->injected += window.add_points(kf->id, std::move(fresh), std::numeric_limits<int>::max());
}

std::vector<DepthSeed> seed_intervals(const SlidingWindow& window, const CameraStream& host,
                                      const matching::MatchOutput& r, bool metric, const EstimatorOptions& o,
                                      PriorCounters* n) {
  std::vector<DepthSeed> out;
  SeedCounters& c = n->seeds;
  c.received += static_cast<int>(r.seeds.size());
  const Keyframe* kf = window.find(static_cast<int>(r.keyframe_id));
  if (!o.priors.seeds || !kf || !metric) {
    c.unusable += static_cast<int>(r.seeds.size());
    return out;
  }
  const auto& L0 = kf->frame->cams[0].pyramid.level(0);
  for (const auto& m : r.seeds) {
    const bool imprecise =
        m.reason == matching::RejectReason::kDisparityRange || m.reason == matching::RejectReason::kDepthRange;
    Vec2 uv;
    if (!imprecise || !usable_pixel(host, L0, m, &uv)) {
      ++c.unusable;
      continue;
    }
    const double half = o.priors.seed_sigmas * match_sigma(m, o);
    DepthSeed s;
    s.kf_id = kf->id;
    s.uv = uv;
    s.rho_min = std::max(o.stereo.min_rho, m.rho_hat - half);
    s.rho_max = std::min(o.stereo.max_rho, m.rho_hat + half);
    if (!(s.rho_max > s.rho_min)) {
      ++c.unusable;
      continue;
    }
    out.push_back(s);
    ++c.sent;
  }
  return out;
}

}  // namespace vti::estimator
