// The backend's cross-spectral priors: the metric start's points from one synchronous match, and
// the finished asynchronous matches placed in the window (prior_injection.hpp).
#include "core/estimator/backend.hpp"
#include "core/estimator/prior_injection.hpp"

namespace vti::estimator {

std::vector<MapPoint> Backend::prior_start_points(const PreparedFrame& frame, int kf_id) {
  const matching::MatchOutput r = priors_->match_now(kf_id, frame);
  std::lock_guard<std::mutex> lk(message_mutex_);
  std::vector<MapPoint> pts;
  for (const auto& m : r.priors) {
    MapPoint p;
    if (prior_point(ctx_.rig.cams[0], frame.cams[0].pyramid.level(0), m, ctx_.o, &p, &prior_counters_))
      pts.push_back(std::move(p));
  }
  return pts;
}

void Backend::inject_priors() {
  for (const auto& r : priors_->collect()) {
    const double lag_ms = priors_->since_submit_ms(r.keyframe_id);
    if (ctx_.lat && lag_ms >= 0 && window_.find(static_cast<int>(r.keyframe_id))) ctx_.lat->add("prior_injection_lag", lag_ms);
    std::lock_guard<std::mutex> lk(message_mutex_);
    place_priors(window_, ctx_.rig.cams[0], r, metric_, ctx_.o, &prior_counters_);
    auto seeds = seed_intervals(window_, ctx_.rig.cams[0], r, metric_, ctx_.o, &prior_counters_);
    pending_seeds_.insert(pending_seeds_.end(), seeds.begin(), seeds.end());
  }
}

}  // namespace vti::estimator
